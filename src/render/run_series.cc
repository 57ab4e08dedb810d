#include "src/render/run_series.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "src/common/error.h"
#include "src/yaml/yaml_reader.h"
#include "src/tactic/diagnostics.h"
#include "src/tactic/report.h"

namespace tacsim::render {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> Optional(const LogTable& log, const std::string& name) {
  return log.Has(name) ? log.Column(name) : std::vector<double>();
}

// d y / d t by central differences (one-sided at the ends); NaN-safe.
std::vector<double> Derivative(const std::vector<double>& t, const std::vector<double>& y) {
  const size_t n = y.size();
  std::vector<double> d(n, kNaN);
  if (n < 2) return d;
  for (size_t i = 0; i < n; ++i) {
    const size_t a = i == 0 ? 0 : i - 1, b = i + 1 == n ? n - 1 : i + 1;
    const double dt = t[b] - t[a];
    if (dt > 0.0) d[i] = (y[b] - y[a]) / dt;
  }
  return d;
}

// Removes 2 pi jumps so the angle is continuous.
std::vector<double> Unwrap(const std::vector<double>& a) {
  std::vector<double> u(a);
  double offset = 0.0;
  for (size_t i = 1; i < a.size(); ++i) {
    if (!std::isfinite(a[i]) || !std::isfinite(a[i - 1])) {
      u[i] = a[i] + offset;
      continue;
    }
    const double step = a[i] - a[i - 1];
    offset -= 2.0 * M_PI * std::round(step / (2.0 * M_PI));
    u[i] = a[i] + offset;
  }
  return u;
}

}  // namespace

RunSeries BuildRunSeries(const LogTable& log, const RunInfo& info) {
  RunSeries s;
  if (!log.Has("t_s")) throw InputError("log has no column 't_s'");
  s.t = log.Column("t_s");
  const size_t n = s.t.size();
  if (info.has_target && log.Has("target.x_m") && log.Has("target.y_m")) {
    s.target_x = log.Column("target.x_m");
    s.target_y = log.Column("target.y_m");
    s.target_z = log.Has("target.z_m") ? log.Column("target.z_m") : std::vector<double>(n, 0.0);
  }
  for (const auto& vi : info.vehicles) {
    VehicleSeries v;
    v.name = vi.name;
    const std::string p = vi.name + ".";
    for (const char* c : {"x_m", "y_m", "z_m"}) {
      if (!log.Has(p + c)) throw InputError("log has no column '" + p + c + "'");
    }
    v.x = log.Column(p + "x_m");
    v.y = log.Column(p + "y_m");
    v.z = log.Column(p + "z_m");
    v.roll = Optional(log, p + "roll_rad");
    v.pitch = Optional(log, p + "pitch_rad");
    v.yaw = Optional(log, p + "yaw_rad");
    if (log.Has(p + "vx_mps") && log.Has(p + "vy_mps")) {
      const auto vx = log.Column(p + "vx_mps"), vy = log.Column(p + "vy_mps");
      for (size_t i = 0; i < n; ++i) v.speed.push_back(std::hypot(vx[i], vy[i]));
    } else {
      const auto vx = Derivative(s.t, v.x), vy = Derivative(s.t, v.y);
      for (size_t i = 0; i < n; ++i) v.speed.push_back(std::hypot(vx[i], vy[i]));
    }
    if (log.Has(p + "mode")) v.mode = log.TextColumn(p + "mode");
    v.crashed = Optional(log, p + "crashed");
    v.safety_dx = Optional(log, p + "safety_dx_m");
    v.safety_dy = Optional(log, p + "safety_dy_m");
    // Polar quantities from the true positions (graded like metrics.json, never the tactic's
    // estimate); only while encircling when the log has the report's circle column.
    const std::vector<double> ref_r = Optional(log, p + kReportRadiusColumn);
    const std::vector<double> ref_w = Optional(log, p + kReportOmegaColumn);
    const bool masked = !ref_r.empty();
    const bool ever_encircles =
        std::any_of(ref_r.begin(), ref_r.end(), [](double x) { return std::isfinite(x); });
    if (s.has_target() && (!masked || ever_encircles)) {
      for (size_t i = 0; i < n; ++i) {
        const bool on = !masked || std::isfinite(ref_r[i]);
        const double dx = v.x[i] - s.target_x[i], dy = v.y[i] - s.target_y[i];
        v.r.push_back(on ? std::hypot(dx, dy) : kNaN);
        v.theta.push_back(on ? std::atan2(dy, dx) : kNaN);
      }
      v.omega = Derivative(s.t, Unwrap(v.theta));
    }
    if (masked) {
      if (ever_encircles) {
        v.r_ref = ref_r;
        v.omega_ref = ref_w;
      }
    } else {
      // A log without the report's columns: run_info's desired circle for the whole run.
      if (std::isfinite(vi.desired_radius_m) && !v.r.empty()) v.r_ref.assign(n, vi.desired_radius_m);
      if (std::isfinite(vi.desired_omega_radps) && !v.omega.empty()) {
        v.omega_ref.assign(n, vi.desired_omega_radps);
      }
    }
    // For the figures only (never graded): the MPC's own numbers, from its diagnostics.
    v.mpc_cost = Optional(log, p + diag::kMpcCost);
    v.u1 = Optional(log, p + diag::kMpcU1);
    v.u2 = Optional(log, p + diag::kMpcU2);
    s.vehicles.push_back(std::move(v));
  }
  return s;
}

