// A vehicle's own closed loop over the safety horizon: the identified setpoint->position model
// X(s)/Xd(s) = b / (s^2 + a1 s + a0) per horizontal axis (src/vehicle/plant_model.h, thesis eq.
// 3.13/3.14), discretized exactly (ZOH) at the prediction step. With the setpoint held, the
// predicted position at sample k is affine in it:
//   p(k) = p0 + free(k) + gain(k) (s - p0)
// in deviations from the current position p0 (the step tests that identified the model were
// flown from hover, so the model describes deviations; it is then translation invariant).
// free(k) is the response to the current velocity, gain(k) the step response.
#ifndef TACSIM_SRC_SAFETY_CLOSED_LOOP_H_
#define TACSIM_SRC_SAFETY_CLOSED_LOOP_H_

#include <Eigen/Core>
#include <vector>

#include "src/vehicle/plant_model.h"

namespace tacsim {

class ClosedLoopPredictor {
 public:
  ClosedLoopPredictor(const PlantModel& plant, double step_s, int steps);
  int steps() const { return steps_; }
  double step_s() const { return step_s_; }
  // Step response of axis a (0 = x, 1 = y) at sample k (1..steps): the share of a setpoint
  // change reached k steps later.
  double Gain(int axis, int k) const { return gain_[axis][k]; }
  // Horizontal positions at samples 0..steps for the current position, velocity and a held
  // setpoint (all horizontal, world frame).
  void Predict(const Eigen::Vector2d& p0, const Eigen::Vector2d& v0, const Eigen::Vector2d& setpoint,
               std::vector<Eigen::Vector2d>* out) const;

 private:
  double step_s_;
  int steps_;
  std::vector<double> gain_[2];  // c' Gamma_k
  std::vector<double> vel_[2];   // c' Phi^k e_2: the response to an initial velocity
};

}  // namespace tacsim

#endif  // TACSIM_SRC_SAFETY_CLOSED_LOOP_H_
