// Test helper: an idealized team flying encirclement tactics on the identified linear plant
// x_ddot = -a1 x_dot - a0 x + b Xd per axis (exact, the model the tactics invert), with the
// tactic period, a 200 Hz inner loop with zero-order-held setpoints, perfect state estimates and
// instantaneous, lossless messages. Independent of the 6-DOF runner. Header-only (the test
// programs are built from *_test.cc files only).
#ifndef TACSIM_TESTS_ENCIRCLE_LINEAR_TEAM_SIM_H_
#define TACSIM_TESTS_ENCIRCLE_LINEAR_TEAM_SIM_H_

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <memory>
#include <string>
#include <vector>

#include "controllers/registry.h"
#include "controllers/encircle/polar.h"
#include "src/yaml/yaml_reader.h"
#include "tests/harness/tactic_harness.h"

namespace tacsim::encircle::testing {

struct TeamSample {
  double t = 0.0;
  std::vector<PolarState> polar;    // per vehicle, relative to the true target
  std::vector<Eigen::Vector2d> pos;  // per vehicle
};

struct TeamRun {
  std::vector<TeamSample> samples;  // one per tactic period
  bool finite = true;
  int mpc_failures = 0;
};

struct TeamSetup {
  std::string tactic = "encircle_fl";
  std::string params_yaml;                   // the tactic's parameter map
  std::vector<Eigen::Vector2d> starts;       // initial positions [m]
  std::function<Eigen::Vector2d(double)> target = [](double) { return Eigen::Vector2d::Zero(); };
  double duration_s = 120.0;
  double period_s = 0.5;
  double inner_period_s = 0.005;
  PlantModel model;  // what the tactics are told
  PlantModel truth;  // what the simulated vehicles are
};


// Steady-state statistics over samples with t >= from_s.
struct TeamStats {
  double radius_err_max_pct = 0.0;   // max over vehicles of mean |r - R| / R (as metrics.json)
  double omega_mean_min = 0.0, omega_mean_max = 0.0;  // per-vehicle mean theta_dot [rad/s]
  double separation_err_max_rad = 0.0;  // max |gap - 2 pi / N| over samples
  double min_pair_distance_m = 1e9;     // over the whole run
};


inline TeamRun RunTeam(const TeamSetup& setup) {
  const int n = static_cast<int>(setup.starts.size());
  std::vector<std::unique_ptr<Tactic>> tactics;
  for (int i = 0; i < n; ++i) {
    TacticContext ctx;
    ctx.self_index = i;
    ctx.team_size = n;
    ctx.initial_position_m = Eigen::Vector3d(setup.starts[i].x(), setup.starts[i].y(), 0.6);
    ctx.period_s = setup.period_s;
    ctx.inner_period_s = setup.inner_period_s;
    ctx.plant = setup.model;
    YamlMap params(YAML::Load(setup.params_yaml), "test.yaml", "tactic");
    tactics.push_back(MakeTactic(setup.tactic, ctx, params));
    params.Finish();
  }
  std::vector<Eigen::Vector2d> p = setup.starts, v(n, Eigen::Vector2d::Zero()), sp = setup.starts;
  std::vector<Message> mail;
  TeamRun run;
  const int inner_per_step = static_cast<int>(std::lround(setup.period_s / setup.inner_period_s));
  const int substeps = 5;  // RK4 steps per inner period
  const int steps = static_cast<int>(std::lround(setup.duration_s / setup.period_s));
  for (int k = 0; k < steps; ++k) {
    const double t0 = k * setup.period_s;
    std::vector<Message> next_mail;
    for (int i = 0; i < n; ++i) {
      Observation obs;
      obs.time_s = t0;
      obs.self_index = i;
      obs.estimate.position_m = Eigen::Vector3d(p[i].x(), p[i].y(), 0.6);
      obs.estimate.velocity_mps = Eigen::Vector3d(v[i].x(), v[i].y(), 0.0);
      obs.target = TargetObservation{t0, Eigen::Vector3d(setup.target(t0).x(), setup.target(t0).y(), 0)};
      obs.inbox = mail;
      const Command cmd = tactics[i]->Step(obs);
      sp[i] = cmd.setpoint.position_m.head<2>();
      if (cmd.mpc_failed) ++run.mpc_failures;
      next_mail.insert(next_mail.end(), cmd.outgoing.begin(), cmd.outgoing.end());
    }
    mail = std::move(next_mail);
    TeamSample sample;
    sample.t = t0;
    // Relative velocity with the true target velocity (central difference).
    const Eigen::Vector2d tv = (setup.target(t0 + 1e-4) - setup.target(t0 - 1e-4)) / 2e-4;
    for (int i = 0; i < n; ++i) {
      sample.polar.push_back(CartesianToPolar(p[i] - setup.target(t0), v[i] - tv));
      sample.pos.push_back(p[i]);
    }
    run.samples.push_back(sample);
    for (int j = 0; j < inner_per_step; ++j) {
      const double ti = t0 + j * setup.inner_period_s;
      for (int i = 0; i < n; ++i) {
        if (j > 0 && tactics[i]->HasInnerLoop()) {
          Observation obs;
          obs.time_s = ti;
          obs.self_index = i;
          obs.estimate.position_m = Eigen::Vector3d(p[i].x(), p[i].y(), 0.6);
          obs.estimate.velocity_mps = Eigen::Vector3d(v[i].x(), v[i].y(), 0.0);
          sp[i] = tactics[i]->InnerStep(obs).position_m.head<2>();
        }
        const double h = setup.inner_period_s / substeps;
        for (int s = 0; s < substeps; ++s) ::tacsim::testing::PlantRk4Step(setup.truth, sp[i], h, &p[i], &v[i]);
        if (!p[i].allFinite() || !v[i].allFinite()) {
          run.finite = false;
          return run;
        }
      }
    }
  }
  return run;
}

inline TeamStats Stats(const TeamRun& run, double radius_m, double from_s) {
  TeamStats st;
  if (run.samples.empty()) return st;
  const int n = static_cast<int>(run.samples[0].polar.size());
  std::vector<double> r_sum(n, 0.0), w_sum(n, 0.0);
  int count = 0;
  for (const TeamSample& s : run.samples) {
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        st.min_pair_distance_m = std::min(st.min_pair_distance_m, (s.pos[i] - s.pos[j]).norm());
      }
    }
    if (s.t < from_s) continue;
    ++count;
    std::vector<double> th;
    for (int i = 0; i < n; ++i) {
      r_sum[i] += std::abs(s.polar[i].r_m - radius_m);
      w_sum[i] += s.polar[i].theta_dot_radps;
      th.push_back(WrapAngle2Pi(s.polar[i].theta_rad));
    }
    if (n > 1) {
      std::sort(th.begin(), th.end());
      for (int i = 0; i < n; ++i) {
        const double gap = i + 1 < n ? th[i + 1] - th[i] : th[0] + 2 * std::numbers::pi - th[i];
        st.separation_err_max_rad =
            std::max(st.separation_err_max_rad, std::abs(gap - 2 * std::numbers::pi / n));
      }
    }
  }
  st.omega_mean_min = 1e9;
  st.omega_mean_max = -1e9;
  for (int i = 0; i < n; ++i) {
    st.radius_err_max_pct =
        std::max(st.radius_err_max_pct, 100.0 * r_sum[i] / count / radius_m);
    st.omega_mean_min = std::min(st.omega_mean_min, w_sum[i] / count);
    st.omega_mean_max = std::max(st.omega_mean_max, w_sum[i] / count);
  }
  return st;
}

}  // namespace tacsim::encircle::testing

#endif  // TACSIM_TESTS_ENCIRCLE_LINEAR_TEAM_SIM_H_
