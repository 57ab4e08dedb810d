#include "src/aero/calibration.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <tuple>

namespace tacsim::aero {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
// Accepted band: within 25 % of the measured value or within 3 % of the weight (for forces),
// whichever is larger.
constexpr double kRelTol = 0.25;
constexpr double kForceAbsTol = 0.03;

// Height of the upper (source) vehicle in every replay [m]; far above any floor (ground effect
// is off in RigConfig anyway).
constexpr double kSourceHeightM = 100.0;

std::string Fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, v);
  return buf;
}

// Provenance labels used in the Source column.
const char* kBauersfeld = "Bauersfeld et al., RA-L 2024 (arXiv 2403.13321)";
const char* kJain = "Jain et al., ICUAS 2019";
const char* kShi = "Shi et al., Neural-Swarm (ICRA 2020) / Neural-Swarm2 (T-RO 2021)";
const char* kKiran = "Kiran, Ayanian & Breuer, RSS 2025";
const char* kFromSummary = "figure from the project's literature summary, not checked in the primary text";
// Rows that do not count as validation (CalibrationRow::not_validation).
const char* kOwnFormula = "the model's merged jet is this formula: checks the implementation only";
const char* kNoWakePasses = "the band reaches 0 %: a model with no wake passes it too";

CalibrationRow Row(std::string quantity, std::string scaling, double measured, double low,
                   double high, double model, std::string source, bool known_deviation,
                   const char* fmt, double display_scale = 1.0, std::string unit = "") {
  CalibrationRow r;
  r.quantity = std::move(quantity);
  r.scaling = std::move(scaling);
  r.measured = measured;
  r.model = model;
  r.low = low;
  r.high = high;
  r.source = std::move(source);
  r.known_deviation = known_deviation;
  r.measured_text = Fmt(fmt, measured * display_scale) + unit;
  r.model_text = Fmt(fmt, model * display_scale) + unit;
  return r;
}

// Band for a measured value: +-25 %, widened to +-abs_tol where that is larger.
std::pair<double, double> Band(double lo, double hi, double abs_tol = 0.0) {
  return {std::min(lo * (1.0 - kRelTol), lo - abs_tol), std::max(hi * (1.0 + kRelTol), hi + abs_tol)};
}

}  // namespace

Rig QballRig() {
  Rig r;
  r.name = "Qball-X4";
  // models/qball_x4.xml: 1.4 kg, arm 0.2 m, 10-inch propellers (Quanser manual, as quoted there).
  r.mass_kg = 1.4;
  r.arm_m = 0.2;
  r.rotor_radius_m = 0.127;
  const AeroConfig d;
  r.cda_xy_m2 = d.drag.cda_xy_m2;
  r.cda_z_m2 = d.drag.cda_z_m2;
  r.body_sample_radius_m = d.body_sample_radius_m;
  return r;
}

Rig CrazyflieRig() {
  Rig r;
  r.name = "Crazyflie 2.x";
  // models/crazyflie2.xml: 27 g, COM to rotor axis 46 mm (92 mm between opposite motors),
  // 45 mm propellers (radius 23.1 mm, as in gym-pybullet-drones' cf2x.urdf).
  r.mass_kg = 0.027;
  r.arm_m = 0.046;
  r.rotor_radius_m = 0.0231;
  // Body drag areas: Cd ~ 1 (Hoerner 1965) times the frontal area of the 30 mm board, battery
  // and motor pods (estimates, not measured): ~0.6 cm^2 ... 1 cm^2.
  r.cda_xy_m2 = 6e-5;
  r.cda_z_m2 = 1e-4;
  r.body_sample_radius_m = 0.02;
  return r;
}

AeroConfig RigConfig(const Rig& rig) {
  AeroConfig c;
  c.rotor_radius_m = rig.rotor_radius_m;
  c.drag.cda_xy_m2 = rig.cda_xy_m2;
  c.drag.cda_z_m2 = rig.cda_z_m2;
  c.body_sample_radius_m = rig.body_sample_radius_m;
  c.ground_effect.enabled = false;
  c.turbulence.enabled = false;
  return c;
}

