// What a follower knows about its leader: the latest formation packet (position, velocity,
// commanded setpoint), the setpoint rate estimated from consecutive packets, and a prediction
// of all three forward in time, so lost or late packets (comms latency, loss) are bridged by
// dead reckoning from the last one.
#ifndef TACSIM_CONTROLLERS_FORMATION_LEADER_TRACKER_H_
#define TACSIM_CONTROLLERS_FORMATION_LEADER_TRACKER_H_

#include <Eigen/Core>
#include <vector>

#include "src/tactic/tactic.h"
#include "src/vehicle/plant_model.h"

namespace tacsim::formation {

struct LeaderPrediction {
  bool valid = false;                 // at least one packet received
  double age_s = 0.0;                 // time since the last packet was sent [s]
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
  Eigen::Vector2d setpoint_m = Eigen::Vector2d::Zero();       // at the prediction time
  Eigen::Vector2d setpoint_rate_mps = Eigen::Vector2d::Zero();
  Eigen::Vector2d path_velocity_mps = Eigen::Vector2d::Zero();  // the route velocity it encodes
  // The leader's ground speed between its last two packets (position change / time) [m/s]:
  // the follower's speed reference (same measure as the follower's own speed diagnostic);
  // NaN when the last two packets are more than 0.75 s apart (lost packets).
  double ground_speed_mps = 0.0;
  double pair_t0_s = -1.0, pair_t1_s = -1.0;  // send times of that packet pair [s]
};

class LeaderTracker {
 public:
  // stale_s: beyond this packet age the leader's broadcast velocity is replaced by the path
  // velocity recovered from its setpoint rate (which is noise-free). plant: to recover it.
  // When the packet carries the leader's route velocity and acceleration (team_keys.h), those
  // replace the setpoint rate: over the age tau the leader is extrapolated at constant route
  // acceleration, p + v_r tau + a_r tau^2 / 2, v_r + a_r tau, and its setpoint by the model
  // inversion of that motion (error_dynamics.h), Pd + (a0 (v_r tau + a_r tau^2 / 2) + a1 a_r tau) / b,
  // with rate (a0 (v_r + a_r tau) + a1 a_r) / b. The setpoint-rate path velocity is off by
  // (a1 / a0) a_r while the route accelerates (0.2 m/s at the lab-air y axis for 0.05 m/s^2).
  LeaderTracker(int leader_index, const PlantModel& plant, double stale_s);

  // Takes the newest packet of the leader in `inbox`. Packets whose sender no longer leads the
  // formation (encircling, or mode other than "formation") are ignored: the follower then
  // keeps following the leader's last formation state, dead-reckoned.
  void Update(const std::vector<Message>& inbox);
  LeaderPrediction Predict(double time_s) const;
  int leader_index() const { return leader_; }

 private:
  int leader_;
  PlantModel plant_;
  double stale_s_;
  bool have_ = false;
  Message last_;
  Eigen::Vector2d rate_ = Eigen::Vector2d::Zero();
  double ground_speed_ = 0.0;
  double pair_t0_s_ = -1.0;
  bool have_route_ = false;  // the last packet carries the leader's route velocity/acceleration
  Eigen::Vector2d route_v_ = Eigen::Vector2d::Zero(), route_a_ = Eigen::Vector2d::Zero();
};

}  // namespace tacsim::formation

#endif  // TACSIM_CONTROLLERS_FORMATION_LEADER_TRACKER_H_
