#include "src/vehicle/mixer.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace tacsim {

bool VehicleParams::PlusLayout() const {
  const double l = arm_m, c = yaw_moment_m;
  const Rotor plus[4] = {{l, 0.0, -c}, {0.0, l, c}, {-l, 0.0, -c}, {0.0, -l, c}};
  if (rotor_count != 4) return false;
  for (int i = 0; i < 4; ++i) {
    const Rotor& r = rotors[i];
    if (r.x_m != plus[i].x_m || r.y_m != plus[i].y_m || r.yaw_moment_m != plus[i].yaw_moment_m) return false;
  }
  return true;
}

AllocationMatrix Allocation(const VehicleParams& p) {
  AllocationMatrix b{};
  for (int i = 0; i < p.rotor_count; ++i) {
    const Rotor& r = p.rotors[i];
    b[0][i] = 1.0;
    b[1][i] = r.y_m;   // (x, y, 0) x (0, 0, F) = (y F, -x F, 0)
    b[2][i] = -r.x_m;
    b[3][i] = r.yaw_moment_m;
  }
  return b;
}

namespace {

Eigen::MatrixXd AllocationEigen(const VehicleParams& p) {
  const AllocationMatrix a = Allocation(p);
  Eigen::MatrixXd b(4, p.rotor_count);
  for (int k = 0; k < 4; ++k) {
    for (int i = 0; i < p.rotor_count; ++i) b(k, i) = a[k][i];
  }
  return b;
}

}  // namespace

bool AllocationFullRank(const VehicleParams& p) {
  return Eigen::FullPivLU<Eigen::MatrixXd>(AllocationEigen(p)).rank() == 4;
}

MixingMatrix MixingFromAllocation(const VehicleParams& p) {
  const int n = p.rotor_count;
  const Eigen::MatrixXd b = AllocationEigen(p);
  // Least-norm right inverse B^T (B B^T)^-1; B has full row rank (VehicleBinding checks it).
  const Eigen::Matrix4d bbt = b * b.transpose();
  const Eigen::MatrixXd m = b.transpose() * bbt.inverse();
  MixingMatrix out{};
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 4; ++k) out[i][k] = m(i, k);
  }
  return out;
}

Mixer::Mixer(const VehicleParams& p) : p_(p), plus_(p.PlusLayout()), m_(MixingFromAllocation(p)) {}

std::array<double, kMaxRotors> Mixer::Thrusts(double t, double tx, double ty, double tz) const {
  std::array<double, kMaxRotors> f{};
  if (plus_) {
    // The closed form of the header, operation for operation.
    const double l2 = 2.0 * p_.arm_m, c4 = 4.0 * p_.yaw_moment_m;
    f[0] = t / 4.0 - ty / l2 - tz / c4;
    f[1] = t / 4.0 + tx / l2 + tz / c4;
    f[2] = t / 4.0 + ty / l2 - tz / c4;
    f[3] = t / 4.0 - tx / l2 + tz / c4;
    return f;
  }
  for (int i = 0; i < p_.rotor_count; ++i) {
    const auto& r = m_[i];
    f[i] = r[0] * t + r[1] * tx + r[2] * ty + r[3] * tz;
  }
  return f;
}

MixerOutput Mixer::Mix(double thrust_n, double tau_x_nm, double tau_y_nm, double tau_z_nm) const {
  MixerOutput out;
  if (!std::isfinite(thrust_n) || !std::isfinite(tau_x_nm) || !std::isfinite(tau_y_nm) ||
      !std::isfinite(tau_z_nm)) {
    out.saturated = true;
    return out;  // all zero: never send NaN to a motor
  }
  const int n = p_.rotor_count;
  const double f_max = p_.thrust_gain_n * p_.u_max;
  // 1. Yaw gets what is left after roll/pitch at this collective.
  std::array<double, kMaxRotors> f = Thrusts(thrust_n, tau_x_nm, tau_y_nm, 0.0);
  const double lo = *std::min_element(f.begin(), f.begin() + n);
  const double hi = *std::max_element(f.begin(), f.begin() + n);
  double tz_max = 0.0;
  if (plus_) {
    const double yaw_room = std::max(0.0, std::min(lo, f_max - hi));  // per-rotor margin [N]
    tz_max = yaw_room * 4.0 * p_.yaw_moment_m;
  } else {
    // The largest |tau_z| for which every rotor's f_i + M_i3 tau_z stays in [0, f_max].
    tz_max = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      const double room = std::max(0.0, std::min(f[i], f_max - f[i]));
      const double per_nm = std::fabs(m_[i][3]);
      if (per_nm > 0.0) tz_max = std::min(tz_max, room / per_nm);
    }
  }
  const double tz = std::clamp(tau_z_nm, -tz_max, tz_max);
  if (tz != tau_z_nm) out.saturated = true;
  f = Thrusts(thrust_n, tau_x_nm, tau_y_nm, tz);
  // 2. Shift the collective so the roll/pitch differential fits in [0, f_max] if it can.
  const double lo2 = *std::min_element(f.begin(), f.begin() + n);
  const double hi2 = *std::max_element(f.begin(), f.begin() + n);
  double shift = 0.0;
  if (hi2 - lo2 <= f_max) {
    if (lo2 < 0.0) shift = -lo2;
    if (hi2 > f_max) shift = f_max - hi2;
  }
  for (int i = 0; i < n; ++i) {
    const double fi = f[i] + shift;
    const double ci = std::clamp(fi, 0.0, f_max);
    if (ci != f[i]) out.saturated = true;
    out.u[i] = ci / p_.thrust_gain_n;
  }
  return out;
}

MixerOutput Mix(const VehicleParams& p, double thrust_n, double tau_x_nm, double tau_y_nm,
                double tau_z_nm) {
  return Mixer(p).Mix(thrust_n, tau_x_nm, tau_y_nm, tau_z_nm);
}

std::array<double, 4> Wrench(const VehicleParams& p, const std::array<double, kMaxRotors>& f) {
  const AllocationMatrix b = Allocation(p);
  std::array<double, 4> w{};
  for (int k = 0; k < 4; ++k) {
    for (int i = 0; i < p.rotor_count; ++i) w[k] += b[k][i] * f[i];
  }
  return w;
}

}  // namespace tacsim
