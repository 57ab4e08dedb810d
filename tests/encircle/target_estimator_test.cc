#include "controllers/encircle/target_estimator.h"
#include "tests/nan_aware.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace tacsim::encircle {
namespace {

TEST(TargetEstimatorTest, StraightLineIsExact) {
  TargetEstimator est;
  for (double t = 0.0; t <= 10.0; t += 0.5) est.Add(t, Eigen::Vector2d(5 + 0.1 * t, 5 - 0.05 * t));
  const TargetKinematics k = est.Estimate(10.25);
  EXPECT_NEAR((k.position_m - Eigen::Vector2d(5 + 1.025, 5 - 0.5125)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((k.velocity_mps - Eigen::Vector2d(0.1, -0.05)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(k.acceleration_mps2.norm(), 0.0, 1e-9);
}

TEST(TargetEstimatorTest, SinusoidalTargetTrackedClosely) {
  // Thesis 4.2.3.2: amplitude 2 m, 0.015 Hz.
  const double w = 2 * std::numbers::pi * 0.015;
  TargetEstimator est;
  double worst_v = 0.0, worst_a = 0.0, worst_p = 0.0;
  for (double t = 0.0; t <= 120.0; t += 0.5) {
    est.Add(t, Eigen::Vector2d(0.1 * t, 2 * std::sin(w * t)));
    if (t < 10.0) continue;
    const TargetKinematics k = est.Estimate(t);
    worst_p = testing::MaxOrNaN(worst_p, std::abs(k.position_m.y() - 2 * std::sin(w * t)));
    worst_v = testing::MaxOrNaN(worst_v, std::abs(k.velocity_mps.y() - 2 * w * std::cos(w * t)));
    worst_a = testing::MaxOrNaN(worst_a, std::abs(k.acceleration_mps2.y() + 2 * w * w * std::sin(w * t)));
  }
  EXPECT_LT(worst_p, 1e-3);
  // A quadratic fit over 4 s evaluated at the window's end is biased by the sinusoid's jerk
  // (2 w^3 = 1.7e-3 m/s^3): bounds are 2 % of the velocity amplitude (0.19 m/s) and 25 % of the
  // acceleration amplitude (0.018 m/s^2), which the MPC's disturbance estimate absorbs.
  EXPECT_LT(worst_v, 0.02 * 2 * w);
  EXPECT_LT(worst_a, 0.25 * 2 * w * w);
}

TEST(TargetEstimatorTest, NoisyStationaryTargetHasSmallDerivatives) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.002);  // 2 mm motion-capture noise
  TargetEstimator est;
  for (double t = 0.0; t <= 30.0; t += 0.01) {  // offered at 100 Hz, decimated to 10 Hz
    est.Add(t, Eigen::Vector2d(1 + noise(rng), -2 + noise(rng)));
  }
  EXPECT_LE(est.sample_count(), 42);
  const TargetKinematics k = est.Estimate(30.0);
  EXPECT_LT((k.position_m - Eigen::Vector2d(1, -2)).norm(), 0.003);
  EXPECT_LT(k.velocity_mps.norm(), 0.005);
  EXPECT_LT(k.acceleration_mps2.norm(), 0.005);
}

TEST(TargetEstimatorTest, LostTargetHoldsAndInvalidates) {
  TargetEstimator est;
  EXPECT_FALSE(est.Valid(0.0));
  EXPECT_TRUE(est.Estimate(0.0).position_m.allFinite());
  for (double t = 0.0; t <= 5.0; t += 0.5) est.Add(t, Eigen::Vector2d(0.2 * t, 0));
  EXPECT_TRUE(est.Valid(10.0));
  EXPECT_FALSE(est.Valid(15.1));
  const TargetKinematics k = est.Estimate(100.0);  // held after lost_after_s = 10 s
  EXPECT_NEAR(k.position_m.x(), 1.0 + 0.2 * 10.0, 1e-9);
  EXPECT_EQ(k.velocity_mps.norm(), 0.0);
}

}  // namespace
}  // namespace tacsim::encircle
