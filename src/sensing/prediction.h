// A vehicle's short predicted trajectory, broadcast over the team radio for the safety layer
// (src/safety/README.md): positions at stamp_s + k * step_s, k = 0 .. size-1, in the world frame.
#ifndef TACSIM_SRC_SENSING_PREDICTION_H_
#define TACSIM_SRC_SENSING_PREDICTION_H_

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace tacsim {

struct PredictedTrajectory {
  double stamp_s = 0.0;                     // time of sample 0 [s]
  double step_s = 0.1;                      // sample spacing [s]
  std::vector<Eigen::Vector3d> position_m;  // empty: the message carries no prediction
  bool yields = true;      // the sender's own safety layer is on (it yields by the priority rule)
  bool controlled = true;  // false: motors failed, the prediction is ballistic; it avoids nobody

  bool empty() const { return position_m.empty(); }
  // Position at time t_s: linear interpolation, held constant before the first and after the
  // last sample (a hover is the best guess beyond the horizon).
  Eigen::Vector3d At(double t_s) const {
    const double u = (t_s - stamp_s) / step_s;
    const int last = static_cast<int>(position_m.size()) - 1;
    if (!(u > 0.0)) return position_m.front();
    if (u >= last) return position_m.back();
    const int k = static_cast<int>(std::floor(u));
    const double f = u - k;
    return (1.0 - f) * position_m[k] + f * position_m[k + 1];
  }
  // The straight line through sample 0 at the mean horizontal velocity (last - first) / span,
  // and the largest horizontal distance of any sample from it: At(t) lies within residual_m of
  // the line for t in the span, and within residual_m + |velocity| x (time outside it) beyond.
  struct Drift {
    Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
    double residual_m = 0.0;
  };
  // The fit of any samples (3-D or horizontal) spaced step_s apart.
  template <class Sample>
  static Drift FitDrift(const std::vector<Sample>& samples, double step_s) {
    Drift d;
    const int last = static_cast<int>(samples.size()) - 1;
    if (last <= 0) return d;
    const Eigen::Vector2d p0 = samples.front().template head<2>();
    d.velocity_mps = (samples.back().template head<2>() - p0) / (last * step_s);
    for (int k = 1; k < last; ++k) {
      d.residual_m = std::max(d.residual_m, (samples[k].template head<2>() - p0 - d.velocity_mps * (k * step_s)).norm());
    }
    return d;
  }
  Drift HorizontalDrift() const { return FitDrift(position_m, step_s); }
  // Largest horizontal distance of any sample from sample 0 [m] (for the neighbour search).
  double Reach() const {
    double r = 0.0;
    for (const auto& p : position_m) r = std::max(r, (p - position_m.front()).head<2>().norm());
    return r;
  }
};

}  // namespace tacsim

#endif  // TACSIM_SRC_SENSING_PREDICTION_H_
