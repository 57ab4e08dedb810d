#include "tests/harness/tactic_harness.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <memory>
#include <sstream>

#include "controllers/registry.h"
#include "src/io/scenario.h"
#include "src/yaml/yaml_reader.h"
#include "src/sim/simulation.h"

namespace tacsim::testing {
namespace {

// x'' = -a1 x' - a0 x + b Xd per axis (thesis eq. 3.13/3.14 as a differential equation).
Eigen::Vector2d Acceleration(const PlantModel& m, const Eigen::Vector2d& p, const Eigen::Vector2d& v,
                             const Eigen::Vector2d& sp) {
  return {-m.x.a1 * v.x() - m.x.a0 * p.x() + m.x.b * sp.x(), -m.y.a1 * v.y() - m.y.a0 * p.y() + m.y.b * sp.y()};
}

Observation Observe(double t, int i, const Eigen::Vector2d& p, const Eigen::Vector2d& v, double z,
                    const PositionSetpoint& tracked, const std::optional<Eigen::Vector3d>& target) {
  Observation o;
  o.time_s = t;
  o.self_index = i;
  o.estimate.position_m = Eigen::Vector3d(p.x(), p.y(), z);
  o.estimate.velocity_mps = Eigen::Vector3d(v.x(), v.y(), 0.0);
  o.tracked_setpoint = tracked;
  o.cruise_altitude_m = z;
  if (target) o.target = TargetObservation{t, *target};
  return o;
}

std::string Vec(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(17);
  s << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return s.str();
}

}  // namespace

std::vector<double> Flight::Diagnostic(int vehicle, const std::string& name) const {
  std::vector<double> out;
  const auto& names = diagnostic_names.at(vehicle);
  for (size_t k = 0; k < names.size(); ++k) {
    if (names[k] != name) continue;
    for (const auto& s : samples) out.push_back(s.diagnostics[vehicle][k]);
  }
  return out;
}

void PlantRk4Step(const PlantModel& plant, const Eigen::Vector2d& setpoint_m, double h, Eigen::Vector2d* p,
                  Eigen::Vector2d* v) {
  auto acc = [&](const Eigen::Vector2d& pp, const Eigen::Vector2d& vv) {
    return Acceleration(plant, pp, vv, setpoint_m);
  };
  const Eigen::Vector2d k1p = *v, k1v = acc(*p, *v);
  const Eigen::Vector2d k2p = *v + h / 2 * k1v, k2v = acc(*p + h / 2 * k1p, k2p);
  const Eigen::Vector2d k3p = *v + h / 2 * k2v, k3v = acc(*p + h / 2 * k2p, k3p);
  const Eigen::Vector2d k4p = *v + h * k3v, k4v = acc(*p + h * k3p, k4p);
  *p += h / 6 * (k1p + 2 * k2p + 2 * k3p + k4p);
  *v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
}

Flight FlyOnPlant(const FlightSetup& setup) {
  const int n = static_cast<int>(setup.starts.size());
  const double z = setup.cruise_altitude_m;
  Flight f;
  std::vector<std::unique_ptr<Tactic>> tactics;
  for (int i = 0; i < n; ++i) {
    TacticContext ctx;
    ctx.self_index = i;
    ctx.team_size = n;
    ctx.vehicle_name = std::string("q").append(std::to_string(i + 1));  // not "q" + ...: GCC 12 -Wrestrict false positive
    ctx.initial_position_m = setup.starts[i];
    ctx.period_s = setup.period_s;
    ctx.inner_period_s = setup.inner_period_s;
    ctx.cruise_altitude_m = z;
    ctx.plant = setup.plant;
    YamlMap params(LoadYamlString(setup.params_yaml, "harness.yaml"), "harness.yaml", "tactic.params");
    tactics.push_back(MakeTactic(setup.tactic, ctx, params));
    params.Finish();
    f.diagnostic_names.push_back(tactics.back()->DiagnosticNames());
  }
  std::vector<Eigen::Vector2d> p(n), v(n, Eigen::Vector2d::Zero());
  std::vector<PositionSetpoint> sp(n);
  for (int i = 0; i < n; ++i) {
    p[i] = setup.starts[i].head<2>();
    sp[i].position_m = Eigen::Vector3d(p[i].x(), p[i].y(), z);
  }
  std::vector<Message> mail;
  const int inner_per_step = static_cast<int>(std::lround(setup.period_s / setup.inner_period_s));
  const int substeps = std::max(1, static_cast<int>(std::lround(setup.inner_period_s / 0.001)));
  const int steps = static_cast<int>(std::lround(setup.duration_s / setup.period_s));
  for (int k = 0; k <= steps; ++k) {
    const double t0 = k * setup.period_s;
    std::vector<Message> next_mail;
    FlightSample s;
    s.t_s = t0;
    for (int i = 0; i < n; ++i) {
      Observation obs = Observe(t0, i, p[i], v[i], z, sp[i], setup.target_m);
      for (const Message& m : mail) {
        if (m.sender != i) obs.inbox.push_back(m);
      }
      Command cmd = tactics[i]->Step(obs);
      if (cmd.setpoint.position_m.allFinite()) sp[i] = cmd.setpoint;
      if (cmd.mpc_failed) ++f.mpc_failures;
      for (Message& m : cmd.outgoing) {
        m.sender = i;
        m.sent_time_s = t0;
        next_mail.push_back(m);
      }
      s.position.push_back(Eigen::Vector3d(p[i].x(), p[i].y(), z));
      s.velocity.push_back(Eigen::Vector3d(v[i].x(), v[i].y(), 0.0));
      s.setpoint.push_back(sp[i].position_m);
      s.mode.push_back(cmd.mode);
      s.diagnostics.push_back(cmd.diagnostics);
      if (setup.predict_steps > 0) {
        s.predicted.push_back(tactics[i]->PredictedPath(t0, setup.period_s, setup.predict_steps));
      }
    }
    mail = std::move(next_mail);
    f.samples.push_back(std::move(s));
    if (k == steps) break;
    for (int j = 0; j < inner_per_step; ++j) {
      const double ti = t0 + j * setup.inner_period_s;
      for (int i = 0; i < n; ++i) {
        if (j > 0 && tactics[i]->HasInnerLoop()) {
          const PositionSetpoint in = tactics[i]->InnerStep(Observe(ti, i, p[i], v[i], z, sp[i], setup.target_m));
          if (in.position_m.allFinite()) sp[i] = in;
        }
        const double h = setup.inner_period_s / substeps;
        for (int q = 0; q < substeps; ++q) PlantRk4Step(setup.plant, sp[i].position_m.head<2>(), h, &p[i], &v[i]);
        if (!p[i].allFinite() || !v[i].allFinite()) {
          f.finite = false;
          return f;
        }
      }
    }
  }
  return f;
}

Flight FlyIn6Dof(const FlightSetup& setup) {
  const double takeoff_s = 5.0;
  std::ostringstream y;
  y.precision(17);
  y << "name: harness\nduration_s: " << takeoff_s + setup.duration_s + 1e-9 << "\n"
    << "rates: {tactic_period_s: " << setup.period_s
    << ", low_level_hz: " << std::lround(1.0 / setup.inner_period_s) << "}\n"
    << "flight: {altitude_m: " << setup.cruise_altitude_m << ", takeoff_s: " << takeoff_s << "}\n";
  if (setup.target_m) y << "target: {motion: stationary, position_m: " << Vec(*setup.target_m) << "}\n";
  y << "vehicle_defaults: {tactic: {type: " << setup.tactic << ", params: " << setup.params_yaml << "}}\n"
    << "vehicles:\n";
  for (size_t i = 0; i < setup.starts.size(); ++i) {
    y << "  - {name: q" << i + 1 << ", position_m: " << Vec(setup.starts[i]) << "}\n";
  }
  const Scenario sc = ParseScenario(LoadYamlString(y.str(), "harness.yaml"), "harness.yaml");
  Simulation sim(sc, MakeTactic);
  Flight f;
  for (const auto& v : sim.vehicles()) f.diagnostic_names.push_back(v.diag_names);
  const long per_tactic = std::lround(setup.period_s / sim.model()->opt.timestep);
  long step = 0;
  sim.AddObserver([&](const Simulation& s) {
    ++step;
    // The sample after the physics step that followed the tactic tick at step - 1.
    if (s.time_s() < takeoff_s || (step - 1) % per_tactic != 0) return;
    FlightSample fs;
    fs.t_s = s.time_s();
    for (const auto& v : s.vehicles()) {
      fs.position.push_back(v.truth.position_m);
      fs.velocity.push_back(v.truth.velocity_mps);
      fs.setpoint.push_back(v.setpoint.position_m);
      fs.mode.push_back(v.mode);
      fs.diagnostics.push_back(v.diagnostics);
      f.finite = f.finite && v.truth.position_m.allFinite();
    }
    f.samples.push_back(std::move(fs));
  });
  sim.Run();
  for (const auto& v : sim.vehicles()) f.finite = f.finite && !v.crashed;
  return f;
}

}  // namespace tacsim::testing
