// VehicleBinding::FromModel on its own: the Qball model file as MuJoCo compiles it (its numbers
// are the Qball-X4 manual's, models/qball_x4.xml), a shuffled rotor order, and the errors.
#include "src/vehicle/binding.h"

#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <string>

#include "src/common/error.h"
#include "src/sim/compose.h"

namespace tacsim {
namespace {

MjModelPtr LoadFile(const std::string& path) {
  std::array<char, 1000> err{};
  return MjModelPtr(mj_loadXML(path.c_str(), nullptr, err.data(), err.size()));
}

MjModelPtr LoadText(const std::string& xml) { return LoadModelFromString(xml, "m.xml"); }

// A point-mass vehicle "v/" with rotor sites at the given angles [deg] around the body, listed in
// that order as actuators; spin directions alternate around the body (yaw -0.03, +0.03, ...).
std::string Quad(const std::array<int, 4>& deg_order, const std::string& prefix = "v/") {
  std::string sites, acts;
  for (int k = 0; k < 4; ++k) {
    const double a = deg_order[k] * 3.14159265358979 / 180.0;
    const std::string n = prefix + "r" + std::to_string(k);
    sites += "<site name='" + n + "' pos='" + std::to_string(0.2 * std::cos(a)) + " " +
             std::to_string(0.2 * std::sin(a)) + " 0'/>";
    acts += "<general name='" + prefix + "m" + std::to_string(k) + "' site='" + n +
            "' gear='0 0 1 0 0 " + (deg_order[k] / 90 % 2 == 0 ? "-0.03" : "0.03") +
            "' gainprm='100' ctrlrange='0 0.04' ctrllimited='true'/>";
  }
  return "<mujoco><worldbody><body name='" + prefix + "base' pos='0 0 1'><freejoint/>"
         "<geom name='" + prefix + "cage' type='sphere' size='0.1' mass='2'/>" + sites +
         "</body></worldbody><actuator>" + acts + "</actuator></mujoco>";
}

TEST(VehicleBinding, ReadsTheQballModelsParameters) {
  MjModelPtr m = LoadFile(std::string(TACSIM_SOURCE_DIR) + "/models/qball_x4.xml");
  ASSERT_TRUE(m);
  const VehicleBinding b = VehicleBinding::FromModel(m.get(), "", "qball_x4.xml");
  EXPECT_NEAR(b.params.mass_kg, 1.4, 1e-9);       // Qball-X4 manual
  EXPECT_NEAR(b.params.arm_m, 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(b.params.thrust_gain_n, 120.0);
  EXPECT_NEAR(b.params.yaw_moment_m, 0.0333, 1e-12);
  EXPECT_DOUBLE_EQ(b.params.u_max, 0.05);
  EXPECT_NEAR(b.params.gravity_mps2, 9.81, 1e-12);
  EXPECT_GE(b.cage_geom, 0);
  for (int r = 0; r < 4; ++r) {
    EXPECT_EQ(std::string(mj_id2name(m.get(), mjOBJ_ACTUATOR, b.actuator_ids[r])), "motor" + std::to_string(r));
    EXPECT_EQ(m->actuator_trnid[2 * b.actuator_ids[r]], b.site_ids[r]);
  }
}

TEST(VehicleBinding, OrdersRotorsByAngleWhateverTheirOrderInTheFile) {
  MjModelPtr m = LoadText(Quad({180, 0, 270, 90}));
  ASSERT_TRUE(m);
  const VehicleBinding b = VehicleBinding::FromModel(m.get(), "v/", "m.xml");
  // Actuator k sits at angle deg_order[k]: +x is actuator 1, +y 3, -x 0, -y 2.
  EXPECT_EQ(b.actuator_ids[0], 1);
  EXPECT_EQ(b.actuator_ids[1], 3);
  EXPECT_EQ(b.actuator_ids[2], 0);
  EXPECT_EQ(b.actuator_ids[3], 2);
  EXPECT_NEAR(b.params.mass_kg, 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(b.params.thrust_gain_n, 100.0);
  EXPECT_NEAR(b.params.yaw_moment_m, 0.03, 1e-12);
  EXPECT_EQ(b.qpos_adr, 0);
  EXPECT_EQ(b.qvel_adr, 0);
}

std::string BindError(const std::string& xml, const std::string& prefix) {
  MjModelPtr m = LoadText(xml);
  try {
    VehicleBinding::FromModel(m.get(), prefix, "m.xml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(VehicleBinding, RejectsWhatTheMixerCannotFly) {
  EXPECT_EQ(BindError(Quad({0, 90, 180, 270}), "w/"), "m.xml: composed scene has no body for w");
  // An X flies (its own allocation matrix, tests/vehicle/allocation_test.cc).
  EXPECT_EQ(BindError(Quad({45, 135, 225, 315}), "v/"), "");
  std::string three = Quad({0, 90, 180, 270});
  three.erase(three.rfind("<general"), three.rfind("</actuator>") - three.rfind("<general"));
  EXPECT_EQ(BindError(three, "v/"), "m.xml: expected 4 to 8 rotor actuators, found 3");
}

}  // namespace
}  // namespace tacsim
