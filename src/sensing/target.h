// The target the team encircles or tracks: the scenario's `target:` section. The runner moves the
// scene's mocap body "target" along PositionAt; tactics see it through sensing.
#ifndef TACSIM_SRC_SENSING_TARGET_H_
#define TACSIM_SRC_SENSING_TARGET_H_

#include <Eigen/Core>

#include "src/yaml/yaml_reader.h"

namespace tacsim {

struct TargetConfig {
  enum class Motion { kNone, kStationary, kLine, kSine };
  Motion motion = Motion::kNone;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();      // at t = 0 [m]
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();    // line/sine drift [m/s]
  double amplitude_m = 0.0;    // sine: lateral amplitude [m]
  double frequency_hz = 0.0;   // sine: frequency [Hz]
  double start_s = 0.0;        // motion starts at this time [s] (stationary before)
  // Position, velocity at time t (the sine oscillates perpendicular to the drift, in the xy plane).
  Eigen::Vector3d PositionAt(double t_s) const;
  Eigen::Vector3d VelocityAt(double t_s) const;  // d PositionAt / dt (0 before start_s)
};

// Reads a given `target:` section (motion, position_m, velocity_mps, amplitude_m, frequency_hz,
// start_s; the motion defaults to stationary). Calls Finish(). Throws InputError (file, line,
// key). A scenario without the section has no target (Motion::kNone).
TargetConfig ReadTargetConfig(YamlMap& m);

}  // namespace tacsim

#endif  // TACSIM_SRC_SENSING_TARGET_H_
