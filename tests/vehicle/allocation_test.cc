// The rotor layout as data: the allocation matrix B read from a model (VehicleBinding) against
// matrices derived by hand for the Qball's "+", the Crazyflie's X and a test hexa, its
// pseudo-inverse against the hand inverse, hover and pure yaw through the mixer, and the "+"
// closed form against the general matrix.
#include <gtest/gtest.h>

#include <mujoco/mujoco.h>

#include <array>
#include <cmath>
#include <random>
#include <string>

#include "src/common/error.h"
#include "src/sim/compose.h"
#include "src/vehicle/binding.h"
#include "src/vehicle/mixer.h"

namespace tacsim {
namespace {

VehicleParams FromFile(const std::string& rel) {
  std::array<char, 1000> err{};
  MjModelPtr m(mj_loadXML((std::string(TACSIM_SOURCE_DIR) + "/" + rel).c_str(), nullptr, err.data(), err.size()));
  EXPECT_TRUE(m) << rel << ": " << err.data();
  return VehicleBinding::FromModel(m.get(), "", rel).params;
}

// Hand-derived B, column by column: (1, y_i, -x_i, k_i) (mixer.h).
void ExpectAllocation(const VehicleParams& p, const std::vector<std::array<double, 4>>& columns) {
  ASSERT_EQ(p.rotor_count, static_cast<int>(columns.size()));
  const AllocationMatrix b = Allocation(p);
  for (int i = 0; i < p.rotor_count; ++i) {
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(b[k][i], columns[i][k], 1e-15) << "row " << k << " rotor " << i;
  }
}

// Hand-derived M = B^T (B B^T)^-1 for a symmetric layout, where B B^T = diag(N, s, s, N k^2)
// (s = sum y_i^2 = sum x_i^2, the cross sums vanish): M_i = (1/N, y_i/s, -x_i/s, k_i/(N k^2)).
void ExpectSymmetricMixing(const VehicleParams& p, double s, double k) {
  const MixingMatrix m = MixingFromAllocation(p);
  const int n = p.rotor_count;
  for (int i = 0; i < n; ++i) {
    const Rotor& r = p.rotors[i];
    const std::array<double, 4> hand = {1.0 / n, r.y_m / s, -r.x_m / s, r.yaw_moment_m / (n * k * k)};
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(m[i][c], hand[c], 1e-9 * std::fabs(hand[c]) + 1e-12) << i << "," << c;
  }
}

TEST(Allocation, QballPlusFromTheModelIsTheHandMatrix) {
  const VehicleParams p = FromFile("models/qball_x4.xml");
  const double l = 0.2, c = 0.0333;  // models/qball_x4.xml
  ExpectAllocation(p, {{1, 0, -l, -c}, {1, l, 0, c}, {1, 0, l, -c}, {1, -l, 0, c}});
  EXPECT_TRUE(p.PlusLayout());
  ExpectSymmetricMixing(p, 2 * l * l, c);
}

TEST(Allocation, CrazyflieXFromTheModelIsTheHandMatrix) {
  const VehicleParams p = FromFile("models/crazyflie2.xml");
  const double d = 0.046 / std::sqrt(2.0), k = 0.0251;  // models/crazyflie2.xml
  // Counter-clockwise from front-left: (d, d), (-d, d), (-d, -d), (d, -d).
  ExpectAllocation(p, {{1, d, -d, k}, {1, d, d, -k}, {1, -d, d, k}, {1, -d, -d, -k}});
  EXPECT_FALSE(p.PlusLayout());
  ExpectSymmetricMixing(p, 4 * d * d, k);
}

TEST(Allocation, HexaFromATestModelIsTheHandMatrix) {
  const VehicleParams p = FromFile("tests/vehicle/models/hexa.xml");
  const double l = 0.25, c = 0.02, h = l * std::sqrt(3.0) / 2;  // tests/vehicle/models/hexa.xml
  ExpectAllocation(p, {{1, 0, -l, -c}, {1, h, -l / 2, c}, {1, h, l / 2, -c},
                       {1, 0, l, c}, {1, -h, l / 2, -c}, {1, -h, -l / 2, c}});
  EXPECT_NEAR(p.mass_kg, 2.0, 1e-12);
  ExpectSymmetricMixing(p, 3 * l * l, c);  // sum of sin^2 over six rotors 60 deg apart = 3
}

class Layouts : public ::testing::TestWithParam<const char*> {};

TEST_P(Layouts, HoverGivesEveryRotorMgOverN) {
  const VehicleParams p = FromFile(GetParam());
  const double mg = p.mass_kg * p.gravity_mps2;
  const MixerOutput out = Mix(p, mg, 0, 0, 0);
  EXPECT_FALSE(out.saturated);
  for (int i = 0; i < p.rotor_count; ++i) {
    EXPECT_NEAR(out.u[i] * p.thrust_gain_n, mg / p.rotor_count, 1e-12) << "rotor " << i;
  }
  for (int i = p.rotor_count; i < kMaxRotors; ++i) EXPECT_EQ(out.u[i], 0.0);
  EXPECT_NEAR(p.HoverCommand() * p.thrust_gain_n, mg / p.rotor_count, 1e-12);
}

TEST_P(Layouts, PureYawTorqueAlternatesTheThrustsAndMakesNothingElse) {
  const VehicleParams p = FromFile(GetParam());
  const double mg = p.mass_kg * p.gravity_mps2;
  const double c = std::fabs(p.rotors[0].yaw_moment_m);
  const double tz = 0.1 * mg * c;  // 10 % of the collective's worth: inside the limits
  const MixerOutput out = Mix(p, mg, 0, 0, tz);
  ASSERT_FALSE(out.saturated);
  std::array<double, kMaxRotors> f{};
  for (int i = 0; i < p.rotor_count; ++i) {
    f[i] = out.u[i] * p.thrust_gain_n;
    // By hand: each rotor carries tz / (N c) more if it reacts +z, less if -z, alternately.
    const double sign = (i % 2 == 0 ? 1.0 : -1.0) * (p.rotors[0].yaw_moment_m > 0 ? 1.0 : -1.0);
    EXPECT_NEAR(f[i] - mg / p.rotor_count, sign * tz / (p.rotor_count * c), 1e-12) << "rotor " << i;
  }
  const std::array<double, 4> w = Wrench(p, f);
  EXPECT_NEAR(w[0], mg, 1e-12);
  EXPECT_NEAR(w[1], 0.0, 1e-12);
  EXPECT_NEAR(w[2], 0.0, 1e-12);
  EXPECT_NEAR(w[3], tz, 1e-12);
}

// Any unsaturated wrench comes back out of the forward map: the mixer inverts B.
TEST_P(Layouts, UnsaturatedWrenchesRoundTrip) {
  const VehicleParams p = FromFile(GetParam());
  const double mg = p.mass_kg * p.gravity_mps2, arm = p.arm_m, c = std::fabs(p.rotors[0].yaw_moment_m);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  for (int k = 0; k < 200; ++k) {
    const double t = mg * (1 + 0.2 * u(rng)), tx = 0.05 * mg * arm * u(rng), ty = 0.05 * mg * arm * u(rng),
                 tz = 0.05 * mg * c * u(rng);
    const MixerOutput out = Mix(p, t, tx, ty, tz);
    if (out.saturated) continue;
    ++checked;
    std::array<double, kMaxRotors> f{};
    for (int i = 0; i < p.rotor_count; ++i) f[i] = out.u[i] * p.thrust_gain_n;
    const std::array<double, 4> w = Wrench(p, f);
    EXPECT_NEAR(w[0], t, 1e-9);
    EXPECT_NEAR(w[1], tx, 1e-9);
    EXPECT_NEAR(w[2], ty, 1e-9);
    EXPECT_NEAR(w[3], tz, 1e-9);
  }
  EXPECT_GE(checked, 150);
}

INSTANTIATE_TEST_SUITE_P(Models, Layouts,
                         ::testing::Values("models/qball_x4.xml", "models/crazyflie2.xml",
                                           "tests/vehicle/models/hexa.xml"));

// The "+" closed form the Qball flies (kept operation for operation, so its logs stay bit for
// bit) equals the general pseudo-inverse of its layout.
TEST(Allocation, PlusClosedFormEqualsThePseudoInverse) {
  const VehicleParams p = FromFile("models/qball_x4.xml");
  ASSERT_TRUE(p.PlusLayout());
  const MixingMatrix m = MixingFromAllocation(p);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 100; ++k) {
    const double t = 13.7 * (1 + 0.2 * u(rng)), tx = 0.1 * u(rng), ty = 0.1 * u(rng), tz = 0.05 * u(rng);
    const MixerOutput out = Mix(p, t, tx, ty, tz);
    if (out.saturated) continue;
    for (int i = 0; i < 4; ++i) {
      const double general = m[i][0] * t + m[i][1] * tx + m[i][2] * ty + m[i][3] * tz;
      EXPECT_NEAR(out.u[i] * p.thrust_gain_n, general, 1e-12) << "rotor " << i;
    }
  }
}

std::string BindError(const std::string& xml) {
  MjModelPtr m = LoadModelFromString(xml, "m.xml");
  try {
    VehicleBinding::FromModel(m.get(), "", "m.xml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Four rotors on the axes; gear yaw signs and gains as given.
std::string Quad(const std::array<double, 4>& yaw, const std::array<double, 4>& gain) {
  const char* pos[4] = {"0.2 0 0", "0 0.2 0", "-0.2 0 0", "0 -0.2 0"};
  std::string sites, acts;
  for (int i = 0; i < 4; ++i) {
    sites += "<site name='r" + std::to_string(i) + "' pos='" + pos[i] + "'/>";
    acts += "<general name='m" + std::to_string(i) + "' site='r" + std::to_string(i) + "' gear='0 0 1 0 0 " +
            std::to_string(yaw[i]) + "' gainprm='" + std::to_string(gain[i]) + "' ctrlrange='0 0.05' ctrllimited='true'/>";
  }
  return "<mujoco><worldbody><body name='b' pos='0 0 1'><freejoint/><geom type='sphere' size='0.1' mass='1'/>" +
         sites + "</body></worldbody><actuator>" + acts + "</actuator></mujoco>";
}

TEST(Allocation, LayoutsThatCannotMakeEveryTorqueAreRejected) {
  EXPECT_EQ(BindError(Quad({-0.03, 0.03, -0.03, 0.03}, {100, 100, 100, 100})), "");
  // All rotors spinning the same way: no yaw torque without changing the collective.
  EXPECT_NE(BindError(Quad({0.03, 0.03, 0.03, 0.03}, {100, 100, 100, 100})).find("rank-deficient"),
            std::string::npos);
  EXPECT_NE(BindError(Quad({-0.03, 0.03, -0.03, 0.03}, {100, 90, 100, 100})).find("gainprm"), std::string::npos);
}

}  // namespace
}  // namespace tacsim