VehicleAeroState HoverState(const Rig& rig, const Eigen::Vector3d& com, double yaw_rad) {
  VehicleAeroState v;
  v.com_m = com;
  v.attitude = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ());
  const double a = rig.arm_m;
  const Eigen::Vector3d arms[4] = {{a, 0, 0}, {0, a, 0}, {-a, 0, 0}, {0, -a, 0}};
  for (int k = 0; k < 4; ++k) {
    v.rotors[k].position_m = com + v.attitude * arms[k];
    v.rotors[k].axis_world = Eigen::Vector3d::UnitZ();
    v.rotors[k].thrust_N = rig.weight_N() / 4.0;
  }
  return v;
}

double WakeSpeedOverVh(const Rig& rig, double s_l, double r_l, double az_rad) {
  const AeroConfig cfg = RigConfig(rig);
  const WakeField field(cfg.wake, cfg.air_density_kg_m3, cfg.rotor_radius_m);
  const Eigen::Vector3d top(0, 0, kSourceHeightM);
  VehicleWake src;
  PrepareVehicleWake(HoverState(rig, top), cfg.air_density_kg_m3, cfg.rotor_radius_m, &src);
  const double l = rig.l_m();
  const Eigen::Vector3d p =
      top + Eigen::Vector3d(r_l * l * std::cos(az_rad), r_l * l * std::sin(az_rad), -s_l * l);
  return field.Velocity(src, p, 0.0).norm() / src.vh_mps;
}

double HalfWidthOverL(const Rig& rig, double s_l) {
  const double axis = WakeSpeedOverVh(rig, s_l, 0.0);
  auto mean_speed = [&](double r_l) {
    double sum = 0.0;
    const int n = 16;
    for (int k = 0; k < n; ++k) sum += WakeSpeedOverVh(rig, s_l, r_l, 2.0 * kPi * k / n);
    return sum / n;
  };
  // Outermost crossing of half the axis value, scanning inwards from far outside.
  double r = 5.0;
  const double step = 0.005;
  while (r > 0.0 && mean_speed(r) < 0.5 * axis) r -= step;
  return r + 0.5 * step;
}

double MergeDistanceOverL(const Rig& rig) {
  for (double s = 0.05; s < 10.0; s += 0.01) {
    const double axis = WakeSpeedOverVh(rig, s, 0.0);
    double max_off = 0.0;
    for (double r = 0.01; r < 1.5; r += 0.01) max_off = std::max(max_off, WakeSpeedOverVh(rig, s, r));
    if (axis >= max_off) return s;
  }
  return 10.0;
}

double PeakSpeedOverVh(const Rig& rig) {
  double peak = 0.0;
  const double arm_l = rig.arm_m / rig.l_m();
  for (double s = 0.01; s < 15.0; s += 0.01) {
    peak = std::max({peak, WakeSpeedOverVh(rig, s, 0.0), WakeSpeedOverVh(rig, s, arm_l)});
  }
  return peak;
}

double DownwashForceFraction(const Rig& rig, double dz_l, double dx_l, double yaw_rad) {
  AeroModel model(RigConfig(rig), 1);
  const double l = rig.l_m();
  const Eigen::Vector3d top(0, 0, kSourceHeightM);
  std::vector<Wrench> out;
  model.Compute(0.0, {HoverState(rig, top), HoverState(rig, top + Eigen::Vector3d(dx_l * l, 0, -dz_l * l), yaw_rad)},
                &out);
  return -out[1].force_N.z() / rig.weight_N();
}

