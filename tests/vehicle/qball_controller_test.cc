#include "src/vehicle/qball_controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tacsim {
namespace {

// A rigid-body quadrotor integrated here, independently of MuJoCo: thrust along body z, first-order
// motor lag (tau = 1/15 s), Euler's equations with diagonal inertia. Semi-implicit Euler at 1 ms.
struct TestQuad {
  VehicleParams p;
  RigidBodyState s;
  std::array<double, kMaxRotors> thrust{};
  void Step(const std::array<double, kMaxRotors>& u, double dt) {
    for (int i = 0; i < 4; ++i) thrust[i] += (p.thrust_gain_n * u[i] - thrust[i]) * dt * 15.0;
    const auto w = Wrench(p, thrust);
    const Eigen::Vector3d f = s.attitude * Eigen::Vector3d(0, 0, w[0]) - Eigen::Vector3d(0, 0, p.mass_kg * p.gravity_mps2);
    s.velocity_mps += f / p.mass_kg * dt;
    s.position_m += s.velocity_mps * dt;
    const Eigen::Vector3d j(p.inertia_kgm2[0], p.inertia_kgm2[1], p.inertia_kgm2[2]);
    const Eigen::Vector3d tau(w[1], w[2], w[3]);
    const Eigen::Vector3d om = s.body_rate_radps;
    const Eigen::Vector3d dom = (tau - om.cross(j.cwiseProduct(om))).cwiseQuotient(j);
    s.body_rate_radps += dom * dt;
    const Eigen::Vector3d a = s.body_rate_radps * dt;
    if (a.norm() > 0) s.attitude = (s.attitude * Eigen::Quaterniond(Eigen::AngleAxisd(a.norm(), a.normalized()))).normalized();
  }
};

void Fly(TestQuad& q, QballController& c, const PositionSetpoint& sp, double seconds,
         double* max_tilt = nullptr) {
  const double dt = 0.001;
  for (int k = 0; k < static_cast<int>(seconds / dt); ++k) {
    if (k % 5 == 0) c.Update(q.s, sp, 0.005);
    q.Step(c.output().u, dt);
    if (max_tilt) {
      const Eigen::Vector3d up = q.s.attitude * Eigen::Vector3d::UnitZ();
      *max_tilt = std::max(*max_tilt, std::acos(std::clamp(up.z(), -1.0, 1.0)));
    }
  }
}

TEST(QballControllerTest, HoverThrustEqualsWeightAtEquilibrium) {
  VehicleParams p;
  QballController c(p, QballGains{});
  RigidBodyState s;
  s.position_m = {0, 0, 1};
  PositionSetpoint sp;
  sp.position_m = {0, 0, 1};
  ASSERT_TRUE(c.Update(s, sp, 0.005));
  EXPECT_NEAR(c.output().thrust_n, p.mass_kg * p.gravity_mps2, 1e-9);
  for (int i = 0; i < p.rotor_count; ++i) EXPECT_NEAR(c.output().u[i], p.HoverCommand(), 1e-12);
}

TEST(QballControllerTest, TiltLimitHeldForLargeStep) {
  VehicleParams p;
  QballGains g;
  QballController c(p, g);
  TestQuad q;
  q.s.position_m = {0, 0, 1};
  for (auto& f : q.thrust) f = p.mass_kg * p.gravity_mps2 / 4;
  PositionSetpoint sp;
  sp.position_m = {50, -50, 1};  // far away: references saturate
  double max_tilt = 0;
  Fly(q, c, sp, 3.0, &max_tilt);
  EXPECT_LE(std::fabs(c.output().roll_ref_rad), g.max_tilt_rad + 1e-12);
  EXPECT_LE(std::fabs(c.output().pitch_ref_rad), g.max_tilt_rad + 1e-12);
  // Tracking overshoot of the attitude loop stays small: the vehicle's real tilt stays near the limit.
  EXPECT_LT(max_tilt, 1.2 * std::sqrt(2.0) * g.max_tilt_rad);
  for (double u : c.output().u) {
    EXPECT_GE(u, 0.0);
    EXPECT_LE(u, p.u_max);
  }
}

TEST(QballControllerTest, NaNSetpointRejectedAndLastValidHeld) {
  VehicleParams p;
  QballController c(p, QballGains{});
  RigidBodyState s;
  s.position_m = {0, 0, 1};
  PositionSetpoint good;
  good.position_m = {0.5, 0, 1};
  ASSERT_TRUE(c.Update(s, good, 0.005));
  const auto u_good = c.output().u;
  PositionSetpoint bad;
  bad.position_m = {NAN, 0, 1};
  EXPECT_FALSE(c.Update(s, bad, 0.005));
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(std::isfinite(c.output().u[i]));
    EXPECT_NEAR(c.output().u[i], u_good[i], 1e-9);  // same state, held setpoint -> same command
  }
  // NaN before any valid setpoint: zero thrust, never NaN.
  QballController fresh(p, QballGains{});
  EXPECT_FALSE(fresh.Update(s, bad, 0.005));
  for (double u : fresh.output().u) EXPECT_EQ(u, 0.0);
  // A NaN state: zero thrust.
  RigidBodyState nan_state = s;
  nan_state.velocity_mps.x() = NAN;
  EXPECT_FALSE(c.Update(nan_state, good, 0.005));
  for (double u : c.output().u) EXPECT_EQ(u, 0.0);
}

