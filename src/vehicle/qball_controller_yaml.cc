// The reader of a scenario's `gains:` section (declared in qball_controller.h beside QballGains).
#include "src/vehicle/qball_controller.h"

#include "src/yaml/yaml_reader.h"

namespace tacsim {
namespace {

void ReadAxisGains(YamlMap& m, AxisPidGains* g) {
  g->kp = m.Number("kp", g->kp, Range::NonNegative());
  g->ki = m.Number("ki", g->ki, Range::NonNegative());
  g->kd = m.Number("kd", g->kd, Range::NonNegative());
  g->setpoint_weight = m.Number("setpoint_weight", g->setpoint_weight, Range::Closed(0.0, 10.0));
  g->integral_limit = m.Number("integral_limit", g->integral_limit, Range::NonNegative());
  m.Finish();
}

}  // namespace

void ReadQballGains(YamlMap& m, QballGains* g) {
  if (m.Has("x")) { YamlMap x = m.Map("x"); ReadAxisGains(x, &g->x); } else m.Skip("x");
  if (m.Has("y")) { YamlMap y = m.Map("y"); ReadAxisGains(y, &g->y); } else m.Skip("y");
  if (m.Has("z")) { YamlMap z = m.Map("z"); ReadAxisGains(z, &g->z); } else m.Skip("z");
  g->att_kp = m.Number("att_kp", g->att_kp, Range::Positive());
  g->att_kd = m.Number("att_kd", g->att_kd, Range::NonNegative());
  g->yaw_kp = m.Number("yaw_kp", g->yaw_kp, Range::NonNegative());
  g->yaw_kd = m.Number("yaw_kd", g->yaw_kd, Range::NonNegative());
  g->max_tilt_rad = m.Number("max_tilt_rad", g->max_tilt_rad, {0.0, 1.2, true, false});
  g->max_climb_accel_mps2 = m.Number("max_climb_accel_mps2", g->max_climb_accel_mps2, Range::Positive());
  m.Finish();
}

}  // namespace tacsim
