// The prop-wash model held to published measurements (src/aero/README.md, "Calibration"). The
// published figures are written out here, with their sources, independently of
// src/aero/calibration.cc. Accepted: within 25 % of the measured value or, for forces, within
// 3 % of the weight, whichever is larger. Points the model cannot meet are asserted as known
// deviations (if one starts to pass, update the README and this file).
#include "src/aero/calibration.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace tacsim::aero {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool WithinSpeed(double model, double measured) { return std::abs(model - measured) <= 0.25 * measured; }
bool WithinForce(double model, double measured) {
  return std::abs(model - measured) <= std::max(0.25 * measured, 0.03);
}

TEST(Calibration, FarFieldFollowsBauersfeldsJet) {
  // Bauersfeld et al., RA-L 2024: U_c / v_h = 10.11 / (s/l + 5.817), r_1/2 = 0.0767 (s + 5.817 l).
  const Rig qb = QballRig();
  for (double s : {2.5, 3.0, 5.0, 7.5, 10.0}) {
    EXPECT_TRUE(WithinSpeed(WakeSpeedOverVh(qb, s, 0.0), 10.11 / (s + 5.817))) << s;
  }
  for (double s : {3.0, 5.0, 10.0}) {
    EXPECT_TRUE(WithinSpeed(HalfWidthOverL(qb, s), 0.0767 * (s + 5.817))) << s;
  }
  // The rotor jets merge between 1.5 and 2.5 l; the peak speed is at most 1.25 v_h.
  const double merge = MergeDistanceOverL(qb);
  EXPECT_GE(merge, 0.75 * 1.5);
  EXPECT_LE(merge, 1.25 * 2.5);
  EXPECT_LE(PeakSpeedOverVh(qb), 1.25 * 1.25);
}

TEST(Calibration, NearWakeMatchesJainOnTheRotorAxis) {
  // Jain et al., ICUAS 2019: ~1.45 v_h from 1.5 to 3.3 L (L read as the rotor radius).
  const Rig qb = QballRig();
  const double r_l = qb.arm_m / qb.l_m(), per_l = qb.rotor_radius_m / qb.l_m();
  for (double s = 1.5; s <= 3.3; s += 0.3) {
    EXPECT_TRUE(WithinSpeed(WakeSpeedOverVh(qb, s * per_l, r_l), 1.45)) << s;
  }
  // Known deviation: 0.87 v_h at 7 L and 0.27 v_h at 17 L decay much faster than Bauersfeld's
  // jet (the model keeps the rotor jets to 1.5 l = 4.7 R and then follows Bauersfeld).
  EXPECT_FALSE(WithinSpeed(WakeSpeedOverVh(qb, 7 * per_l, r_l), 0.87));
  EXPECT_FALSE(WithinSpeed(WakeSpeedOverVh(qb, 17 * per_l, r_l), 0.27));
}

struct ForcePoint {
  double dz_l, fraction;
};
// Shi et al., Neural-Swarm (ICRA 2020) / Neural-Swarm2 (T-RO 2021), Crazyflie pairs.
const ForcePoint kShiPoints[] = {{2.5, 0.32}, {3.0, 0.30}, {3.8, 0.29}, {4.6, 0.26}};
// Kiran, Ayanian & Breuer, RSS 2025, load cell under a Crazyflie (7.6 l: a known deviation).
const ForcePoint kKiranPoints[] = {{1.4, 0.37}, {2.3, 0.33}, {3.2, 0.29}, {4.3, 0.22},
                                   {5.4, 0.17}, {6.5, 0.13}, {10.9, 0.02}};

TEST(Calibration, DownwashForceAgainstSeparationOnBothVehicles) {
  for (const Rig& rig : {QballRig(), CrazyflieRig()}) {
    for (const ForcePoint& p : kShiPoints) {
      EXPECT_TRUE(WithinForce(DownwashForceFraction(rig, p.dz_l), p.fraction)) << rig.name << " " << p.dz_l;
    }
    for (const ForcePoint& p : kKiranPoints) {
      EXPECT_TRUE(WithinForce(DownwashForceFraction(rig, p.dz_l), p.fraction)) << rig.name << " " << p.dz_l;
    }
    // Known deviation: Kiran's 3.6 % at 7.6 l (a drop from 13 % at 6.5 l that the slowly
    // decaying jet of Bauersfeld et al. cannot follow); the model stays below 12 %.
    const double f76 = DownwashForceFraction(rig, 7.6);
    EXPECT_FALSE(WithinForce(f76, 0.036)) << rig.name;
    EXPECT_LT(f76, 0.12) << rig.name;
  }
}

