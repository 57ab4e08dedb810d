#include "src/aero/aero_config.h"

#include <algorithm>

namespace tacsim::aero {
namespace {

void ReadWake(YamlMap m, WakeConfig* c) {
  c->enabled = m.Bool("enabled", c->enabled);
  c->near_wake_limit = m.Number("near_wake_limit", c->near_wake_limit, Range::Closed(1.0, 2.0));
  c->merge_start_l = m.Number("merge_start_l", c->merge_start_l, Range::Closed(0.0, 20.0));
  c->jet_formed_l = m.Number("jet_formed_l", c->jet_formed_l, Range::Closed(0.1, 20.0));
  c->merge_end_l = m.Number("merge_end_l", c->merge_end_l, Range::Closed(0.1, 20.0));
  if (c->jet_formed_l <= c->merge_start_l) m.Fail("jet_formed_l", "must lie above merge_start_l");
  if (c->merge_end_l <= c->merge_start_l) m.Fail("merge_end_l", "must lie above merge_start_l");
  c->jet_decay_constant = m.Number("jet_decay_constant", c->jet_decay_constant,
                                   Range::Closed(0.5, 50.0));
  c->virtual_origin_l = m.Number("virtual_origin_l", c->virtual_origin_l, Range::Closed(0.5, 50.0));
  c->jet_spreading_rate = m.Number("jet_spreading_rate", c->jet_spreading_rate,
                                   Range::Closed(0.01, 0.5));
  c->max_length_l = m.Number("max_length_l", c->max_length_l, Range::Closed(0.5, 100.0));
  if (0.8 * c->max_length_l <= std::max(c->merge_end_l, c->jet_formed_l)) {
    m.Fail("max_length_l", "its last 20 % (the fade) must lie beyond merge_end_l and jet_formed_l");
  }
  m.Finish();
}

void ReadGround(YamlMap m, GroundEffectConfig* c) {
  c->enabled = m.Bool("enabled", c->enabled);
  c->min_height_radii = m.Number("min_height_radii", c->min_height_radii, Range::Closed(0.3, 4.0));
  c->max_height_diameters =
      m.Number("max_height_diameters", c->max_height_diameters, Range::Closed(0.5, 10.0));
  if (c->max_height_diameters * 2.0 <= c->min_height_radii) {
    m.Fail("max_height_diameters", "must lie above min_height_radii (in radii: 2 x diameters)");
  }
  m.Finish();
}

void ReadDrag(YamlMap m, DragConfig* c) {
  c->enabled = m.Bool("enabled", c->enabled);
  c->cda_xy_m2 = m.Number("cda_xy_m2", c->cda_xy_m2, Range::NonNegative());
  c->cda_z_m2 = m.Number("cda_z_m2", c->cda_z_m2, Range::NonNegative());
  c->rotor_drag = m.Bool("rotor_drag", c->rotor_drag);
  c->rotor_drag_s_per_m = m.Number("rotor_drag_s_per_m", c->rotor_drag_s_per_m,
                                   Range::NonNegative());
  m.Finish();
}

void ReadTurbulence(YamlMap m, TurbulenceConfig* c) {
  c->enabled = m.Bool("enabled", c->enabled);
  c->sigma_base_mps = m.Number("sigma_base_mps", c->sigma_base_mps, Range::NonNegative());
  c->sigma_per_rotor_mps =
      m.Number("sigma_per_rotor_mps", c->sigma_per_rotor_mps, Range::NonNegative());
  c->sigma_max_mps = m.Number("sigma_max_mps", c->sigma_max_mps, Range::NonNegative());
  c->correlation_time_s = m.Number("correlation_time_s", c->correlation_time_s, Range::Positive());
  m.Finish();
}

}  // namespace

AeroConfig ReadAeroConfig(YamlMap& m) {
  AeroConfig c;
  c.enabled = m.Bool("enabled", c.enabled);
  c.air_density_kg_m3 = m.Number("air_density_kg_m3", c.air_density_kg_m3, Range::Closed(0.5, 2.0));
  c.rotor_radius_m = m.Number("rotor_radius_m", c.rotor_radius_m, Range::Closed(0.01, 2.0));
  c.floor_height_m = m.Number("floor_height_m", c.floor_height_m);
  c.inflow = m.Bool("inflow", c.inflow);
  c.inflow_wake_threshold =
      m.Number("inflow_wake_threshold", c.inflow_wake_threshold, Range::Closed(0.0, 5.0));
  c.inflow_wake_exponent =
      m.Number("inflow_wake_exponent", c.inflow_wake_exponent, Range::Closed(1.0, 50.0));
  c.body_sample_radius_m =
      m.Number("body_sample_radius_m", c.body_sample_radius_m, Range::NonNegative());
  c.grid_cell_m = m.Number("grid_cell_m", c.grid_cell_m, Range::Closed(0.05, 1000.0));
  ReadWake(m.OptionalMap("wake"), &c.wake);
  ReadGround(m.OptionalMap("ground_effect"), &c.ground_effect);
  ReadDrag(m.OptionalMap("drag"), &c.drag);
  ReadTurbulence(m.OptionalMap("turbulence"), &c.turbulence);
  m.Finish();
  return c;
}

}  // namespace tacsim::aero
