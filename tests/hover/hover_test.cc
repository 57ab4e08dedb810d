// hover, the template tactic (controllers/hover/README.md): its factory's parameter rules, and
// its flight on the identified plant (against the plant's analytic steady state) and in 6-DOF.
#include <gtest/gtest.h>

#include <string>

#include "controllers/registry.h"
#include "src/yaml/yaml_reader.h"
#include "tests/harness/tactic_harness.h"

namespace tacsim {
namespace {

std::string FactoryError(const std::string& params_yaml) {
  TacticContext ctx;
  YamlMap params(LoadYamlString(params_yaml, "p.yaml"), "p.yaml", "tactic.params");
  try {
    MakeTactic("hover", ctx, params);
    params.Finish();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Hover, DefaultPointIsTheStartAtCruiseAltitude) {
  TacticContext ctx;
  ctx.initial_position_m = {1.5, -2.0, 0.0};
  ctx.cruise_altitude_m = 0.9;
  YamlMap params = YamlMap::Empty("p.yaml", "tactic.params");
  const Command c = MakeTactic("hover", ctx, params)->Step(Observation{});
  EXPECT_EQ(c.setpoint.position_m, Eigen::Vector3d(1.5, -2.0, 0.9));
  EXPECT_EQ(c.setpoint.yaw_rad, 0.0);
  EXPECT_EQ(c.mode, "hover");
  EXPECT_TRUE(c.outgoing.empty());
}

TEST(Hover, BadParametersNameTheKey) {
  EXPECT_NE(FactoryError("{position_m: [0, 0, -1]}").find("key 'tactic.params.position_m': z must be >= 0"),
            std::string::npos);
  EXPECT_NE(FactoryError("{yaw_rad: 9}").find("key 'tactic.params.yaw_rad'"), std::string::npos);
  const std::string misspelt = FactoryError("{positon_m: [0, 0, 1]}");
  EXPECT_NE(misspelt.find("positon_m"), std::string::npos) << misspelt;
  EXPECT_NE(misspelt.find("position_m"), std::string::npos) << misspelt;  // did you mean
  EXPECT_EQ(FactoryError("{position_m: [1, 2, 3], yaw_rad: 0.5}"), "");
}

// On the identified plant x'' = -a1 x' - a0 x + b Xd the vehicle settles where the plant's DC
// gain b / a0 puts it: 1.0198 Xd in x, 1.0 Xd in y for the thesis' eq. 3.13/3.14.
TEST(Hover, SettlesAtThePlantsDcGainOnThePlant) {
  testing::FlightSetup s;
  s.tactic = "hover";
  s.params_yaml = "{position_m: [1.0, -0.5, 0.8]}";
  s.duration_s = 40.0;
  const testing::Flight f = testing::FlyOnPlant(s);
  ASSERT_TRUE(f.finite);
  const Eigen::Vector3d end = f.samples.back().position[0];
  EXPECT_NEAR(end.x(), s.plant.x.b / s.plant.x.a0 * 1.0, 1e-6);
  EXPECT_NEAR(end.y(), s.plant.y.b / s.plant.y.a0 * -0.5, 1e-6);
  EXPECT_EQ(f.samples.back().mode[0], "hover");
}

// In 6-DOF the PID cascade's integral removes the steady-state error: within 2 cm of the point.
TEST(Hover, HoldsThePointInSixDof) {
  testing::FlightSetup s;
  s.tactic = "hover";
  s.params_yaml = "{position_m: [0.5, 0.3, 0.8]}";
  s.duration_s = 20.0;
  const testing::Flight f = testing::FlyIn6Dof(s);
  ASSERT_TRUE(f.finite);
  ASSERT_FALSE(f.samples.empty());
  EXPECT_LT((f.samples.back().position[0] - Eigen::Vector3d(0.5, 0.3, 0.8)).norm(), 0.02);
  EXPECT_EQ(f.samples.back().mode[0], "hover");
}

}  // namespace
}  // namespace tacsim
