#include "src/vehicle/mixer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace tacsim {
namespace {

std::array<double, kMaxRotors> Thrusts(const VehicleParams& p, const MixerOutput& m) {
  std::array<double, kMaxRotors> f{};
  for (int i = 0; i < p.rotor_count; ++i) f[i] = p.thrust_gain_n * m.u[i];
  return f;
}

// The commands of the vehicle's rotors (the rest of MixerOutput::u is unused).
std::vector<double> Used(const VehicleParams& p, const MixerOutput& m) {
  return std::vector<double>(m.u.begin(), m.u.begin() + p.rotor_count);
}

TEST(MixerTest, HoverThrustEqualsWeightWithEqualCommands) {
  VehicleParams p;
  const double w = p.mass_kg * p.gravity_mps2;
  const MixerOutput m = Mix(p, w, 0, 0, 0);
  for (double u : Used(p, m)) EXPECT_NEAR(u, p.HoverCommand(), 1e-12);
  EXPECT_NEAR(Wrench(p, Thrusts(p, m))[0], w, 1e-9);
  EXPECT_FALSE(m.saturated);
  // Hover command of the Qball: 1.4 kg * 9.81 / (4 * 120 N) = 0.0286 (models/qball_x4.xml).
  EXPECT_NEAR(p.HoverCommand(), 0.0286, 1e-4);
}

// The torques of given thrusts, by hand from the "+" layout (mixer.h): F = (1, 2, 3, 4) N ->
// T = 10 N, tau_x = L (F1 - F3) = 0.2 (2 - 4) = -0.4, tau_y = L (F2 - F0) = 0.2 (3 - 1) = 0.4,
// tau_z = c (-F0 + F1 - F2 + F3) = 2 c.
TEST(MixerTest, WrenchOfGivenThrustsMatchesTheHandComputedTorques) {
  VehicleParams p;
  const auto w = Wrench(p, {1.0, 2.0, 3.0, 4.0});
  EXPECT_NEAR(w[0], 10.0, 1e-12);
  EXPECT_NEAR(w[1], -0.4, 1e-12);
  EXPECT_NEAR(w[2], 0.4, 1e-12);
  EXPECT_NEAR(w[3], 2.0 * p.yaw_moment_m, 1e-12);
}

// Mix against the allocation inverted by hand: with S13 = F1 + F3 and S02 = F0 + F2,
// S13 + S02 = T and S13 - S02 = tau_z / c, so S13 = (T + tau_z / c) / 2, S02 = (T - tau_z / c) / 2,
// F1 = (S13 + tau_x / L) / 2, F3 = (S13 - tau_x / L) / 2, F0 = (S02 - tau_y / L) / 2,
// F2 = (S02 + tau_y / L) / 2; u_i = F_i / K.
TEST(MixerTest, AllocationMatchesTheHandInverseInsideLimits) {
  VehicleParams p;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> t(8, 16), tq(-0.3, 0.3), tz(-0.05, 0.05);
  int checked = 0;
  for (int k = 0; k < 200; ++k) {
    const double T = t(rng), tx = tq(rng), ty = tq(rng), tzz = tz(rng);
    const double s13 = (T + tzz / p.yaw_moment_m) / 2, s02 = (T - tzz / p.yaw_moment_m) / 2;
    const double f[4] = {(s02 - ty / p.arm_m) / 2, (s13 + tx / p.arm_m) / 2, (s02 + ty / p.arm_m) / 2,
                         (s13 - tx / p.arm_m) / 2};
    bool inside = true;
    for (double fi : f) inside = inside && fi >= 0.0 && fi <= p.thrust_gain_n * p.u_max;
    const MixerOutput m = Mix(p, T, tx, ty, tzz);
    EXPECT_EQ(m.saturated, !inside) << k;
    if (!inside) continue;
    ++checked;
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(m.u[i], f[i] / p.thrust_gain_n, 1e-12) << k << " rotor " << i;
  }
  // The sampled box is mostly inside the motor limits: the check is not vacuous.
  EXPECT_GE(checked, 150);
  RecordProperty("cases_checked", checked);
}

TEST(MixerTest, SaturationRespectedAndRollPitchKeptBeforeYaw) {
  VehicleParams p;
  // A large yaw request at hover collective: commands stay in range, roll torque is kept exactly.
  const MixerOutput m = Mix(p, 13.7, 0.4, 0.0, 5.0);
  for (double u : Used(p, m)) {
    EXPECT_GE(u, 0.0);
    EXPECT_LE(u, p.u_max);
  }
  EXPECT_TRUE(m.saturated);
  const auto w = Wrench(p, Thrusts(p, m));
  EXPECT_NEAR(w[1], 0.4, 1e-9);
  EXPECT_GT(w[3], 0.0);
  EXPECT_LT(w[3], 5.0);
  // Beyond the maximum collective everything clips at u_max.
  const MixerOutput big = Mix(p, 1000, 0, 0, 0);
  for (double u : Used(p, big)) EXPECT_DOUBLE_EQ(u, p.u_max);
}

TEST(MixerTest, NonFiniteInputGivesZeroNotNaN) {
  VehicleParams p;
  for (double bad : {NAN, INFINITY}) {
    const MixerOutput m = Mix(p, bad, 0, 0, 0);
    for (double u : Used(p, m)) EXPECT_EQ(u, 0.0);
    const MixerOutput m2 = Mix(p, 13, 0, bad, 0);
    for (double u : Used(p, m2)) EXPECT_TRUE(std::isfinite(u));
  }
}

}  // namespace
}  // namespace tacsim
