#include "src/sensing/target.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tacsim {
namespace {

// The sine motion's lateral direction: perpendicular to the drift in the xy plane (+y if none).
Eigen::Vector3d SineLateral(const Eigen::Vector3d& drift_mps) {
  const Eigen::Vector3d lateral(-drift_mps.y(), drift_mps.x(), 0.0);
  return lateral.norm() > 1e-12 ? Eigen::Vector3d(lateral.normalized()) : Eigen::Vector3d::UnitY();
}

}  // namespace

Eigen::Vector3d TargetConfig::PositionAt(double t_s) const {
  const double t = std::max(0.0, t_s - start_s);
  Eigen::Vector3d p = position_m;
  if (motion == Motion::kLine || motion == Motion::kSine) p += velocity_mps * t;
  if (motion == Motion::kSine) {
    p += SineLateral(velocity_mps) * amplitude_m * std::sin(2.0 * std::numbers::pi * frequency_hz * t);
  }
  return p;
}

Eigen::Vector3d TargetConfig::VelocityAt(double t_s) const {
  if (t_s < start_s || (motion != Motion::kLine && motion != Motion::kSine)) {
    return Eigen::Vector3d::Zero();
  }
  Eigen::Vector3d v = velocity_mps;
  if (motion == Motion::kSine) {
    const double w = 2.0 * std::numbers::pi * frequency_hz;
    v += SineLateral(velocity_mps) * amplitude_m * w * std::cos(w * (t_s - start_s));
  }
  return v;
}

}  // namespace tacsim
