#include "controllers/encircle/plant_observer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "controllers/encircle/polar.h"

namespace tacsim::encircle {
namespace {

// The identified plant driven by a circling setpoint, measured at 200 Hz with 1 mm noise
// (seeded): the observer's velocity error is far below the raw differenced velocity's, and an
// acceleration bias passed in (the true one) leaves no offset.
TEST(PlantObserverTest, FiltersNoiseWithoutBias) {
  const PlantModel plant;
  for (double bias : {0.0, 0.3}) {
    PlantObserver obs(plant, 4.0);
    std::mt19937_64 rng(42);
    std::normal_distribution<double> noise(0.0, 0.001);
    Eigen::Vector2d p(1.5, 0), v(0, 0), p_prev_meas = p;
    const double dt = 0.005;
    obs.Reset(0.0, p, v);
    double err_obs = 0, err_raw = 0, mean_err_x = 0;
    int n = 0;
    for (int k = 1; k <= 8000; ++k) {
      const double t = k * dt;
      const Eigen::Vector2d sp(1.5 * std::cos(0.15 * t), 1.5 * std::sin(0.15 * t));
      const Eigen::Vector2d d(bias, 0.0);
      for (int s = 0; s < 10; ++s) {  // truth at 2 kHz (semi-implicit Euler)
        v += dt / 10 * (PlantAcceleration(plant, p, v, sp) + d);
        p += dt / 10 * v;
      }
      const Eigen::Vector2d meas = p + Eigen::Vector2d(noise(rng), noise(rng));
      const Eigen::Vector2d v_raw = (meas - p_prev_meas) / dt;
      p_prev_meas = meas;
      obs.Update(t, sp, meas, v_raw, d);
      if (t > 10.0) {
        err_obs += (obs.velocity_mps() - v).squaredNorm();
        err_raw += (v_raw - v).squaredNorm();
        mean_err_x += obs.velocity_mps().x() - v.x();
        ++n;
      }
    }
    EXPECT_LT(std::sqrt(err_obs / n), 0.02) << bias;
    EXPECT_LT(std::sqrt(err_obs / n), 0.1 * std::sqrt(err_raw / n)) << bias;
    EXPECT_LT(std::abs(mean_err_x / n), 0.002) << bias;
  }
}

// The disturbance state: the lab-air plant at rest with an unknown constant acceleration
// disturbance (0.04, -0.03) m/s^2 (what a 0.06 m/s gust pushes through the rotor drag), exact
// measurements: the estimate converges to it, and its error decays like the slowest designed
// pole. With w_o = 4, w_d = 6 the error poles are the roots of (s^2 + 5.6 s + 16)(s + 6): real
// parts -2.8 and -6: after 2 s the error is ~exp(-5.6) = 0.4 % of its start (times a modest
// constant), after 10 s nothing.
TEST(PlantObserverTest, DisturbanceStateConvergesToAnUnknownConstantAcceleration) {
  PlantModel plant;
  plant.x = {1.5927, 2.9047, 1.5628};  // models/plant_lab_aero.yaml
  plant.y = {0.5225, 1.8250, 0.5215};
  PlantObserver obs(plant, 4.0, 6.0);
  const Eigen::Vector2d d(0.04, -0.03), sp(0.3, -0.2);
  Eigen::Vector2d p(0.3 * plant.x.b / plant.x.a0, -0.2 * plant.y.b / plant.y.a0), v(0, 0);
  obs.Reset(0.0, p, v);
  const double dt = 0.005;
  for (int k = 1; k <= 2000; ++k) {  // 10 s
    for (int s = 0; s < 10; ++s) {
      v += dt / 10 * (PlantAcceleration(plant, p, v, sp) + d);
      p += dt / 10 * v;
    }
    obs.Update(k * dt, sp, p, v);
    if (k == 400) {
      EXPECT_LT((obs.disturbance_mps2() - d).norm(), 0.1 * d.norm()) << "2 s";
    }
  }
  EXPECT_LT((obs.disturbance_mps2() - d).norm(), 1e-3 * d.norm());
  EXPECT_LT((obs.position_m() - p).norm(), 1e-5);
  // Without the state (w_d = 0) nothing is estimated.
  PlantObserver plain(plant, 4.0);
  plain.Reset(0.0, p, v);
  plain.Update(dt, sp, p, v);
  EXPECT_EQ(plain.disturbance_mps2(), Eigen::Vector2d::Zero());
}

TEST(PlantObserverTest, DisabledPassesThroughAndNanIsSafe) {
  PlantObserver off(PlantModel{}, 0.0);
  off.Update(0.1, Eigen::Vector2d::Zero(), Eigen::Vector2d(1, 2), Eigen::Vector2d(3, 4));
  EXPECT_EQ(off.velocity_mps(), Eigen::Vector2d(3, 4));
  PlantObserver on(PlantModel{}, 4.0);
  on.Reset(0.0, Eigen::Vector2d(1, 2), Eigen::Vector2d::Zero());
  on.Update(0.005, Eigen::Vector2d(1, 2), Eigen::Vector2d(NAN, 0), Eigen::Vector2d::Zero());
  EXPECT_TRUE(on.position_m().allFinite());
}

}  // namespace
}  // namespace tacsim::encircle
