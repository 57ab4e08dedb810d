// What both encirclement tactics share: their common parameters, the target estimate, the
// "no target yet" hold, the status broadcast, the polar state and the log diagnostics.
#ifndef TACSIM_CONTROLLERS_ENCIRCLE_ENCIRCLE_COMMON_H_
#define TACSIM_CONTROLLERS_ENCIRCLE_ENCIRCLE_COMMON_H_

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

#include "controllers/encircle/polar.h"
#include "controllers/encircle/target_estimator.h"
#include "src/tactic/sampled_path.h"
#include "src/tactic/tactic.h"
#include "src/yaml/yaml_reader.h"

namespace tacsim::encircle {

struct EncircleConfig {
  double radius_m = 1.0;         // R_D [m] (eq. 3.19)
  double omega_radps = 0.1;      // w_D [rad/s] (eq. 3.20); < 0 circles clockwise
  double start_time_s = 0.0;     // before this, hold the initial position (take-off) [s]
  double min_radius_m = 0.2;     // divisor floor of the polar rates [m]
  double yaw_rad = 0.0;          // commanded heading [rad]
  TargetEstimatorConfig target;  // target fit (target_estimator.h)
  PlantModel plant;              // identified setpoint->position model
};

// Reads the common keys: radius_m, omega_radps, start_time_s, min_radius_m, yaw_rad,
// plant_model (optional model file path, relative to the scenario file; default: the runner's
// model = ctx.plant) and target_estimator: {window_s, min_spacing_s, degree,
// extrapolate_max_s, lost_after_s}. Throws InputError on bad values.
EncircleConfig ReadEncircleConfig(YamlMap& params, const TacticContext& ctx);

// The names every encirclement tactic logs first (units in the names).
std::vector<std::string> CommonDiagnosticNames();

class EncircleBase : public Tactic {
 public:
  std::optional<ReferenceCircle> PlannedCircle() const override { return Circle(false); }
  // The MPC's prediction recorded by RecordPrediction() at the last encircling Step(): its
  // predicted (r, theta) relative to the target, interpolated linearly in polar coordinates
  // (arcs, not chords), around the target estimate moved on at its estimated velocity; after the
  // MPC's horizon r is held and theta goes on at the last predicted rate. None while holding.
  std::optional<std::vector<Eigen::Vector2d>> PredictedPath(double time_s, double step_s,
                                                             int steps) const override;

 protected:
  EncircleBase(const TacticContext& ctx, EncircleConfig config);

  // Feeds obs.target to the estimator. True if a target estimate is usable at obs.time_s and
  // the tactic phase has started.
  bool UpdateTarget(const Observation& obs);
  TargetKinematics TargetAt(double time_s) const { return target_.Estimate(time_s); }
  // Polar state of the vehicle relative to the target estimate at obs.time_s.
  PolarState PolarOf(const Observation& obs) const;
  // The position setpoint for a horizontal point: cruise altitude, configured yaw. Non-finite
  // input holds the last finite setpoint.
  PositionSetpoint MakeSetpoint(const Eigen::Vector2d& xy_m, const Observation& obs);
  // Keeps the MPC's predicted outputs y_predicted = [r; theta_dot] (2 x p, at t0 + i period)
  // from the polar state s at t0 (relative to the target estimate t) for PredictedPath(); theta
  // is integrated from theta_dot by the trapezoidal rule (exact for FL's double integrator,
  // whose theta_dot is piecewise linear). Anything malformed or non-finite records nothing.
  void RecordPrediction(double t0_s, const PolarState& s, const TargetKinematics& t,
                        const Eigen::MatrixXd& y_predicted);
  // Hold at the initial position (before start_time_s or without a target); clears the
  // recorded prediction.
  Command HoldCommand(const Observation& obs, const std::string& mode);
  // The broadcast every vehicle sends (eq. 3.43 needs the neighbours' positions).
  Message StatusMessage(const Observation& obs, const PositionSetpoint& sp,
                        const std::string& mode) const;
  // The reference circle around the target (R_D, w_D), encircling or not.
  ReferenceCircle Circle(bool encircling) const;
  // The report of an encircling step: the circle, and a mode switch on the first step after a
  // search (a target sensed late; not the start after take-off).
  TacticReport EncirclingReport();
  // Diagnostics in the order of CommonDiagnosticNames().
  std::vector<double> CommonDiagnostics(const PolarState& s, double omega_ref_radps,
                                        double mpc_cost, double u1, double u2) const;

  const TacticContext ctx_;
  const EncircleConfig config_;
  TargetEstimator target_;
  PositionSetpoint last_setpoint_;
  bool searched_ = false;  // the last hold was a search for the target
 private:
  SampledPath predicted_;                  // rows r, theta (target-relative)
  Eigen::Vector2d predicted_target_m_ = Eigen::Vector2d::Zero();    // at t0 [m]
  Eigen::Vector2d predicted_target_mps_ = Eigen::Vector2d::Zero();  // [m/s]
};

// The latest message of every other vehicle, for the separation rule.
class NeighbourTable {
 public:
  void Update(const std::vector<Message>& inbox, int self_index);
  // Neighbour horizontal positions at time_s, extrapolated with their broadcast velocity, from
  // messages not older than timeout_s.
  std::vector<Eigen::Vector2d> Positions(double time_s, double timeout_s) const;

 private:
  std::map<int, Message> latest_;
};

}  // namespace tacsim::encircle

#endif  // TACSIM_CONTROLLERS_ENCIRCLE_ENCIRCLE_COMMON_H_
