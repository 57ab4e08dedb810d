// The readers of the scenario's `safety:` section and of a vehicle's `safety: {enabled}`
// (declared in safety_config.h beside SafetyConfig).
#include "src/safety/safety_config.h"

#include "src/yaml/yaml_reader.h"

namespace tacsim {

void ReadSafetyConfig(YamlMap& m, SafetyConfig* c) {
  c->enabled = m.Bool("enabled", c->enabled);
  c->radius_m = m.Number("radius_m", c->radius_m, Range::Closed(0.05, 20.0));
  c->emergency_radius_m = m.Number("emergency_radius_m", c->emergency_radius_m, Range::Closed(0.05, 20.0));
  if (c->emergency_radius_m > c->radius_m) m.Fail("emergency_radius_m", "must not exceed radius_m");
  c->horizon_s = m.Number("horizon_s", c->horizon_s, Range::Closed(0.05, 30.0));
  c->step_s = m.Number("step_s", c->step_s, Range::Closed(0.005, 1.0));
  if (c->step_s > c->horizon_s) m.Fail("step_s", "must not exceed horizon_s");
  if (c->Steps() > 400) m.Fail("horizon_s", "horizon_s / step_s must be at most 400 samples");
  c->broadcast_period_s = m.Number("broadcast_period_s", c->broadcast_period_s, Range::Closed(0.005, 10.0));
  c->priority = m.String("priority", c->priority, {"index", "reverse_index"});
  c->tie_break_rad = m.Number("tie_break_rad", c->tie_break_rad, Range::Closed(0.0, 1.2));
  c->stale_margin_mps = m.Number("stale_margin_mps", c->stale_margin_mps, Range::Closed(0.0, 20.0));
  c->max_stale_margin_m = m.Number("max_stale_margin_m", c->max_stale_margin_m, Range::Closed(0.0, 20.0));
  c->max_deflection_m = m.Number("max_deflection_m", c->max_deflection_m, Range::Closed(0.01, 50.0));
  c->wall_clearance_m = m.Number("wall_clearance_m", c->wall_clearance_m, Range::Closed(0.0, 10.0));
  c->min_altitude_m = m.Number("min_altitude_m", c->min_altitude_m, Range::Closed(0.0, 100.0));
  c->act_margin_m = m.Number("act_margin_m", c->act_margin_m, Range::Closed(0.0, 1.0));
  c->min_deflection_m = m.Number("min_deflection_m", c->min_deflection_m, Range::Closed(0.0, 1.0));
  c->strict = m.Bool("strict", c->strict);
  m.Finish();
}

void ReadVehicleSafety(YamlMap& vehicle, bool* enabled) {
  if (!vehicle.Has("safety")) {
    vehicle.Skip("safety");
    return;
  }
  YamlMap s = vehicle.Map("safety");
  *enabled = s.Bool("enabled", *enabled);
  s.Finish();
}

}  // namespace tacsim
