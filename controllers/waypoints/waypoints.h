// `waypoints`: a list of timed setpoints. Each waypoint {time_s, position_m, yaw_rad} becomes the
// setpoint from its time on (times measured from the start of the tactic phase, or absolute with
// absolute_time: true). Steps, not ramps: this is the step-test tactic (tacsim sysid, step_xy).
#ifndef TACSIM_CONTROLLERS_WAYPOINTS_WAYPOINTS_H_
#define TACSIM_CONTROLLERS_WAYPOINTS_WAYPOINTS_H_

#include <memory>
#include <vector>

#include "src/tactic/tactic.h"
#include "src/yaml/yaml_reader.h"
#include "src/tactic/diagnostics.h"

namespace tacsim::waypoints {

struct Waypoint {
  double time_s = 0.0;
  PositionSetpoint setpoint;
};

class WaypointsTactic : public Tactic {
 public:
  WaypointsTactic(std::vector<Waypoint> waypoints, bool absolute_time, PositionSetpoint initial);
  Command Step(const Observation& obs) override;
  std::vector<std::string> DiagnosticNames() const override { return {diag::kWaypointIndex}; }

 private:
  std::vector<Waypoint> waypoints_;
  bool absolute_time_;
  PositionSetpoint initial_;
  double start_s_ = -1.0;
};

std::unique_ptr<Tactic> MakeWaypointsTactic(const TacticContext& ctx, YamlMap& params);

}  // namespace tacsim::waypoints

#endif  // TACSIM_CONTROLLERS_WAYPOINTS_WAYPOINTS_H_