TEST(QballControllerTest, ClosedLoopStepFollowsThesisModel) {
  // With model-matching PD gains the x response must follow X/Xd = 1.7455/(s^2+2.616s+1.7116)
  // (thesis eq. 3.13), integrated independently here, up to the attitude and motor lag.
  VehicleParams p;
  QballController c(p, QballGains{});
  TestQuad q;
  q.s.position_m = {0, 0, 1};
  for (auto& f : q.thrust) f = p.mass_kg * p.gravity_mps2 / 4;
  PositionSetpoint sp;
  sp.position_m = {1, 0, 1};
  double xm = 0, vm = 0, max_dev = 0;
  const double dt = 0.001;
  for (int k = 0; k < 10000; ++k) {
    if (k % 5 == 0) c.Update(q.s, sp, 0.005);
    q.Step(c.output().u, dt);
    const double am = 1.7455 * 1.0 - 2.616 * vm - 1.7116 * xm;
    vm += am * dt;
    xm += vm * dt;
    max_dev = std::max(max_dev, std::fabs(q.s.position_m.x() - xm));
  }
  // The attitude loop + motor lag delay the acceleration by about 0.12 s (1/8 + 1/15 s, minus
  // overlap); at the model's peak speed of ~0.5 m/s that is a tracking deviation of about 6 cm.
  EXPECT_LT(max_dev, 0.075);
  EXPECT_NEAR(q.s.position_m.x(), 1.7455 / 1.7116, 0.005);  // the model's DC gain
}

TEST(QballControllerTest, IntegratorRemovesThrustMismatchWithoutWindup) {
  VehicleParams p;
  QballController c(p, QballGains{});
  TestQuad q;
  q.p.thrust_gain_n = 0.9 * p.thrust_gain_n;  // real motors 10 % weaker than the controller assumes
  q.s.position_m = {0, 0, 1};
  PositionSetpoint sp;
  sp.position_m = {0, 0, 1};
  Fly(q, c, sp, 15.0);
  EXPECT_NEAR(q.s.position_m.z(), 1.0, 0.005);
}

// The overshoot of a 2 m climb (1 -> 3 m, long enough to saturate the motors) with motors 10 %
// weaker than assumed, against the same climb with nominal motors: an integrator that winds up
// while saturated would add overshoot; the clamp keeps it within 1 cm of the nominal one, and
// both under 10 % of the step.
TEST(QballControllerTest, SaturatedClimbWithWeakMotorsDoesNotWindUp) {
  double overshoot[2] = {0, 0};
  for (int weak = 0; weak < 2; ++weak) {
    VehicleParams p;
    QballController c(p, QballGains{});
    TestQuad q;
    if (weak) q.p.thrust_gain_n = 0.9 * p.thrust_gain_n;
    q.s.position_m = {0, 0, 1};
    PositionSetpoint sp;
    sp.position_m = {0, 0, 1};
    Fly(q, c, sp, 15.0);  // settled, the integral holding the mismatch
    sp.position_m.z() = 3.0;
    double z_max = 0.0;
    for (int k = 0; k < 2000; ++k) {  // 20 s, the peak sampled every 10 ms
      Fly(q, c, sp, 0.01);
      z_max = std::max(z_max, q.s.position_m.z());
    }
    overshoot[weak] = z_max - 3.0;
    EXPECT_NEAR(q.s.position_m.z(), 3.0, 0.01) << "weak " << weak;
  }
  RecordProperty("overshoot_nominal_m", std::to_string(overshoot[0]));
  RecordProperty("overshoot_weak_m", std::to_string(overshoot[1]));
  std::printf("2 m climb overshoot: nominal %.4f m, 10 %% weaker motors %.4f m\n", overshoot[0], overshoot[1]);
  EXPECT_LT(overshoot[1], overshoot[0] + 0.01);
  EXPECT_LT(overshoot[1], 0.2);
  EXPECT_LT(overshoot[0], 0.2);
}

}  // namespace
}  // namespace tacsim
