// End to end: the default sysid experiment flown in the full simulator (6-DOF MuJoCo Qball-X4,
// PID cascade, motor lag) re-identifies the thesis' models (the sysid acceptance targets).
#include "src/sysid/sysid_run.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "controllers/registry.h"
#include "src/vehicle/plant_model.h"

namespace tacsim::sysid {
namespace {

std::string ErrorOf(const SysidRequest& request) {
  try {
    LoadSysidSetup(request);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SysidRunTest, DefaultExperimentMatchesTheThesisModels) {
  // scenes/sysid.yaml as shipped: 1 m steps held 15 s, 0.1 s samples, ARX + output error.
  const SysidSetup setup = LoadSysidSetup(SysidRequest{});
  const SysidResult result = RunSysid(setup, MakeTactic);
  ASSERT_EQ(result.axes.size(), 2u);
  for (const AxisResult& r : result.axes) {
    SCOPED_TRACE(AxisName(r.records.axis));
    ASSERT_TRUE(r.id.has_thesis_form);
    // Acceptance: within 10 % per coefficient of eq. 3.13 / 3.14, validation fit above 90 %.
    for (double err_pct : ThesisErrorsPct(r.id.thesis_form, r.records.axis)) {
      EXPECT_LT(std::abs(err_pct), 10.0);
    }
    EXPECT_GT(r.id.fit_pct, 90.0);
    EXPECT_FALSE(r.id.poor_fit);
    // The validation data are held out: later in time than every estimation sample.
    EXPECT_GT(r.records.validation.y.size(), 100u);
    EXPECT_EQ(r.records.split, static_cast<int>(r.records.estimation.y.size()));
  }
  const std::string dir = std::string(TACSIM_BINARY_DIR) + "/test_out/sysid_run";
  std::filesystem::remove_all(dir);
  WriteSysidOutputs(result, dir, /*plot=*/false);
  const PlantModel m = LoadPlantModel(dir + "/model.yaml");
  EXPECT_NEAR(m.x.a0, result.axes[0].id.thesis_form.a0, 1e-8);
  EXPECT_NEAR(m.y.b, result.axes[1].id.thesis_form.b, 1e-8);
}

TEST(SysidRunTest, BadSettingsFailBeforeFlyingAndNameTheKey) {
  SysidRequest r;
  r.overrides = {"sysid.steps.hold_s=10.25"};  // not a multiple of the 0.5 s tactic period
  EXPECT_NE(ErrorOf(r).find("multiple of 0.5"), std::string::npos) << ErrorOf(r);
  r.overrides = {"sysid.steps.hold=10"};
  EXPECT_NE(ErrorOf(r).find("hold"), std::string::npos) << ErrorOf(r);
  r.overrides = {"sysid.sample_time_s=0.002"};  // not a multiple of the 5 ms low-level period
  EXPECT_NE(ErrorOf(r).find("low-level"), std::string::npos) << ErrorOf(r);
  r.overrides = {};
  r.vehicle_model_path = "/nonexistent/qball.xml";
  EXPECT_NE(ErrorOf(r).find("--vehicle-model"), std::string::npos) << ErrorOf(r);
}

}  // namespace
}  // namespace tacsim::sysid
