// Configuration of the inter-vehicle safety layer (scenario section `safety:`, per vehicle
// `vehicles[i].safety:`); every key, default and reason is in src/safety/README.md.
#ifndef TACSIM_SRC_SAFETY_SAFETY_CONFIG_H_
#define TACSIM_SRC_SAFETY_SAFETY_CONFIG_H_

#include <string>

namespace tacsim {

class YamlMap;

struct SafetyConfig {
  bool enabled = true;              // the layer runs (vehicles may still opt out one by one)
  // Predicted horizontal separation kept from a vehicle with the right of way [m]: two cage radii
  // (2 x 0.35 m, models/qball_x4.xml) plus 0.2 m for prediction and tracking error.
  double radius_m = 0.9;
  // Kept even from vehicles that must yield to us, in case they do not [m] (< radius_m).
  double emergency_radius_m = 0.8;
  double horizon_s = 3.0;           // prediction horizon [s]
  double step_s = 0.1;              // prediction sample spacing [s]
  double broadcast_period_s = 0.1;  // how often each vehicle broadcasts its prediction [s]
  // "index": the earlier vehicle in the list has the right of way; "reverse_index": the later.
  std::string priority = "index";
  // The separating normal of a vehicle-vehicle constraint is turned this much counter-clockwise,
  // so a yielding vehicle always passes to its right, also in an exactly head-on conflict [rad].
  double tie_break_rad = 0.15;
  double stale_margin_mps = 0.5;    // extra radius per second of a prediction's age [m/s]
  double max_stale_margin_m = 0.5;  // the age margin stops growing here [m]
  double max_deflection_m = 4.0;    // largest setpoint change per axis [m]
  // Cage centre to wall face (cage radius 0.35 m + 0.1 m) [m].
  double wall_clearance_m = 0.45;
  double min_altitude_m = 0.25;     // lowest altitude setpoint in the tactic phase (the floor) [m]
  // Dead band of the runner (src/sim/simulation_safety.cc): a vehicle not intervening starts only
  // when its nominal prediction comes more than act_margin_m inside the bound and the filter moves
  // its setpoint by at least min_deflection_m; once intervening it follows the filter until the
  // nominal has violated nothing for a second [m].
  double act_margin_m = 0.05;
  double min_deflection_m = 0.05;
  // Formation slots or ring spacings closer than radius_m: an input error instead of a warning.
  bool strict = false;

  int Steps() const;                // samples after sample 0 over the horizon
};

// Reads the scenario section (absent: defaults) and validates it; errors name file, line, key.
void ReadSafetyConfig(YamlMap& m, SafetyConfig* c);
// Reads `safety: {enabled: bool}` of one vehicle (or vehicle_defaults).
void ReadVehicleSafety(YamlMap& vehicle, bool* enabled);

}  // namespace tacsim

#endif  // TACSIM_SRC_SAFETY_SAFETY_CONFIG_H_
