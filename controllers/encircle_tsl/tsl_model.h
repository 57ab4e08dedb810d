// The nonlinear polar encirclement model and its first-order Taylor-series linearizations
// (Iskandarani 2014, section 3.2.2.2, eq. 2.1-2.3 and 3.28).
//
// State x = [r, theta, r_dot, theta_dot], input u = [ux, uy]: the setpoint shifted so the target
// sits at the origin (ux = Xd - (a0x / bx) x_target; exact for a stationary target, since the
// plant x_ddot = -a1 x_dot - a0 x + b Xd is linear). With the Cartesian relative state from
// eq. 3.24-3.27 and a = plant acceleration:
//   r_ddot = cos(th) ax + sin(th) ay + r th_dot^2
//   th_ddot = (-sin(th) ax + cos(th) ay - 2 r_dot th_dot) / r
// (eq. 3.28's transformation matrix T applied to [x_dot y_dot x_ddot y_ddot]).
// The operating points are the thesis' eight points around the circle (figure 3.2):
// r = R_D, theta = k pi/4, r_dot = 0, theta_dot = w_D, and u0 such that r_ddot = th_ddot = 0.
#ifndef TACSIM_CONTROLLERS_ENCIRCLE_TSL_TSL_MODEL_H_
#define TACSIM_CONTROLLERS_ENCIRCLE_TSL_TSL_MODEL_H_

#include <Eigen/Core>
#include <vector>

#include "src/vehicle/plant_model.h"

namespace tacsim::encircle {

using PolarVec = Eigen::Vector4d;  // [r [m], theta [rad], r_dot [m/s], theta_dot [rad/s]]

// x_dot = f(x, u) of the nonlinear polar model. Radii below min_radius_m are clamped in the
// divisor.
PolarVec PolarModelDerivative(const PlantModel& plant, const PolarVec& x, const Eigen::Vector2d& u,
                              double min_radius_m = 1e-3);

// x_dot ~= A x + B u + c: the first-order Taylor series at (x0, u0) (eq. 2.2), with the affine
// term c = f(x0, u0) - A x0 - B u0 (the operating point is not an equilibrium: theta advances).
struct TslLinearization {
  PolarVec x0 = PolarVec::Zero();
  Eigen::Vector2d u0 = Eigen::Vector2d::Zero();
  Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
  Eigen::Matrix<double, 4, 2> b = Eigen::Matrix<double, 4, 2>::Zero();
  PolarVec c = PolarVec::Zero();
};

// Analytic Jacobians of PolarModelDerivative at (x0, u0).
TslLinearization LinearizePolarModel(const PlantModel& plant, const PolarVec& x0,
                                     const Eigen::Vector2d& u0);
// The input holding the circle (r_ddot = th_ddot = 0) at r = radius, angle theta, rate omega.
Eigen::Vector2d CircleInput(const PlantModel& plant, double radius_m, double theta_rad,
                            double omega_radps);
// The thesis' operating points: `count` (8) angles k 2pi/count, on the circle R_D at w_D.
std::vector<TslLinearization> CircleLinearizations(const PlantModel& plant, double radius_m,
                                                   double omega_radps, int count);

}  // namespace tacsim::encircle

#endif  // TACSIM_CONTROLLERS_ENCIRCLE_TSL_TSL_MODEL_H_
