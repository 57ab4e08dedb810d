#include "src/sysid/experiment.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "src/vehicle/plant_model.h"
#include "src/sysid/report.h"

namespace tacsim::sysid {
namespace {

SysidConfig FromYaml(const std::string& text) {
  YamlMap m(YAML::Load(text), "sysid.yaml", "sysid");
  return ReadSysidConfig(m, 7);
}

// A synthetic flight: each axis follows x'' = b xd - a1 x' - a0 x exactly (thesis models),
// integrated by explicit Euler at 1 ms (the plant the simulator's loops are tuned towards).
FlightSamples SyntheticFlight(const ExperimentPlan& plan, double ts_s) {
  const PlantModel thesis;
  FlightSamples s;
  s.ts_s = ts_s;
  Eigen::Vector3d pos = plan.hover_m, vel = Eigen::Vector3d::Zero();
  const double dt = 0.001;
  const int per_sample = static_cast<int>(std::lround(ts_s / dt));
  const int n = static_cast<int>(std::lround(plan.duration_s / ts_s));
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d sp = plan.SetpointAt(k * ts_s);
    s.setpoint_m.push_back(sp);
    s.position_m.push_back(pos);
    for (int i = 0; i < per_sample; ++i) {
      for (int ax = 0; ax < 2; ++ax) {
        const AxisModel& m = ax == 0 ? thesis.x : thesis.y;
        const double e = sp(ax) - plan.hover_m(ax), x = pos(ax) - plan.hover_m(ax);
        const double acc = m.b * e - m.a1 * vel(ax) - m.a0 * x;
        pos(ax) += dt * vel(ax);
        vel(ax) += dt * acc;
      }
    }
  }
  return s;
}

TEST(ExperimentTest, ConfigDefaultsAndErrors) {
  const SysidConfig c = FromYaml("{}");
  EXPECT_EQ(c.step.count, 6);
  EXPECT_EQ(c.identify.order.na, 2);
  EXPECT_EQ(c.axes, (std::vector<int>{0, 1}));
  const SysidConfig p = FromYaml("signal: prbs\nprbs: {bits: 40}\nmodel: {method: oe}\naxes: [y]\n");
  EXPECT_TRUE(p.prbs);
  EXPECT_EQ(p.prbs_spec.bits, 40);
  EXPECT_EQ(p.prbs_spec.seed, 7u);
  EXPECT_EQ(p.identify.method, FitMethod::kOutputError);
  EXPECT_EQ(p.axes, (std::vector<int>{1}));
  EXPECT_THROW(FromYaml("steps: {count: 2, validation_steps: 2}"), InputError);
  EXPECT_THROW(FromYaml("steps: {amplitud_m: 1}"), InputError);
  EXPECT_THROW(FromYaml("axes: [z]"), InputError);
  EXPECT_THROW(FromYaml("signal: chirp"), InputError);
}

TEST(ExperimentTest, PlanSwitchesOnTheTacticClockAndHoldsTheOtherAxis) {
  SysidConfig c = FromYaml("steps: {amplitude_m: 0.5, hold_s: 10, count: 4, lead_in_s: 5}");
  const ExperimentPlan plan = MakePlan(c, Eigen::Vector3d(1.0, -1.0, 0.6), 0.5);
  ASSERT_EQ(plan.axes.size(), 2u);
  EXPECT_DOUBLE_EQ(plan.duration_s, 2 * (5.0 + 40.0));
  EXPECT_EQ(plan.SetpointAt(4.9), Eigen::Vector3d(1.0, -1.0, 0.6));
  EXPECT_EQ(plan.SetpointAt(5.0), Eigen::Vector3d(1.5, -1.0, 0.6));   // x steps, y held
  EXPECT_EQ(plan.SetpointAt(25.0), Eigen::Vector3d(0.5, -1.0, 0.6));  // x - amplitude
  EXPECT_EQ(plan.SetpointAt(50.0), Eigen::Vector3d(1.0, -0.5, 0.6));  // y steps, x held
  EXPECT_DOUBLE_EQ(plan.axes[0].validation_start_s, 5.0 + 2 * 10.0);
  // The waypoints reproduce the plan at every switching time.
  const YAML::Node wps = WaypointsParams(plan)["waypoints"];
  for (const auto& w : wps) {
    const double t = w["time_s"].as<double>();
    const Eigen::Vector3d p(w["position_m"][0].as<double>(), w["position_m"][1].as<double>(),
                            w["position_m"][2].as<double>());
    EXPECT_LT((p - plan.SetpointAt(t)).norm(), 1e-12) << "t = " << t;
  }
  // A hold that is not a multiple of the tactic period is refused.
  c.step.hold_s = 10.3;
  EXPECT_THROW(MakePlan(c, Eigen::Vector3d::Zero(), 0.5), InputError);
}

TEST(ExperimentTest, SyntheticFlightReidentifiesAndWritesOutputs) {
  const SysidConfig c = FromYaml("sample_time_s: 0.1\nsteps: {count: 4, validation_steps: 1}");
  const ExperimentPlan plan = MakePlan(c, Eigen::Vector3d(0.5, 0.0, 0.6), 0.5);
  const FlightSamples samples = SyntheticFlight(plan, c.sample_time_s);
  SysidResult result;
  result.config = c;
  result.source = "synthetic";
  for (const AxisPlan& a : plan.axes) {
    const AxisRecords rec = ExtractAxis(samples, plan, a);
    EXPECT_EQ(rec.split, static_cast<int>(std::lround((5.0 + 3 * 15.0) / 0.1)));
    result.axes.push_back(IdentifyRecords(rec, c.identify));
  }
  // Euler at 1 ms is not the exact continuous plant: allow 1 % per coefficient.
  for (const AxisResult& r : result.axes) {
    for (double e : ThesisErrorsPct(r.id.thesis_form, r.records.axis)) EXPECT_LT(std::abs(e), 1.0);
    EXPECT_GT(r.id.fit_pct, 99.0);
  }
  const std::string dir = std::string(TACSIM_BINARY_DIR) + "/test_out/sysid_synthetic";
  std::filesystem::remove_all(dir);
  WriteSysidOutputs(result, dir, GnuplotAvailable());
  const PlantModel m = LoadPlantModel(dir + "/model.yaml");  // the tactics' reader
  EXPECT_NEAR(m.x.a0, 1.7116, 0.02);
  EXPECT_NEAR(m.y.b, 0.4973, 0.005);
  std::ifstream json(dir + "/sysid.json");
  const std::string text((std::istreambuf_iterator<char>(json)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"x\": {\"num\": ["), std::string::npos) << text;
  EXPECT_NE(text.find("\"fit_pct\""), std::string::npos);
  if (GnuplotAvailable()) {
    std::ifstream png(dir + "/sysid_x.png", std::ios::binary);
    char sig[4] = {};
    png.read(sig, 4);
    EXPECT_EQ(std::string(sig + 1, 3), "PNG");
  }
}

}  // namespace
}  // namespace tacsim::sysid
