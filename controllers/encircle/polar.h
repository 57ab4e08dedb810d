// Polar geometry of dynamic encirclement relative to a (possibly moving) target, and the exact
// feedback linearization of the identified plant in polar coordinates.
//
// Source: Iskandarani 2014, section 3.2.2.1 (eq. 3.24-3.28) and 3.2.2.3 (eq. 3.29-3.34). The
// thesis' expanded Xd/Yd formulas (3.29-3.34) carry typos (e.g. "r theta" where "r theta_dot"
// is meant, digit transpositions); we derive the same law cleanly here:
//   rel = p - p_t = r e_r, e_r = (cos th, sin th), e_th = (-sin th, cos th)
//   rel_ddot = (r_ddot - r th_dot^2) e_r + (r th_ddot + 2 r_dot th_dot) e_th
// so r_ddot = u1, th_ddot = u2 is obtained with the absolute acceleration
//   a = (u1 - r th_dot^2) e_r + (r u2 + 2 r_dot th_dot) e_th + a_t,
// and the plant x_ddot = -a1 x_dot - a0 x + b Xd (eq. 3.13/3.14, per axis) is inverted:
//   Xd = (a_x + a1 x_dot + a0 x) / b.
#ifndef TACSIM_CONTROLLERS_ENCIRCLE_POLAR_H_
#define TACSIM_CONTROLLERS_ENCIRCLE_POLAR_H_

#include <Eigen/Core>

#include "src/vehicle/plant_model.h"

namespace tacsim::encircle {

// Polar state of a vehicle relative to the target.
struct PolarState {
  double r_m = 0.0;             // radius [m]
  double theta_rad = 0.0;       // angle of encirclement, in (-pi, pi] [rad]
  double r_dot_mps = 0.0;       // radial rate [m/s]
  double theta_dot_radps = 0.0; // angular velocity [rad/s]
};

// Wraps an angle to (-pi, pi] [rad].
double WrapAngle(double angle_rad);
// Wraps an angle to [0, 2 pi) [rad].
double WrapAngle2Pi(double angle_rad);

// Cartesian -> polar (eq. 3.22-3.23 and their time derivatives). The radius used to divide
// (theta_dot = (x y_dot - y x_dot) / r^2) is at least min_radius_m, so the result stays finite
// at the target itself.
PolarState CartesianToPolar(const Eigen::Vector2d& rel_position_m,
                            const Eigen::Vector2d& rel_velocity_mps, double min_radius_m = 1e-3);
// Polar -> Cartesian position and velocity (eq. 3.24-3.27).
void PolarToCartesian(const PolarState& s, Eigen::Vector2d* rel_position_m,
                      Eigen::Vector2d* rel_velocity_mps);

// The relative Cartesian acceleration [m/s^2] that produces r_ddot = u1 [m/s^2] and
// theta_ddot = u2 [rad/s^2] at polar state s.
Eigen::Vector2d PolarToCartesianAcceleration(const PolarState& s, double u1_mps2,
                                             double u2_radps2);
// The inverse map: (r_ddot [m/s^2], theta_ddot [rad/s^2]) of a relative acceleration at s.
// The divisor r is at least min_radius_m.
Eigen::Vector2d CartesianToPolarAcceleration(const PolarState& s, const Eigen::Vector2d& rel_acc,
                                             double min_radius_m = 1e-3);

// The identified plant per horizontal axis (thesis eq. 3.13/3.14): acceleration [m/s^2] of a
// vehicle at position p [m], velocity v [m/s] given the setpoint (Xd, Yd) [m].
Eigen::Vector2d PlantAcceleration(const PlantModel& plant, const Eigen::Vector2d& p,
                                  const Eigen::Vector2d& v, const Eigen::Vector2d& setpoint_m);
// The plant inverse: the setpoint (Xd, Yd) [m] that produces acceleration a [m/s^2].
Eigen::Vector2d InvertPlant(const PlantModel& plant, const Eigen::Vector2d& p,
                            const Eigen::Vector2d& v, const Eigen::Vector2d& a);

// Kinematic state of the target (from the target estimator).
struct TargetKinematics {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
  Eigen::Vector2d acceleration_mps2 = Eigen::Vector2d::Zero();
};

// The feedback-linearizing setpoint (Xd, Yd) [m]: on the identified plant it makes
// r_ddot = u1 and theta_ddot = u2 exactly (relative to a target moving with the given
// kinematics). p, v: the vehicle's own position [m] and velocity [m/s].
// hold_s: how long the setpoint will be held (the low-level period) [s]. The plant is inverted
// at the state predicted half a hold ahead (p + v h/2 + a h^2/8, v + a h/2), which removes the
// first-order bias of a zero-order-held setpoint (the a0 x and a1 x_dot terms drift during the
// hold). hold_s = 0: the exact continuous-time law.
Eigen::Vector2d FeedbackLinearizingSetpoint(const PlantModel& plant, const Eigen::Vector2d& p,
                                            const Eigen::Vector2d& v,
                                            const TargetKinematics& target, double u1_mps2,
                                            double u2_radps2, double min_radius_m,
                                            double hold_s = 0.0);

}  // namespace tacsim::encircle

#endif  // TACSIM_CONTROLLERS_ENCIRCLE_POLAR_H_
