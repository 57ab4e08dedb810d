// `formation`: leader-follower formation flight (Iskandarani 2014, sections 3.2.3, 4.3, 5.3).
//
// Leader: flies its route (route.h) by model inversion of the identified plant,
//   Pd = (p_ddot + a1 p_dot + a0 p) / b  per axis  (error_dynamics.h),
// so its position tracks the route exactly in the model; it broadcasts its state and commanded
// setpoint every tactic period.
// Follower: an LMPC (src/mpc) on the error dynamics of eq. 3.44-3.47 (error_dynamics.h), state
// [Ex, Ex_dot, Ey, Ey_dot] with E = p_leader - p_follower, input its own setpoint (Xd, Yd),
// the leader's commanded setpoint as measured disturbance with a preview extrapolated at the
// setpoint rate seen in its packets, output (Ex, Ey) tracking -offset. Holding E constant
// with the same closed loop on both vehicles also matches the leader's speed. Lost packets are
// bridged by dead reckoning (leader_tracker.h).
#ifndef TACSIM_CONTROLLERS_FORMATION_FORMATION_H_
#define TACSIM_CONTROLLERS_FORMATION_FORMATION_H_

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "controllers/encircle/plant_observer.h"
#include "controllers/formation/leader_tracker.h"
#include "controllers/formation/route.h"
#include "src/tactic/sampled_path.h"
#include "src/tactic/tactic.h"
#include "src/yaml/yaml_reader.h"
#include "src/mpc/linear_mpc.h"

namespace tacsim::formation {

struct FormationConfig {
  bool leader = false;
  // Leader.
  std::optional<Route> route;          // absent: hold position (a leader with no route)
  double start_delay_s = 0.0;          // the route starts this long after the tactic phase [s]
  // Follower.
  int leader_index = -1;
  Eigen::Vector2d offset_m = Eigen::Vector2d::Zero();  // desired p_follower - p_leader, world [m]
  // Own-velocity observer on the identified plant (controllers/encircle/plant_observer.h, run
  // at the low-level rate), 0 = the raw motion-capture velocity [rad/s].
  double observer_bandwidth_radps = 4.0;
  // Disturbance rejection at the low-level rate (ours; the thesis has none): the observer also
  // estimates an input-acceleration disturbance d_u (gusts through drag, unmodelled damping) at
  // this bandwidth, and InnerStep shifts the setpoint by -d_u / b per axis so the vehicle keeps
  // flying the identified model the leader's inversion and the follower's MPC assume. 0 = off;
  // needs observer_bandwidth_radps > 0 [rad/s].
  double disturbance_bandwidth_radps = 0.0;
  double max_compensation_m = 0.5;     // cap of the setpoint shift |d_u / b| [m]
  double leader_stale_s = 0.0;         // see LeaderTracker (0: always the path velocity) [s]
  mpc::MpcConfig mpc;                  // on the error dynamics (y = [Ex, Ey], u = [Xd, Yd])
  // Both.
  double yaw_rad = 0.0;                // commanded heading [rad]
  PlantModel plant;
};

// The follower MPC's defaults: p = 8 (thesis section 3.1), m = 8, output weights 1, input-rate
// weights 0.1 (MATLAB defaults), |du| <= 1 m per sample, input-disturbance estimator (the
// state is measured, so an output offset would never be seen).
mpc::MpcConfig DefaultFollowerMpcConfig();

// Reads role, leader_index, formation + slot + spacing_m + formation_heading_rad or offset_m,
// route {waypoints_m | heading_rad, speed_mps, accel_mps2, loop}, start_delay_s,
// leader_stale_s, observer_bandwidth_radps, disturbance_bandwidth_radps, max_compensation_m,
// yaw_rad, mpc {...}. Throws InputError (file, line, key) on bad values.
FormationConfig ReadFormationConfig(YamlMap& params, const TacticContext& ctx);

class FormationTactic : public Tactic {
 public:
  FormationTactic(const TacticContext& ctx, FormationConfig config);

  Command Step(const Observation& obs) override;
  // The inner loop only runs the own-velocity observer; the setpoint is held between Steps.
  bool HasInnerLoop() const override { return true; }
  PositionSetpoint InnerStep(const Observation& obs) override;
  std::vector<std::string> DiagnosticNames() const override;
  // A follower's MPC prediction as of its last Step(): the leader dead-reckoned at its
  // estimated velocity minus the predicted error E (linear between the MPC's samples, held after
  // its horizon: the slot moves on with the leader). None for a leader (no MPC: the safety
  // layer uses its setpoint) and before the first leader packet.
  std::optional<std::vector<Eigen::Vector2d>> PredictedPath(double time_s, double step_s,
                                                             int steps) const override;

  bool is_leader() const { return config_.leader; }
  const FormationConfig& config() const { return config_; }
  // The state broadcast (own estimate and the setpoint commanded this step).
  static Message StatusMessage(const Observation& obs, const PositionSetpoint& sp,
                               const std::string& mode);

 private:
  Command LeaderStep(const Observation& obs);
  Command FollowerStep(const Observation& obs);
  PositionSetpoint MakeSetpoint(const Eigen::Vector2d& xy, const Observation& obs) const;
  double HorizontalSpeed(const Observation& obs);

  TacticContext ctx_;
  FormationConfig config_;
  double route_t0_s_ = -1.0;
  RouteSample route_now_;  // the leader's route reference this step (broadcast)
  LeaderTracker tracker_;
  std::unique_ptr<mpc::LinearMpc> mpc_;
  bool mpc_started_ = false;
  Eigen::Vector2d hold_xy_ = Eigen::Vector2d::Zero();
  bool have_hold_ = false;
  encircle::PlantObserver observer_;
  PositionSetpoint last_sp_;
  bool have_sp_ = false;
  Eigen::Vector2d applied_xy_ = Eigen::Vector2d::Zero();  // last InnerStep setpoint, compensated
  Eigen::Vector2d speed_p_m_ = Eigen::Vector2d::Zero();
  double speed_t_s_ = -1.0;
  std::deque<std::pair<double, Eigen::Vector2d>> own_history_;  // (time [s], position [m])
  SampledPath predicted_;                                  // rows Ex, Ey (PredictedPath)
  Eigen::Vector2d predicted_leader_m_ = Eigen::Vector2d::Zero();    // at its t0 [m]
  Eigen::Vector2d predicted_leader_mps_ = Eigen::Vector2d::Zero();  // [m/s]
};

std::unique_ptr<Tactic> MakeFormationTactic(const TacticContext& ctx, YamlMap& params);

}  // namespace tacsim::formation

#endif  // TACSIM_CONTROLLERS_FORMATION_FORMATION_H_
