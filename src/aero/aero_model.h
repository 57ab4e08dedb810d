// Rotor prop-wash (wake), ground effect, drag and room turbulence as external wrenches.
//
// Pure physics: no MuJoCo types. Each physics step the runner passes, per vehicle, the rotors'
// world positions, thrust axes and current (still-air, motor-model) thrusts plus the body's COM,
// velocity and attitude; Compute() returns one world-frame wrench per vehicle (force, and torque
// about that vehicle's COM) to add to mjData.xfrc_applied. The formulas, their validity ranges
// and their sources are in src/aero/README.md; every constant's source is noted below.
//
// Frames: world z is up and the floor is the plane z = floor_height_m.
#ifndef TACSIM_SRC_AERO_AERO_MODEL_H_
#define TACSIM_SRC_AERO_AERO_MODEL_H_

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <functional>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "src/yaml/yaml_reader.h"

namespace tacsim::aero {

struct RotorState {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();  // rotor hub, world [m]
  Eigen::Vector3d axis_world = Eigen::Vector3d::UnitZ();  // unit thrust direction (wake goes -axis)
  double thrust_N = 0.0;                                  // current still-air thrust [N]
};

struct VehicleAeroState {
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();         // world [m]
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();  // COM velocity, world [m/s]
  Eigen::Quaterniond attitude = Eigen::Quaterniond::Identity();  // body -> world
  std::array<RotorState, 4> rotors;
  // Inactive vehicles (not yet spawned, landed, crashed) neither make wake nor receive forces.
  bool active = true;
};

// World frame; torque about the vehicle's COM.
struct Wrench {
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_Nm = Eigen::Vector3d::Zero();
};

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
AeroConfig ReadAeroConfig(tacsim::YamlMap& m);

// ---- Building blocks (exposed for tests and for the README's tables) ----

// Momentum-theory hover induced velocity v_h = sqrt(T / (2 rho A)) [m/s] (Leishman 2006, ch. 2).
double HoverInducedVelocity(double thrust_N, double rho_kg_m3, double radius_m);

// Thrust ratio T/T_0 of a rotor at constant power in axial flow V through the disk (positive in
// the wake direction, like climb), c = V / v_h >= 0: the root of x (c/2 + sqrt(c^2/4 + x)) = 1.
// For upward flow (c < 0) the tangent at c = 0, x = 1 - c/3, is used down to c = -0.5 and held
// below (vortex-ring state, where momentum theory fails).
double InflowThrustRatio(double inflow_over_vh);

// h(c) of AeroConfig::inflow_wake_threshold: the weight of a wake's axial speed c = V/v_h.
double WakeInflowWeight(const AeroConfig& cfg, double inflow_over_vh);

// Ground-effect thrust ratio at hub height z above the floor (Cheeseman & Bennett 1955, shifted
// to reach exactly 1 at max_height and clipped below min_height, see GroundEffectConfig).
double GroundEffectFactor(const GroundEffectConfig& cfg, double radius_m, double height_m);

// A wake's centreline velocity (over the rotor's v_i, or over the vehicle's v_h for the merged jet)
// and its Gaussian half-width [m] at axial distance s [m] downstream (s < 0: upstream).
struct WakeShape {
  double centreline_over_vi = 0.0;
  double half_width_m = 0.0;
};

// One source vehicle's running rotors, prepared once per step (PrepareVehicleWake).
struct VehicleWake {
  int rotors = 0;                                // running rotors (0: no wake)
  std::array<Eigen::Vector3d, 4> hub;            // [m]
  std::array<Eigen::Vector3d, 4> down;           // unit wake direction (-thrust axis)
  std::array<double, 4> vi_mps{};                // each rotor's induced velocity
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // mean hub position [m]
  Eigen::Vector3d axis_down = -Eigen::Vector3d::UnitZ();  // mean wake direction (unit)
  double l_m = 0.0;      // distance between opposite hubs: twice the mean hub distance from the axis
  double vh_mps = 0.0;   // hover induced velocity of the total thrust over the total disk area
  double extent_m = 0.0; // largest |hub - centre| [m]
  double axis_spread = 0.0;  // largest |down_k - axis_down| (rotor axes not parallel)
};

// Fills *w from a vehicle's rotors (rotors below 0.05 N, non-finite or with a zero axis do not
// run). Returns false if none runs. l is at least one rotor diameter.
bool PrepareVehicleWake(const VehicleAeroState& v, double rho_kg_m3, double radius_m,
                        VehicleWake* w);

class WakeField {
 public:
  WakeField(const WakeConfig& cfg, double rho_kg_m3, double radius_m);
  // A single rotor's jet, centreline over its v_i and half-width, at s below its disk.
  WakeShape Shape(double s_m) const;
  // The merged jet of a vehicle of size l [m]: centreline over the vehicle's v_h and half-width
  // at s below its rotor plane (Bauersfeld et al. 2024), including the fade at the wake's end.
  WakeShape JetShape(double s_m, double l_m) const;
  // Weights at s below the rotor plane of the merged jet (0 above merge_start_l, 1 below
  // jet_formed_l) and of the rotor jets (1 above merge_start_l, 0 below merge_end_l).
  double JetWeight(double s_m, double l_m) const;
  double RotorJetWeight(double s_m, double l_m) const;
  // A single rotor's jet velocity [m/s, world] at `point`, averaged over a disk of radius
  // sample_radius_m normal to the wake (a rotor disk, or the body).
  Eigen::Vector3d RotorJetVelocity(const Eigen::Vector3d& hub_m, const Eigen::Vector3d& down,
                                   double vi_mps, const Eigen::Vector3d& point,
                                   double sample_radius_m) const;
  // A whole vehicle's wake at `point`: the momentum flux density sum u_k^2 e_k [m^2/s^2] of its
  // rotor jets and merged jet (weighted by JetWeight and RotorJetWeight), and the velocity q / sqrt(|q|).
  // `mask` (from ReachMask) limits the sum to some rotor jets (bit k) and the merged jet
  // (kMergedJetBit).
  static constexpr unsigned kMergedJetBit = 1u << 4;
  static constexpr unsigned kAllJets = 0x1fu;
  Eigen::Vector3d Momentum(const VehicleWake& src, const Eigen::Vector3d& point,
                           double sample_radius_m, unsigned mask = kAllJets) const;
  Eigen::Vector3d Velocity(const VehicleWake& src, const Eigen::Vector3d& point,
                           double sample_radius_m) const;
  // Which of the vehicle's jets (bit k: rotor jet k, kMergedJetBit: the merged jet) may be
  // non-zero somewhere in a sphere of radius `sphere_m` around `centre`, for sample radii up to
  // max_sample_radius_m (conservative; 0: none).
  unsigned ReachMask(const VehicleWake& src, const Eigen::Vector3d& centre, double sphere_m,
                     double max_sample_radius_m) const;
  // Largest horizontal distance [m] from the source's centre at which its wake can be non-zero
  // (for a source tilted by at most asin(max_tilt_xy) from the vertical).
  double HorizontalReach(const VehicleWake& src, double max_tilt_xy,
                         double max_sample_radius_m) const;
  double radius_m() const { return radius_m_; }
  const WakeConfig& config() const { return cfg_; }

