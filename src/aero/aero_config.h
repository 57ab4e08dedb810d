// The aero model's configuration: the scenario section `aero:`, read into these types by
// ReadAeroConfig when the scenario is loaded. The formulas the fields parameterise and their
// sources are in src/aero/README.md.
#ifndef TACSIM_SRC_AERO_AERO_CONFIG_H_
#define TACSIM_SRC_AERO_AERO_CONFIG_H_

#include "src/yaml/yaml_reader.h"

namespace tacsim::aero {

struct WakeConfig {
  bool enabled = true;
  // Near wake of each rotor: the slipstream accelerates from v_i at the disk towards
  // near_wake_limit * v_i (the vortex-cylinder shape, see WakeField::Shape). Ideal momentum
  // theory gives 2; measured time-averaged rotor jets of small quadrotors peak lower: Jain et al.
  // (ICUAS 2019) report ~1.45 v_h on the rotor axis from 1.5 to 3.3 rotor radii, Bauersfeld et al.
  // (IEEE RA-L 2024, arXiv 2403.13321) a peak of at most ~1.25 v_h. 1.45 sits within 25 % of both.
  double near_wake_limit = 1.45;
  // The four rotor jets merge into one jet on the vehicle axis between merge_start_l and
  // merge_end_l below the rotor plane, in units of l, the distance between opposite rotor hubs
  // (momentum fluxes blended with a C1 smoothstep). Bauersfeld et al. 2024: a single turbulent
  // jet from about 2.5 l. The rotor jets persist beyond 2.5 l so that a vehicle 2.3-3 l below still
  // sits partly in the individual rotor jets, as the load-cell forces of Kiran et al. (RSS 2025)
  // and Shi et al. (Neural-Swarm, ICRA 2020) require (src/aero/README.md, "Calibration").
  // The merged jet grows in over [merge_start_l, jet_formed_l] and the rotor jets fade out over
  // [merge_start_l, merge_end_l].
  double merge_start_l = 1.5;
  double jet_formed_l = 2.5;
  double merge_end_l = 3.3;
  // Merged far field, Bauersfeld et al. 2024 (fit to six drones): centreline
  // U_c / v_h = jet_decay_constant / (s/l + virtual_origin_l) and Gaussian half-width
  // b = jet_spreading_rate (s + virtual_origin_l l), s below the rotor plane, v_h the hover induced
  // velocity of the vehicle's total thrust over its total disk area.
  double jet_decay_constant = 10.11;
  double virtual_origin_l = 5.817;
  double jet_spreading_rate = 0.0767;
  // The wake is followed this far [l] and faded to zero over its last 20 % (chosen: Kiran et al.'s
  // load cells still read ~2 % of the weight at 10.9 l).
  double max_length_l = 15.0;
};

struct GroundEffectConfig {
  bool enabled = true;
  // Cheeseman-Bennett is singular at z = R/4; below this height [rotor radii] it is held
  // constant (chosen: the image-rotor derivation needs z well above R/4, and at z = R/2 the
  // factor is already 4/3, the top of the range usually quoted for hovering rotors).
  double min_height_radii = 0.5;
  // Above this height [rotor diameters] the factor is exactly 1 (design requirement: "vanishes above two
  // rotor diameters"); the formula is shifted so that it reaches 1 there continuously.
  double max_height_diameters = 2.0;
};

struct DragConfig {
  bool enabled = true;
  // Body + cage + arms drag area Cd*A [m^2] for flow along body x/y and along body z. Estimates
  // for the Qball-X4 (carbon-rod cage around a ~0.15 m hub; not measured): Cd ~1 for bluff
  // frames (Hoerner, "Fluid-Dynamic Drag", 1965) times a frontal area of ~0.05 m^2 sideways,
  // ~0.015 m^2 from above: the area outside the rotor disks, i.e. the hub (radius 0.06 m,
  // 0.011 m^2), the arm stubs between hub and disks and the cage rods (the disks are excluded:
  // their response to axial flow is the inflow model).
  double cda_xy_m2 = 0.05;
  double cda_z_m2 = 0.015;
  // Rotor (H-force / blade-flapping) drag, linear in the in-plane air velocity and in the
  // rotor's thrust: F = -k T v_inplane [k in s/m]; model form of Faessler, Franchi & Scaramuzza
  // 2018 (IEEE RA-L 3(2), linear rotor drag). k = 0.05 s/m gives the 1.4 kg Qball a linear drag
  // of 0.49 s^-1 in hover, the order of magnitude identified there for a ~1 kg quadrotor (the
  // Qball's own value is unknown: tune with the lab comparison).
  bool rotor_drag = true;
  double rotor_drag_s_per_m = 0.05;
};

struct TurbulenceConfig {
  bool enabled = true;
  // Ornstein-Uhlenbeck gust velocity, independent per vehicle and per axis, stationary standard
  // deviation sigma [m/s] with sigma^2 = base^2 + per_rotor^2 * (rotors running in the room)
  // (each running rotor stirs the room; powers, hence variances, add), capped at sigma_max.
  // Chosen, not measured: one Qball 0.045 m/s, three 0.072 m/s, ten 0.13 m/s, giving position
  // wobbles of a few centimetres under the PID cascade (the thesis' chapter 5); to be tuned
  // against the lab flights (src/aero/README.md, "Lab comparison"). For an open field (no
  // room) set sigma_per_rotor_mps to 0.
  double sigma_base_mps = 0.02;
  double sigma_per_rotor_mps = 0.02;
  double sigma_max_mps = 0.3;
  double correlation_time_s = 2.0;
};

struct AeroConfig {
  bool enabled = true;  // master switch: false -> all wrenches zero
  double air_density_kg_m3 = 1.204;  // dry air, 20 degC, 101.325 kPa (indoor lab; = lab_4x4.xml)
  double rotor_radius_m = 0.127;     // Qball-X4 10-inch propeller
  double floor_height_m = 0.0;
  // Thrust change of a rotor in axial flow (other vehicles' wake, gusts, own climb), momentum
  // theory at constant power (Leishman 2006, ch. 2, rotor in axial climb).
  bool inflow = true;
  // A rotor responds to another vehicle's (turbulent, meandering) wake only in part: the wake's
  // axial speed c = V/v_h is weighted by h(c) = c^n / (c^n + c0^n) before the momentum-theory
  // law (c0 = inflow_wake_threshold, n = inflow_wake_exponent; c0 = 0: h = 1). Empirical, fitted
  // to the load-cell forces of Kiran et al. (RSS 2025) in the wake of Bauersfeld et al.'s jet
  // (src/aero/README.md, "Calibration"). The vehicle's own motion and the room gusts are not
  // weighted.
  double inflow_wake_threshold = 0.64;
  double inflow_wake_exponent = 14.0;
  // Radius [m] over which the wake velocity is averaged at the body point (the hub and frame).
  double body_sample_radius_m = 0.1;
  // Horizontal cell size of the neighbour grid [m] (cost only, not results).
  double grid_cell_m = 1.0;
  WakeConfig wake;
  GroundEffectConfig ground_effect;
  DragConfig drag;
  TurbulenceConfig turbulence;
};

// Reads the scenario section `aero:` (all keys optional; defaults above). Calls Finish().
// Throws InputError naming file, line and key (src/aero/aero_config_yaml.cc).
AeroConfig ReadAeroConfig(tacsim::YamlMap& m);

}  // namespace tacsim::aero

#endif  // TACSIM_SRC_AERO_AERO_CONFIG_H_
