// The identification experiment of `tacsim sysid`: its settings (the `sysid:` section of
// scenes/sysid.yaml), the setpoint plan (steps or PRBS in x with y held, then in y with x held),
// and the cutting of the sampled flight into estimation and validation records per axis.
// Pure: no simulator here (src/sysid/sysid_run.h flies the plan).
#ifndef TACSIM_SRC_SYSID_EXPERIMENT_H_
#define TACSIM_SRC_SYSID_EXPERIMENT_H_

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "src/yaml/yaml_reader.h"
#include "src/sysid/arx.h"
#include "src/sysid/identify.h"
#include "src/sysid/signals.h"

namespace tacsim::sysid {

struct SysidConfig {
  double sample_time_s = 0.5;        // logging / model sample time [s] (thesis' 0.5 s period)
  bool prbs = false;                 // PRBS instead of steps
  StepSpec step{1.0, 15.0, 6, 5.0, 0.0};   // amplitude [m], hold [s], count, lead-in [s]
  int validation_steps = 2;          // steps: the last ones are held out for validation
  PrbsSpec prbs_spec{0.5, 2.0, 60, 5.0, 0.0, 1};
  double validation_fraction = 0.3;  // PRBS: the last fraction of each axis record is held out
  IdentifyOptions identify;          // order, method (arx | oe), poor-fit threshold
  bool measure_truth = false;        // log the true position instead of the mocap estimate
  std::vector<int> axes = {0, 1};    // 0 = x, 1 = y, in flight order
};

// Reads the `sysid:` section (every key optional). `default_seed` seeds the PRBS unless
// `prbs.seed` is given. Throws InputError (file, line, key).
SysidConfig ReadSysidConfig(YamlMap& section, uint64_t default_seed);

// One axis experiment inside the tactic phase (times from the tactic start [s]).
struct AxisPlan {
  int axis = 0;                      // 0 = x, 1 = y
  double start_s = 0.0;              // experiment start (lead-in hold begins) [s]
  double end_s = 0.0;                // [s]
  double validation_start_s = 0.0;   // estimation record: [start, this); validation: [this, end)
  PiecewiseConstant signal;          // setpoint offset from the hover point, time from start_s
};

struct ExperimentPlan {
  Eigen::Vector3d hover_m = Eigen::Vector3d::Zero();  // operating point [m]
  std::vector<AxisPlan> axes;
  double duration_s = 0.0;           // tactic phase length [s]
  // Setpoint at tactic-phase time t [s].
  Eigen::Vector3d SetpointAt(double t_s) const;
};

// Lays the axis experiments end to end around `hover_m`. Every switching time is a multiple of
// `tactic_period_s` (the waypoints tactic acts only on its ticks) and of the sample time, or
// InputError is thrown naming the offending setting.
ExperimentPlan MakePlan(const SysidConfig& config, const Eigen::Vector3d& hover_m,
                        double tactic_period_s);

// The waypoints tactic's parameters for the plan: {waypoints: [{time_s, position_m}, ...]}.
YAML::Node WaypointsParams(const ExperimentPlan& plan);

// Samples of the flight, every ts_s from the tactic start: t(k) = k ts_s (tactic-phase time),
// setpoint(k) held over [t(k), t(k+1)), position(k) measured at t(k).
struct FlightSamples {
  double ts_s = 0.0;
  std::vector<Eigen::Vector3d> setpoint_m;
  std::vector<Eigen::Vector3d> position_m;
};

// One axis' data, as deviations from the hover point.
struct AxisRecords {
  int axis = 0;
  std::vector<double> time_s;        // tactic-phase time of each sample of `whole` [s]
  IoData whole;                      // the full axis experiment
  IoData estimation;                 // whole[0, split)
  IoData validation;                 // whole[split, end)
  int split = 0;
  double offset_m = 0.0;             // hover coordinate subtracted [m]
};

// Cuts one axis' records out of the samples. Throws InputError if the flight is too short.
AxisRecords ExtractAxis(const FlightSamples& samples, const ExperimentPlan& plan,
                        const AxisPlan& axis_plan);

const char* AxisName(int axis);

// True if t_s is an integer multiple of period_s (to 1e-9 relative).
bool IsMultipleOf(double t_s, double period_s);

}  // namespace tacsim::sysid

#endif  // TACSIM_SRC_SYSID_EXPERIMENT_H_