double HalfForceOffsetOverL(const Rig& rig, double dz_l) {
  const double f0 = DownwashForceFraction(rig, dz_l);
  double lo = 0.0, hi = 4.0;  // the force falls monotonically with the offset beyond the axis
  for (int i = 0; i < 40; ++i) {
    const double mid = 0.5 * (lo + hi);
    (DownwashForceFraction(rig, dz_l, mid) > 0.5 * f0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double WakeThrustLoss(const AeroConfig& cfg, double c) {
  return 1.0 - InflowThrustRatio(c * WakeInflowWeight(cfg, c));
}

std::vector<CalibrationRow> CalibrationRows() {
  std::vector<CalibrationRow> rows;
  const Rig qb = QballRig();
  const Rig cf = CrazyflieRig();
  const std::string qscale = "Qball, l = 0.4 m";
  const std::string cscale = "Crazyflie pair, l = 92 mm (no scaling)";
  const std::string bsrc = std::string(kBauersfeld) + "; formula from the summary, not found in the stored excerpts";

  // --- Bauersfeld et al. 2024: the far field is a round jet with U_c/v_h = 10.11/(s/l + 5.817)
  // and half-width 0.0767 (s + 5.817 l), from about 2.5 l below the vehicle.
  for (double s : {2.5, 3.0, 5.0, 7.5, 10.0}) {
    const double meas = 10.11 / (s + 5.817);
    const auto [lo, hi] = Band(meas, meas);
    const double model = WakeSpeedOverVh(qb, s, 0.0);
    rows.push_back(Row("centreline speed / v_h at s = " + Fmt("%.1f", s) + " l", qscale, meas, lo,
                       hi, model, bsrc, false, "%.3f"));
    rows.back().not_validation = kOwnFormula;
  }
  for (double s : {3.0, 5.0, 10.0}) {
    const double meas = 0.0767 * (s + 5.817);
    const auto [lo, hi] = Band(meas, meas);
    rows.push_back(Row("half-width / l at s = " + Fmt("%.1f", s) + " l", qscale, meas, lo, hi,
                       HalfWidthOverL(qb, s), bsrc, false, "%.3f"));
    rows.back().not_validation = kOwnFormula;
  }
  {
    const auto [lo, hi] = Band(1.5, 2.5);
    CalibrationRow r = Row("merge distance / l (axis becomes the peak)", qscale, 2.0, lo, hi,
                           MergeDistanceOverL(qb), bsrc + "; 'after 2.5 drone diameters' is in the abstract (verified)",
                           false, "%.2f");
    r.measured_text = "1.5-2.5";
    rows.push_back(r);
  }
  {
    const auto [lo, hi] = Band(0.0, 1.25);
    CalibrationRow r = Row("peak wake speed / v_h", qscale, 1.25, 0.0, hi, PeakSpeedOverVh(qb), bsrc,
                           false, "%.2f");
    r.measured_text = "<= 1.25";
    rows.push_back(r);
  }

  // --- Jain et al. 2019: rotor-axis speed of a 650 g quad (L: the fit's length scale, read
  // here as the rotor radius, with which V = v_i 4.89 L/(z - 0.110 m) reproduces the summary's
  // 0.87 v_h at 7 L; an inference).
  {
    const double arm_l = qb.arm_m / qb.l_m();
    const double per_l = qb.rotor_radius_m / qb.l_m();
    struct P {
      double s_lo, s_hi, meas;
      bool dev;
    };
    for (const P& p : {P{1.5, 3.3, 1.45, false}, P{7.0, 7.0, 0.87, true}, P{17.0, 17.0, 0.27, true}}) {
      double model = 0.0;
      int n = 0;
      for (double s = p.s_lo; s <= p.s_hi + 1e-9; s += 0.1) {
        model += WakeSpeedOverVh(qb, s * per_l, arm_l);
        ++n;
      }
      model /= n;
      const auto [lo, hi] = Band(p.meas, p.meas);
      const std::string where = p.s_lo == p.s_hi ? Fmt("%.0f", p.s_lo) + " L"
                                                 : Fmt("%.1f", p.s_lo) + "-" + Fmt("%.1f", p.s_hi) + " L (mean)";
      rows.push_back(Row("rotor-axis speed / v_h at " + where, "Qball, L = R = 0.127 m (inferred)", p.meas,
                         lo, hi, model, std::string(kJain) + "; " + kFromSummary, p.dev, "%.2f"));
    }
  }

  // --- Force on the lower vehicle against vertical separation (same yaw, on the axis).
  struct F {
    double dz_l, meas;
    const char* src;
    bool dev_qb, dev_cf;
  };
  const std::vector<F> forces = {
      {2.5, 0.32, kShi, false, false}, {3.0, 0.30, kShi, false, false},
      {3.8, 0.29, kShi, false, false}, {4.6, 0.26, kShi, false, false},
      {1.4, 0.37, kKiran, false, false}, {2.3, 0.33, kKiran, false, false},
      {3.2, 0.29, kKiran, false, false}, {4.3, 0.22, kKiran, false, false},
      {5.4, 0.17, kKiran, false, false}, {6.5, 0.13, kKiran, false, false},
      {7.6, 0.036, kKiran, true, true}, {10.9, 0.02, kKiran, false, false}};
  for (const F& f : forces) {
    const auto [lo, hi] = Band(f.meas, f.meas, kForceAbsTol);
    const std::string q = "downwash force / weight at " + Fmt("%.1f", f.dz_l) + " l below";
    const std::string src = std::string(f.src) + "; " + kFromSummary;
    rows.push_back(Row(q, qscale, f.meas, lo, hi, DownwashForceFraction(qb, f.dz_l), src, f.dev_qb,
                       "%.1f", 100.0, " %"));
    rows.push_back(Row(q, cscale, f.meas, lo, hi, DownwashForceFraction(cf, f.dz_l), src, f.dev_cf,
                       "%.1f", 100.0, " %"));
    if (lo <= 0.0) {  // the band reaches 0: a model with no wake at all would pass
      for (size_t k = rows.size() - 2; k < rows.size(); ++k) rows[k].not_validation = kNoWakePasses;
    }
  }

  // --- Off-axis fall-off.
  for (const Rig* rig : {&qb, &cf}) {
    const std::string sc = rig == &qb ? qscale : cscale;
    {
      const auto [lo, hi] = Band(0.0, 0.0, kForceAbsTol);
      CalibrationRow r = Row("downwash force / weight at 1 l offset, 2.5 l below", sc, 0.0, lo, hi,
                             DownwashForceFraction(*rig, 2.5, 1.0),
                             std::string(kShi) + "; " + kFromSummary, true, "%.1f", 100.0, " %");
      r.measured_text = "~0 %";
      rows.push_back(r);
    }
    {
      const auto [lo, hi] = Band(0.85, 0.85);
      rows.push_back(Row("offset / l where the force halves, 2.3 l below", sc, 0.85, lo, hi,
                         HalfForceOffsetOverL(*rig, 2.3),
                         std::string(kKiran) + "; " + kFromSummary + "; depth not given there (2.3 l assumed)",
                         true, "%.2f"));
    }
  }

  // --- The inflow law alone: thrust loss at given wake speeds at the lower rotors.
  const AeroConfig cfg;
  for (const auto& [c, meas, dev] : std::vector<std::tuple<double, double, bool>>{
           {0.92, 0.22, true}, {0.77, 0.13, true}, {0.68, 0.04, true}}) {
    const auto [lo, hi] = Band(meas, meas, kForceAbsTol);
    rows.push_back(Row("thrust loss in a wake of " + Fmt("%.2f", c) + " v_h", "inflow law only", meas,
                       lo, hi, WakeThrustLoss(cfg, c),
                       std::string(kKiran) + " (load cells; speeds at the lower rotors); " + kFromSummary,
                       dev, "%.1f", 100.0, " %"));
  }
  return rows;
}

std::string CalibrationMarkdown(const std::vector<CalibrationRow>& rows) {
  std::ostringstream o;
  o << "| quantity | scaling | measured | model | model / measured | accepted band | status | source |\n";
  o << "|---|---|---|---|---|---|---|---|\n";
  for (const CalibrationRow& r : rows) {
    const std::string ratio = r.measured != 0.0 ? Fmt("%.2f", r.model / r.measured) : "-";
    const bool pct = r.model_text.find('%') != std::string::npos;
    const double k = pct ? 100.0 : 1.0;
    const char* f = pct ? "%.1f" : "%.2f";
    const std::string band = Fmt(f, std::max(0.0, r.low) * k) + " .. " + Fmt(f, r.high * k);
    std::string status = r.within() ? (r.known_deviation ? "within (listed as deviation)" : "within")
                                    : (r.known_deviation ? "**known deviation**" : "**OUTSIDE**");
    if (!r.not_validation.empty()) status += " (not validation: " + r.not_validation + ")";
    o << "| " << r.quantity << " | " << r.scaling << " | " << r.measured_text << " | " << r.model_text
      << " | " << ratio << " | " << band << " | " << status << " | " << r.source << " |\n";
  }
  return o.str();
}

std::string YawSensitivityData(const Rig& rig, double dz_l) {
  std::ostringstream o;
  o << "# relative yaw [deg]   downwash force / weight at " << dz_l << " l below (" << rig.name << ")\n";
  for (int deg = 0; deg <= 90; deg += 5) {
    o << deg << " " << Fmt("%.4f", DownwashForceFraction(rig, dz_l, 0.0, deg * kDeg)) << "\n";
  }
  return o.str();
}

}  // namespace tacsim::aero
