// Horizontal position/velocity observer on the identified plant (ours; the thesis feeds the
// raw motion-capture estimate). Per axis, with the setpoint Xd applied since the last update:
//   e = p_meas - p_hat
//   p_hat += dt (v_hat + l1 e),   v_hat += dt (-a1 v_hat - a0 p_hat + b Xd + d + l2 e)
// with d the acceleration bias estimated by the caller (encircle_fl's bias observer).
// l1 = 2 zeta w_o, l2 = w_o^2 (error poles at w_o, zeta = 0.7 when the model is exact). The
// model predicts the motion, so the velocity is filtered much harder than a differencing
// filter of the same lag would allow: with 1 mm / 100 Hz position noise the FL loop sees a few
// cm/s of velocity noise instead of ~0.1 m/s. An unmodelled acceleration da (not in d) leaves
// a velocity offset of da l1 / l2, hence d.
// Optionally (disturbance_bandwidth_radps w_d > 0) a third state per axis estimates such an
// unmodelled acceleration itself, as a constant input disturbance d_u (standard disturbance
// observer, e.g. Franklin, Powell & Emami-Naeini, "Feedback Control of Dynamic Systems", sec. 7.8):
//   v_hat += dt (... + d_u + l2 e),   d_u += dt l3 e
// with the gains placed per axis so the error poles are the roots of
// (s^2 + 2 zeta w_o s + w_o^2)(s + w_d), zeta = 0.7:
//   l1 = 2 zeta w_o + w_d - a1,  l2 = w_o^2 + 2 zeta w_o w_d - a0 - a1 l1,  l3 = w_o^2 w_d.
#ifndef TACSIM_CONTROLLERS_ENCIRCLE_PLANT_OBSERVER_H_
#define TACSIM_CONTROLLERS_ENCIRCLE_PLANT_OBSERVER_H_

#include <Eigen/Core>

#include "src/vehicle/plant_model.h"

namespace tacsim::encircle {

class PlantObserver {
 public:
  // bandwidth_radps <= 0 disables filtering: the measurement is passed through (and no
  // disturbance is estimated). disturbance_bandwidth_radps <= 0: no disturbance state.
  PlantObserver(const PlantModel& plant, double bandwidth_radps,
                double disturbance_bandwidth_radps = 0.0);
  void Reset(double time_s, const Eigen::Vector2d& p_m, const Eigen::Vector2d& v_mps);
  // Advances to time_s with the setpoint applied since the last call, then corrects with the
  // measurement. Non-finite measurements only predict; a time step <= 0 or > 1 s resets.
  void Update(double time_s, const Eigen::Vector2d& setpoint_m, const Eigen::Vector2d& p_meas_m,
              const Eigen::Vector2d& v_meas_mps,
              const Eigen::Vector2d& accel_bias_mps2 = Eigen::Vector2d::Zero());
  bool initialized() const { return initialized_; }
  const Eigen::Vector2d& position_m() const { return p_; }
  const Eigen::Vector2d& velocity_mps() const { return v_; }
  // The estimated input-acceleration disturbance d_u [m/s^2] (zero without its state).
  const Eigen::Vector2d& disturbance_mps2() const { return d_; }

 private:
  PlantModel plant_;
  Eigen::Vector2d l1_ = Eigen::Vector2d::Zero();  // per axis [1/s]
  Eigen::Vector2d l2_ = Eigen::Vector2d::Zero();  // [1/s^2]
  Eigen::Vector2d l3_ = Eigen::Vector2d::Zero();  // [1/s^3], zero: no disturbance state
  bool enabled_ = false;
  bool initialized_ = false;
  double t_ = 0.0;
  Eigen::Vector2d p_ = Eigen::Vector2d::Zero(), v_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d d_ = Eigen::Vector2d::Zero();
};

}  // namespace tacsim::encircle

#endif  // TACSIM_CONTROLLERS_ENCIRCLE_PLANT_OBSERVER_H_
