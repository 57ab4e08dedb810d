// The one explicit list of built-in tactics (the pattern of mujoco_mpc's tasks.cc, whose
// GetTasks() lists every task of the app).
#include "controllers/registry.h"

#include <mutex>
#include <set>

#include "controllers/encircle_fl/encircle_fl.h"
#include "controllers/encircle_nmpc/encircle_nmpc.h"
#include "controllers/encircle_tsl/encircle_tsl.h"
#include "controllers/formation/formation.h"
#include "controllers/hover/hover.h"
#include "controllers/switching/switching.h"
#include "controllers/waypoints/waypoints.h"
#include "src/common/paths.h"
#include "src/vehicle/plant_model.h"

namespace tacsim {

namespace {

const std::vector<TacticEntry>& BuiltinTactics() {
  static const std::vector<TacticEntry> kEntries = {
      {"formation", "leader-follower formation flight, LMPC on the error dynamics (thesis 3.2.3)",
       formation::MakeFormationTactic,
       {"{role: leader, route: {speed_mps: 0.2, heading_rad: 0.5}}",
        "{role: leader, route: {speed_mps: 0.2, waypoints_m: [1, 0, 1, 1], loop: true}}",
        "{role: follower, leader_index: 0, offset_m: [-1, 0]}",
        "{role: follower, leader_index: 0, formation: triangle, slot: 1, spacing_m: 1}"}},
      {"switching",
       "decentralized formation -> encirclement switching, Algorithm 1 (thesis 3.3)",
       switching::MakeSwitchingTactic,
       {"{role: leader, route: {speed_mps: 0.2, heading_rad: 0.5}, encircle: {radius_m: 1, omega_radps: 0.1}}",
        "{role: follower, leader_index: 0, formation: line_abreast, slot: 1, spacing_m: 1, "
        "encircle: {radius_m: 1, omega_radps: 0.1}}"}},
      {"hover", "hold one point", hover::MakeHoverTactic},
      {"waypoints", "timed setpoint steps (step tests, sysid)", waypoints::MakeWaypointsTactic,
       {"{waypoints: [{time_s: 1, position_m: [1, 0, 0.6]}]}"}},
      {"encircle_fl",
       "dynamic encirclement: feedback linearization + LMPC, angle-of-separation rule "
       "(thesis 3.2.2.3-3.2.2.4)",
       encircle::MakeEncircleFlTactic,
       {"{radius_m: 1, omega_radps: 0.1}",
        "{radius_m: 1, omega_radps: 0.1, plant_model: " + DataDir() + "/models/plant_thesis.yaml}"}},
      {"encircle_tsl",
       "dynamic encirclement: eight Taylor-series linearizations + LMPCs blended by angle "
       "(thesis 3.2.2.2)",
       encircle::MakeEncircleTslTactic, {"{radius_m: 1, omega_radps: 0.1}"}},
      {"encircle_nmpc",
       "dynamic encirclement: nonlinear MPC (real-time iteration or full SQP) on the polar model, "
       "angle-of-separation rule",
       encircle::MakeEncircleNmpcTactic,
       {"{radius_m: 1, omega_radps: 0.1, solver: rti}", "{radius_m: 1, omega_radps: 0.1, solver: sqp}"}},
  };
  return kEntries;
}

}  // namespace

void RegisterBuiltinTactics() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (const auto& e : BuiltinTactics()) RegisterTactic(e, "built-in");
  });
}

const std::vector<TacticEntry>& TacticRegistry() {
  RegisterBuiltinTactics();
  return RegisteredTactics();
}

std::vector<std::string> TacticNames() {
  RegisterBuiltinTactics();
  return RegisteredTacticNames();
}

std::vector<std::string> TacticExamples(const TacticEntry& entry) {
  return entry.examples.empty() ? std::vector<std::string>{"{}"} : entry.examples;
}

TacticContext DescribeContext() {
  TacticContext ctx;
  ctx.self_index = 1;
  ctx.team_size = 3;
  ctx.vehicle_name = "uav2";
  ctx.plant = LoadPlantModel(DataDir() + "/models/plant_thesis.yaml");
  return ctx;
}

TacticSchema DescribeTactic(const TacticEntry& entry) {
  const TacticContext ctx = DescribeContext();
  TacticSchema schema;
  std::set<std::string> seen;
  for (const std::string& example : TacticExamples(entry)) {
    const std::string source = "tactic " + entry.name + " example";
    YamlMap params(LoadYamlString(example, source), source, "");
    KeyRecorder recorder;
    entry.factory(ctx, params);
    params.Finish();
    for (const KeyRecord& r : recorder.records()) {
      if (r.file != source) continue;  // keys of files read on the way (plant models)
      if (seen.insert(r.path).second) schema.params.push_back(r);
    }
  }
  return schema;
}

std::unique_ptr<Tactic> MakeTactic(const std::string& name, const TacticContext& ctx,
                                   YamlMap& params) {
  RegisterBuiltinTactics();
  return MakeRegisteredTactic(name, ctx, params);
}

}  // namespace tacsim
