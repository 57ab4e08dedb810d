// The safety layer broadcasts an MPC tactic's own prediction (src/safety/README.md, Radio): on
// the identified plant that prediction is where the vehicle then flies, far closer than the
// closed-loop prediction of the held setpoint; in 6-DOF flight what a neighbour receives is that
// prediction, resampled at the layer's step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "controllers/registry.h"
#include "src/io/scenario.h"
#include "src/safety/closed_loop.h"
#include "src/sim/simulation.h"
#include "tests/nan_aware.h"
#include "tests/harness/tactic_harness.h"

namespace tacsim {
namespace {

std::string Scene(const std::string& rel) { return std::string(TACSIM_SOURCE_DIR) + "/scenes/" + rel; }

TEST(BroadcastPrediction, AnMpcTacticPredictsItsOwnFlightOnThePlant) {
  constexpr int kAhead = 6;  // 3 s at the 0.5 s tactic period (the layer's default horizon)
  for (const char* tactic : {"encircle_fl", "encircle_nmpc", "encircle_tsl"}) {
    testing::FlightSetup s;
    s.tactic = tactic;
    s.params_yaml = "{radius_m: 1.5, omega_radps: 0.3}";
    s.starts = {Eigen::Vector3d(3.0, 1.0, 0.0)};  // off the circle: a transient to predict
    s.target_m = Eigen::Vector3d::Zero();
    s.duration_s = 40.0;
    s.predict_steps = kAhead;
    const testing::Flight f = testing::FlyOnPlant(s);
    ASSERT_TRUE(f.finite) << tactic;
    const ClosedLoopPredictor held(s.plant, s.period_s, kAhead);
    double mpc_sum = 0.0, held_sum = 0.0, mpc_late = 0.0, start_err = 0.0;
    int compared = 0;
    for (size_t k = 0; k + kAhead < f.samples.size(); ++k) {
      const auto& pred = f.samples[k].predicted[0];
      if (!pred) continue;
      ASSERT_EQ(static_cast<int>(pred->size()), kAhead + 1);
      const Eigen::Vector2d p0 = f.samples[k].position[0].head<2>();
      std::vector<Eigen::Vector2d> hp;
      held.Predict(p0, f.samples[k].velocity[0].head<2>(), f.samples[k].setpoint[0].head<2>(), &hp);
      start_err = testing::MaxOrNaN(start_err, ((*pred)[0] - p0).norm());
      for (int i = 1; i <= kAhead; ++i) {
        const Eigen::Vector2d actual = f.samples[k + i].position[0].head<2>();
        mpc_sum += ((*pred)[i] - actual).norm();
        held_sum += (hp[i] - actual).norm();
        if (f.samples[k].t_s >= 0.5 * s.duration_s) {
          mpc_late = testing::MaxOrNaN(mpc_late, ((*pred)[i] - actual).norm());
        }
      }
      ++compared;
    }
    // Encircling from the first step on (the target is seen from the start).
    EXPECT_GE(compared, static_cast<int>(f.samples.size()) - kAhead - 2) << tactic;
    // It starts where the vehicle is (the plant observer's estimate of a noise-free plant) ...
    EXPECT_LT(start_err, 0.01) << tactic;
    // ... and stays far closer to the flight than the held setpoint's response does.
    const double mpc_mean = mpc_sum / (compared * kAhead), held_mean = held_sum / (compared * kAhead);
    EXPECT_LT(mpc_mean, 0.5 * held_mean) << tactic;
    // On the circle, FL and NMPC predict in the inner loop's exact double integrators: only the
    // later re-planning differs. TSL's Taylor linearizations are its own model error.
    if (std::string(tactic) != "encircle_tsl") {
      EXPECT_LT(mpc_late, 0.02) << tactic;
    }
    std::printf("%s: mean error over 3 s ahead: MPC %.3f m, held setpoint %.3f m; worst on the "
                "circle (last half) %.3f m\n", tactic, mpc_mean, held_mean, mpc_late);
  }
}

struct Broadcast {
  const char* scene;
  std::vector<std::string> overrides;
  int sender, receiver;
};

class SixDofBroadcast : public ::testing::TestWithParam<Broadcast> {};

TEST_P(SixDofBroadcast, WhatANeighbourReceivesIsTheTacticsOwnPrediction) {
  const Broadcast& c = GetParam();
  const Scenario sc = LoadScenario(Scene(c.scene), c.overrides);
  const SafetyConfig safety = sc.safety;
  Simulation sim(sc, MakeTactic);
  const double dt = sim.model()->opt.timestep;
  const long period_ms = std::lround(1000.0 * safety.broadcast_period_s);
  std::map<long, std::vector<Eigen::Vector2d>> own;  // by broadcast time [ms]
  double last_stamp = -1.0;
  long compared = 0, mismatched = 0;
  sim.AddObserver([&](const Simulation& s) {
    // The ticks of the step just taken, at the runner's own clock (step count x dt).
    const long step = std::lround(s.time_s() / dt) - 1;
    const double t = step * dt;
    const long ms = std::lround(1000.0 * t);
    const VehicleRuntime& v = s.vehicles()[c.sender];
    if (ms % period_ms == 0 && !v.deflected && t >= s.tactic_start_s() - 1e-9) {
      if (auto p = v.tactic->PredictedPath(t, safety.step_s, safety.Steps())) own[ms] = *p;
    }
    const PredictedTrajectory* got = s.vehicles()[c.receiver].known->Get(c.sender);
    if (got == nullptr || got->stamp_s == last_stamp) return;
    last_stamp = got->stamp_s;
    const auto it = own.find(std::lround(1000.0 * got->stamp_s));
    if (it == own.end()) return;  // not an MPC prediction (take-off, holding, deflected)
    ++compared;
    bool same = got->position_m.size() == it->second.size();
    for (size_t k = 0; same && k < it->second.size(); ++k) {
      same = got->position_m[k].head<2>() == it->second[k];
    }
    if (!same) ++mismatched;
  });
  sim.Run();
  EXPECT_GT(compared, 50) << c.scene;
  EXPECT_EQ(mismatched, 0) << c.scene;
}

std::string CaseName(const ::testing::TestParamInfo<Broadcast>& info) {
  static const char* const kNames[] = {"encircle_fl", "encircle_nmpc", "encircle_tsl", "formation_follower"};
  return kNames[info.index];
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, SixDofBroadcast,
    ::testing::Values(Broadcast{"thesis/fl_3uav.yaml", {"duration_s=15"}, 0, 1},
                      Broadcast{"thesis/fl_3uav.yaml",
                                {"duration_s=15", "vehicle_defaults.tactic.type=encircle_nmpc"}, 0, 1},
                      Broadcast{"thesis/tsl_2uav.yaml", {"duration_s=15"}, 1, 0},
                      Broadcast{"thesis/formation_triangle.yaml", {"duration_s=20"}, 0, 1}),
    CaseName);

}  // namespace
}  // namespace tacsim
