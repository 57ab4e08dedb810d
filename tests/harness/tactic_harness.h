// Flies a tactic, or a team of them, in a few lines, for tests of tactics:
//
//   testing::FlightSetup s;
//   s.tactic = "hover";
//   s.params_yaml = "{position_m: [1, 0, 0.8]}";
//   const testing::Flight f = testing::FlyOnPlant(s);      // or FlyIn6Dof(s)
//   EXPECT_NEAR(f.samples.back().position[0].x(), 1.0, 1e-3);
//
// FlyOnPlant: every vehicle is the identified closed-loop plant per horizontal axis,
//   x'' = -a1 x' - a0 x + b Xd (thesis eq. 3.13/3.14; a double integrator under position and
//   velocity feedback), integrated with RK4 at 1 kHz, z held at the cruise altitude; perfect
//   estimates, instantaneous lossless messages, the inner loop (if any) at inner_period_s with
//   zero-order-held setpoints. Fast and exact: it tests the tactic's own logic.
// FlyIn6Dof: the real runner (src/sim/simulation.h): MuJoCo 6-DOF Qball-X4s, take-off, the PID
//   cascade, motion capture; the tactic flies from takeoff_s on.
// Both sample every vehicle once per tactic period, right after the tactics stepped.
#ifndef TACSIM_TESTS_HARNESS_TACTIC_HARNESS_H_
#define TACSIM_TESTS_HARNESS_TACTIC_HARNESS_H_

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "src/vehicle/plant_model.h"

namespace tacsim::testing {

struct FlightSetup {
  std::string tactic = "hover";               // registered name
  std::string params_yaml = "{}";             // the tactic's parameter map (every vehicle)
  std::vector<Eigen::Vector3d> starts = {Eigen::Vector3d::Zero()};  // one per vehicle [m]
  double duration_s = 30.0;                   // of the tactic phase [s]
  double period_s = 0.5;                      // tactic period [s]
  double inner_period_s = 0.005;              // low-level period [s]
  double cruise_altitude_m = 0.6;             // [m]
  std::optional<Eigen::Vector3d> target_m;    // a stationary target, seen by every vehicle
  PlantModel plant;                           // what the tactics are told (and, on the plant, are)
  // FlyOnPlant: > 0 records each tactic's PredictedPath() after every Step(), at that time and
  // this many tactic periods ahead (FlightSample::predicted).
  int predict_steps = 0;
};

struct FlightSample {
  double t_s = 0.0;
  std::vector<Eigen::Vector3d> position, velocity, setpoint;  // per vehicle
  std::vector<std::string> mode;
  std::vector<std::vector<double>> diagnostics;               // per vehicle, DiagnosticNames order
  std::vector<std::optional<std::vector<Eigen::Vector2d>>> predicted;  // per vehicle (predict_steps)
};

struct Flight {
  std::vector<FlightSample> samples;
  std::vector<std::vector<std::string>> diagnostic_names;     // per vehicle
  bool finite = true;                                         // states stayed finite
  int mpc_failures = 0;                                       // counted by FlyOnPlant
  // One diagnostic of one vehicle over the samples (NaN where not applicable); empty if unknown.
  std::vector<double> Diagnostic(int vehicle, const std::string& name) const;
};

Flight FlyOnPlant(const FlightSetup& setup);
// One RK4 step of length h of the plant above, under a constant setpoint (both axes).
void PlantRk4Step(const PlantModel& plant, const Eigen::Vector2d& setpoint_m, double h, Eigen::Vector2d* p,
                  Eigen::Vector2d* v);
Flight FlyIn6Dof(const FlightSetup& setup);

}  // namespace tacsim::testing

#endif  // TACSIM_TESTS_HARNESS_TACTIC_HARNESS_H_
