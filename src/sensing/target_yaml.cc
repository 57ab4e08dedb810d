#include "src/sensing/target.h"

namespace tacsim {

TargetConfig ReadTargetConfig(YamlMap& m) {
  TargetConfig t;
  const std::string motion = m.String("motion", "stationary", {"stationary", "line", "sine"});
  t.motion = motion == "stationary" ? TargetConfig::Motion::kStationary
             : motion == "line"     ? TargetConfig::Motion::kLine
                                    : TargetConfig::Motion::kSine;
  t.position_m = m.Vec3("position_m", Eigen::Vector3d::Zero());
  t.velocity_mps = m.Vec3("velocity_mps", Eigen::Vector3d::Zero(), Range::Closed(-50, 50));
  t.amplitude_m = m.Number("amplitude_m", 0.0, Range::NonNegative());
  t.frequency_hz = m.Number("frequency_hz", 0.0, Range::NonNegative());
  t.start_s = m.Number("start_s", 0.0, Range::NonNegative());
  if (t.motion == TargetConfig::Motion::kSine && t.frequency_hz <= 0.0) {
    m.Fail("frequency_hz", "a sine target needs frequency_hz > 0");
  }
  m.Finish();
  return t;
}

}  // namespace tacsim
