// The prop-wash model evaluated at the geometry of published measurements, and the
// model-vs-measurement table of src/aero/README.md ("Calibration"; printed by
// tools/aero_calibration). Every published figure below names its source in calibration.cc.
#ifndef TACSIM_SRC_AERO_CALIBRATION_H_
#define TACSIM_SRC_AERO_CALIBRATION_H_

#include <string>
#include <vector>

#include "src/aero/aero_model.h"

namespace tacsim::aero {

// A hovering quadrotor for the replays: '+' layout, rotors on the body x/y axes at arm_m.
struct Rig {
  std::string name;
  double mass_kg = 0.0;
  double arm_m = 0.0;           // COM to rotor hub; l = 2 arm_m
  double rotor_radius_m = 0.0;
  double cda_xy_m2 = 0.0;       // body drag areas (AeroConfig::drag)
  double cda_z_m2 = 0.0;
  double body_sample_radius_m = 0.0;
  double l_m() const { return 2.0 * arm_m; }
  double weight_N() const { return mass_kg * 9.81; }
};

// The Qball-X4 of models/qball_x4.xml with the aero defaults.
Rig QballRig();
// The Crazyflie 2.x of models/crazyflie2.xml (its sources are in that file).
Rig CrazyflieRig();

// The aero configuration of a replay: the defaults with the rig's rotor radius and drag areas;
// ground effect and turbulence off (the measurements are free-air means).
AeroConfig RigConfig(const Rig& rig);
// The rig hovering level at `com` (thrust = weight / 4 per rotor), yawed by yaw_rad.
VehicleAeroState HoverState(const Rig& rig, const Eigen::Vector3d& com, double yaw_rad = 0.0);

// Time-averaged wake speed over the vehicle's v_h at s_l = s / l below a hovering rig's rotor
// plane, at radial distance r_l = r / l from its axis, along azimuth az_rad from the +x rotor
// arm (point sample).
double WakeSpeedOverVh(const Rig& rig, double s_l, double r_l, double az_rad = 0.0);
// Radius [l] where the azimuthal mean of the wake speed falls to half its value on the axis.
double HalfWidthOverL(const Rig& rig, double s_l);
// Smallest depth [l] from which the speed on the vehicle axis is the largest along the
// rotor arm's azimuth (the four jets have merged into one peak).
double MergeDistanceOverL(const Rig& rig);
// Largest wake speed over v_h anywhere on the vehicle axis or a rotor axis below the rig.
double PeakSpeedOverVh(const Rig& rig);
// Downward force on a second hovering rig dz_l = dz / l below and dx_l = dx / l beside the
// first (offset along x), yawed by yaw_rad relative to it, as a fraction of its weight.
double DownwashForceFraction(const Rig& rig, double dz_l, double dx_l = 0.0, double yaw_rad = 0.0);
// Horizontal offset [l] at which that force has fallen to half its value on the axis.
double HalfForceOffsetOverL(const Rig& rig, double dz_l);
// Thrust loss (fraction of the rotor's thrust) of a rotor in another vehicle's wake of axial
// speed c = V / v_h, under the model's inflow law (h(c) and momentum theory).
double WakeThrustLoss(const AeroConfig& cfg, double c);

// One row of the model-vs-measurement table.
struct CalibrationRow {
  std::string quantity;    // what is compared, and where
  std::string scaling;     // how the published geometry maps onto the simulated one
  std::string measured_text;
  std::string model_text;
  double measured = 0.0;   // published value (midpoint of a range)
  double model = 0.0;
  double low = 0.0;        // accepted band for the model
  double high = 0.0;
  std::string source;      // publication, and whether verified in its text
  bool known_deviation = false;  // the model is outside the band; src/aero/README.md says why
  // Non-empty: the row does not count as validation, and why (the status column says so): it
  // compares the model with the formula it implements, or its band is passed by no model at all.
  std::string not_validation;
  bool within() const { return model >= low && model <= high; }
};

// Every published point, evaluated on the scaled Qball and (where the measurement was taken on
// Crazyflies) on a simulated Crazyflie pair.
std::vector<CalibrationRow> CalibrationRows();
// The rows as a Markdown table.
std::string CalibrationMarkdown(const std::vector<CalibrationRow>& rows);
// Force fraction against relative yaw (deg) at dz_l below, as "yaw_deg fraction" lines.
std::string YawSensitivityData(const Rig& rig, double dz_l);

}  // namespace tacsim::aero

#endif  // TACSIM_SRC_AERO_CALIBRATION_H_