TEST(Calibration, OffAxisFallOffIsAKnownDeviation) {
  // Neural-Swarm: near zero beyond ~1 l of horizontal offset; Kiran et al.: the loss halves at
  // ~0.85 l. The model's rotor jets make the force fall off faster near the axis (half at
  // 0.3-0.5 l) and leave a tail at 1 l, where one lower rotor sits under an upper one.
  for (const Rig& rig : {QballRig(), CrazyflieRig()}) {
    const double half = HalfForceOffsetOverL(rig, 2.3);
    EXPECT_FALSE(WithinSpeed(half, 0.85)) << rig.name;
    EXPECT_GT(half, 0.25) << rig.name;
    const double at1 = DownwashForceFraction(rig, 2.5, 1.0);
    EXPECT_FALSE(WithinForce(at1, 0.0)) << rig.name;
    EXPECT_LT(at1, 0.12) << rig.name;
    // Beyond 2 l it is gone.
    EXPECT_LT(DownwashForceFraction(rig, 2.5, 2.0), 0.005) << rig.name;
  }
}

TEST(Calibration, YawingTheLowerVehicleLosesPartOfTheForce) {
  // Not a published point: the model's property that rotors between the upper jets feel less.
  const Rig qb = QballRig();
  const double f0 = DownwashForceFraction(qb, 2.5, 0.0, 0.0);
  const double f45 = DownwashForceFraction(qb, 2.5, 0.0, kPi / 4);
  EXPECT_LT(f45, 0.95 * f0);
  EXPECT_GT(f45, 0.4 * f0);
  // 90 degrees puts every rotor under an upper one again.
  EXPECT_NEAR(DownwashForceFraction(qb, 2.5, 0.0, kPi / 2), f0, 1e-9);
  // Far below, the merged jet is axially symmetric: yaw does not matter.
  EXPECT_NEAR(DownwashForceFraction(qb, 6.0, 0.0, kPi / 4), DownwashForceFraction(qb, 6.0), 1e-9);
}

TEST(Calibration, InflowLawAgainstKiransWakeSpeedsIsAKnownDeviation) {
  // Load-cell loss at measured wake speeds at the lower rotors: 22, 13, 4 % at 0.92, 0.77,
  // 0.68 v_h. With Bauersfeld's profile the rotors of the lower vehicle see lower speeds than
  // these at the same depths, so the law fitted to the forces overpredicts at these speeds.
  const AeroConfig cfg;
  const double c[] = {0.92, 0.77, 0.68}, loss[] = {0.22, 0.13, 0.04};
  for (int i = 0; i < 3; ++i) {
    const double model = WakeThrustLoss(cfg, c[i]);
    EXPECT_FALSE(WithinForce(model, loss[i])) << c[i];
    EXPECT_GT(model, loss[i]) << c[i];
    EXPECT_LT(model, 1.0 - InflowThrustRatio(c[i]) + 1e-12) << c[i];  // below momentum theory
  }
}

TEST(Calibration, TableHasOneRowPerPointAndFlagsMatchTheModel) {
  const std::vector<CalibrationRow> rows = CalibrationRows();
  int deviations = 0;
  int not_validation = 0;
  for (const CalibrationRow& r : rows) {
    // A row is flagged as a known deviation exactly when the model is outside its band, and the
    // model has a value (a NaN is outside every band, and would pass as a "known deviation").
    EXPECT_TRUE(std::isfinite(r.model)) << r.quantity << " (" << r.scaling << ")";
    EXPECT_TRUE(std::isfinite(r.low) && std::isfinite(r.high) && r.low <= r.high) << r.quantity;
    EXPECT_EQ(r.known_deviation, !r.within()) << r.quantity << " (" << r.scaling << ")";
    deviations += r.known_deviation;
    not_validation += !r.not_validation.empty();
  }
  // Bauersfeld's centreline speed (5) and half-width (3) are the model's own formula; the 10.9 l
  // force band (0-5 %) is passed by a model with no wake (Qball and Crazyflie).
  EXPECT_EQ(not_validation, 10);
  EXPECT_GE(rows.size(), 40u);
  EXPECT_EQ(deviations, 11);
  const std::string md = CalibrationMarkdown(rows);
  EXPECT_EQ(std::count(md.begin(), md.end(), '\n'), static_cast<long>(rows.size()) + 2);
}

}  // namespace
}  // namespace tacsim::aero