 private:
  double RotorReach(double max_sample_radius_m) const;
  double JetReach(double s_m, double l_m, double max_sample_radius_m) const;
  WakeConfig cfg_;
  double rho_;
  double radius_m_;
};

// ---- The model ----

class AeroModel {
 public:
  AeroModel(const AeroConfig& cfg, uint64_t seed);

  // One physics step: advances the turbulence by dt_s [s] (no advance if dt_s <= 0) and writes
  // one wrench per vehicle (same order as `vehicles`) to *out. Never throws, never emits NaN
  // (non-finite inputs yield a zero wrench for that vehicle). The vehicle index identifies the
  // vehicle's gust process, so keep the order fixed during a run. `parallel`, if given, runs
  // f(i) for every i in [0, n) (on threads; f(i) writes only vehicle i's data); it runs the
  // wake sums, one per receiving vehicle over its sources in index order, so the result is the
  // same bit for bit with or without it.
  using ParallelFor = std::function<void(int n, const std::function<void(int)>& f)>;
  void Compute(double dt_s, const std::vector<VehicleAeroState>& vehicles,
               std::vector<Wrench>* out, const ParallelFor& parallel = nullptr);

  // Current stationary gust standard deviation [m/s] (per axis) after the last Compute().
  double gust_sigma_mps() const { return gust_sigma_mps_; }
  // Gust velocity [m/s] of vehicle i after the last Compute() (zero if turbulence is off).
  Eigen::Vector3d gust_mps(size_t i) const;
  const AeroConfig& config() const { return cfg_; }

 private:
  static constexpr int kPoints = 5;  // per vehicle: 4 rotors, then the body (COM)
  void UpdateGusts(double dt_s, const std::vector<VehicleAeroState>& vehicles);
  void AccumulateWakes(const std::vector<VehicleAeroState>& vehicles, const ParallelFor& parallel);
  Wrench VehicleWrench(size_t i, const VehicleAeroState& v) const;

  AeroConfig cfg_;
  uint64_t seed_;
  WakeField wake_;
  double gust_sigma_mps_ = 0.0;
  std::vector<Eigen::Vector3d> gust_;
  std::vector<std::mt19937_64> rng_;
  bool gust_started_ = false;
  // Per vehicle and point: sum over wake sources of u^2 * direction [m^2/s^2]; the local wake
  // velocity is q / sqrt(|q|) (momentum fluxes of overlapping jets add).
  std::vector<std::array<Eigen::Vector3d, kPoints>> wake_q_;
  // Per vehicle: its horizontal cell (in_grid_ 0 when it is not a target), and the cells its
  // wakes may reach (x0, x1, y0, y1; empty when it is no source).
  std::vector<std::array<int64_t, 2>> cell_;
  std::vector<char> in_grid_;
  std::vector<std::array<int64_t, 4>> reach_cells_;
  std::vector<double> extent_m_;               // per vehicle: max |sample point - COM| [m]
  std::vector<VehicleWake> sources_;           // per vehicle, this step
};

}  // namespace tacsim::aero

#endif  // TACSIM_SRC_AERO_AERO_MODEL_H_
