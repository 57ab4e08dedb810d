#include "src/sysid/sysid_run.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "src/common/paths.h"
#include "src/yaml/yaml_reader.h"
#include "src/common/interrupt.h"

namespace tacsim::sysid {
namespace {

void RequireMultiple(const std::string& what, double t_s, const std::string& of, double period_s) {
  if (!IsMultipleOf(t_s, period_s)) {
    std::ostringstream msg;
    msg << "sysid: " << what << " (" << t_s << " s) must be a multiple of " << of << " ("
        << period_s << " s)";
    throw InputError(msg.str());
  }
}

std::string AxisGainsJson(const AxisPidGains& g) {
  std::ostringstream s;
  s.precision(10);
  s << "{\"kp\": " << g.kp << ", \"ki\": " << g.ki << ", \"kd\": " << g.kd
    << ", \"setpoint_weight\": " << g.setpoint_weight << ", \"integral_limit\": "
    << g.integral_limit << "}";
  return s.str();
}

}  // namespace

std::string GainsJson(const QballGains& g) {
  std::ostringstream s;
  s.precision(10);
  s << "{\"x\": " << AxisGainsJson(g.x) << ", \"y\": " << AxisGainsJson(g.y)
    << ", \"z\": " << AxisGainsJson(g.z) << ", \"att_kp\": " << g.att_kp
    << ", \"att_kd\": " << g.att_kd << ", \"yaw_kp\": " << g.yaw_kp << ", \"yaw_kd\": "
    << g.yaw_kd << ", \"max_tilt_rad\": " << g.max_tilt_rad << "}";
  return s.str();
}

SysidSetup LoadSysidSetup(const SysidRequest& request) {
  const std::string path = request.scenario_path.empty()
                               ? DataDir() + "/scenes/sysid.yaml"
                               : request.scenario_path;
  YAML::Node root = LoadYamlFile(path);
  for (const auto& o : request.overrides) ApplyOverride(root, o);
  if (!root["vehicles"].IsSequence() || root["vehicles"].size() == 0) {
    throw InputError(path + ": key 'vehicles': the sysid scenario needs a vehicle to identify");
  }
  if (!request.vehicle_model_path.empty()) {
    if (const std::string why = MissingReason(request.vehicle_model_path); !why.empty()) {
      throw InputError("--vehicle-model '" + request.vehicle_model_path + "': " + why);
    }
    root["vehicles"][0]["model"] = std::filesystem::absolute(request.vehicle_model_path).string();
  }
  if (request.prbs) root["sysid"]["signal"] = "prbs";

  // The sysid section is ours; the rest is an ordinary scenario.
  YAML::Node section = root["sysid"];
  root.remove("sysid");
  const Scenario first = ParseScenario(root, path);
  SysidSetup setup;
  YamlMap sysid_map = section.IsDefined() ? YamlMap(section, path, "sysid")
                                          : YamlMap::Empty(path, "sysid");
  setup.config = ReadSysidConfig(sysid_map, first.seed);

  const double ts = setup.config.sample_time_s;
  const double dt = 1.0 / first.rates.physics_hz;
  RequireMultiple("sysid.sample_time_s", ts, "the physics step", dt);
  RequireMultiple("sysid.sample_time_s", ts, "the low-level period", 1.0 / first.rates.low_level_hz);
  RequireMultiple("flight.takeoff_s", first.takeoff_s, "sysid.sample_time_s", ts);
  RequireMultiple("flight.takeoff_s", first.takeoff_s, "rates.tactic_period_s",
                  first.rates.tactic_period_s);

  const VehicleConfig& v = first.vehicles.front();
  const Eigen::Vector3d hover(v.position_m.x(), v.position_m.y(), first.cruise_altitude_m);
  setup.plan = MakePlan(setup.config, hover, first.rates.tactic_period_s);

  YAML::Node tactic;
  tactic["type"] = "waypoints";
  tactic["params"] = WaypointsParams(setup.plan);
  root["vehicles"][0]["tactic"] = tactic;
  // One extra sample time so the last sample's interval is flown too.
  root["duration_s"] = first.takeoff_s + setup.plan.duration_s + ts;
  setup.scenario = ParseScenario(root, path);
  return setup;
}

FlightSamples FlyPlan(const SysidSetup& setup, const TacticMaker& make_tactic,
                      const std::function<void(double, double)>& progress) {
  Simulation sim(setup.scenario, make_tactic);
  const double dt = sim.model()->opt.timestep;
  const double ts = setup.config.sample_time_s;
  const long per_sample = std::lround(ts / dt);
  const long start = std::lround(setup.scenario.takeoff_s / dt);
  const long per_second = std::lround(1.0 / dt);
  const size_t n = static_cast<size_t>(std::lround(setup.plan.duration_s / ts));
  FlightSamples out;
  out.ts_s = ts;
  for (long step = 0; out.position_m.size() < n; ++step) {
    // SIGINT/SIGTERM: stop at this step; a partial step plan identifies nothing, so nothing is written.
    ThrowIfInterrupted("sysid stopped at t = " + std::to_string(sim.time_s()) + " s, nothing written");
    const bool sample = step >= start && (step - start) % per_sample == 0;
    const Eigen::Vector3d truth_m = sim.vehicles().front().truth.position_m;
    // This step runs the tactic and low-level ticks of time t(k): afterwards the vehicle holds
    // the setpoint of [t(k), t(k+1)) and the mocap estimate of t(k).
    sim.Step();
    const VehicleRuntime& v = sim.vehicles().front();
    if (v.crashed || !v.alive) {
      std::ostringstream msg;
      msg << "sysid: vehicle '" << v.name << "' crashed at t = " << sim.time_s()
          << " s (gains or step amplitude too aggressive?)";
      throw std::runtime_error(msg.str());
    }
    if (sample) {
      out.setpoint_m.push_back(v.setpoint.position_m);
      out.position_m.push_back(setup.config.measure_truth ? truth_m : v.estimate.position_m);
    }
    if (progress && (step + 1) % per_second == 0) progress(sim.time_s(), setup.scenario.duration_s);
  }
  return out;
}

SysidResult RunSysid(const SysidSetup& setup, const TacticMaker& make_tactic,
                     const std::function<void(double, double)>& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const FlightSamples samples = FlyPlan(setup, make_tactic, progress);
  SysidResult result;
  result.config = setup.config;
  result.sim_time_s = setup.scenario.duration_s;
  const VehicleConfig& v = setup.scenario.vehicles.front();
  result.source = "tacsim sysid " + setup.scenario.path + " (vehicle " + v.model_path + ")";
  result.gains_json = GainsJson(v.gains);
  for (const AxisPlan& a : setup.plan.axes) {
    result.axes.push_back(IdentifyRecords(ExtractAxis(samples, setup.plan, a), setup.config.identify));
  }
  result.wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace tacsim::sysid