double RunSeries::RadiusErrPct(size_t k, size_t i) const {
  const auto& v = vehicles[k];
  if (v.r.empty() || v.r_ref.empty() || !(std::abs(v.r_ref[i]) > 0.0)) return kNaN;
  return 100.0 * (v.r[i] - v.r_ref[i]) / v.r_ref[i];
}

double RunSeries::OmegaErrPct(size_t k, size_t i) const {
  const auto& v = vehicles[k];
  if (v.omega.empty() || v.omega_ref.empty() || !(std::abs(v.omega_ref[i]) > 0.0)) return kNaN;
  return 100.0 * (v.omega[i] - v.omega_ref[i]) / v.omega_ref[i];
}

std::vector<std::vector<double>> LeadSeparation(const RunSeries& s) {
  std::vector<size_t> with_theta;
  for (size_t k = 0; k < s.vehicles.size(); ++k) {
    if (!s.vehicles[k].theta.empty()) with_theta.push_back(k);
  }
  if (with_theta.size() < 2) return {};
  std::vector<std::vector<double>> out(s.vehicles.size());
  const size_t n = s.t.size();
  std::vector<std::pair<double, size_t>> order;
  for (size_t i = 0; i < n; ++i) {
    // Only the vehicles encircling at this row (finite theta) share the circle.
    order.clear();
    for (size_t k : with_theta) {
      const double th = i < s.vehicles[k].theta.size() ? s.vehicles[k].theta[i] : kNaN;
      out[k].push_back(kNaN);
      if (!std::isfinite(th)) continue;
      const double a = std::remainder(th, 2.0 * M_PI);
      order.push_back({a < 0.0 ? a + 2.0 * M_PI : a, k});
    }
    if (order.size() < 2) continue;
    std::sort(order.begin(), order.end());
    for (size_t j = 0; j < order.size(); ++j) {
      const auto& [a, k] = order[j];
      const double lead = order[(j + 1) % order.size()].first;
      double gap = lead - a;
      if (gap <= 0.0) gap += 2.0 * M_PI;  // wraps past 2 pi (and the 2-vehicle tie case)
      out[k].back() = gap;
    }
  }
  std::vector<std::vector<double>> result;
  for (size_t k : with_theta) result.push_back(std::move(out[k]));
  return result;
}

double Interpolate(const std::vector<double>& t, const std::vector<double>& y, double tq) {
  if (t.empty()) return kNaN;
  if (tq <= t.front()) return y.front();
  if (tq >= t.back()) return y.back();
  const size_t i = SampleAtOrBefore(t, tq);
  const double dt = t[i + 1] - t[i];
  const double w = dt > 0.0 ? (tq - t[i]) / dt : 0.0;
  return y[i] + w * (y[i + 1] - y[i]);
}

size_t SampleAtOrBefore(const std::vector<double>& t, double tq) {
  auto it = std::upper_bound(t.begin(), t.end(), tq);
  return it == t.begin() ? 0 : static_cast<size_t>(it - t.begin()) - 1;
}

}  // namespace tacsim::render
