#include "controllers/encircle/encircle_common.h"
#include "controllers/team_keys.h"

#include <cmath>
#include <filesystem>
#include <numbers>

#include "src/common/paths.h"
#include "src/tactic/diagnostics.h"

namespace tacsim::encircle {

EncircleConfig ReadEncircleConfig(YamlMap& params, const TacticContext& ctx) {
  EncircleConfig c;
  c.radius_m = params.Number("radius_m", std::nullopt, Range::Positive());
  c.omega_radps = params.Number("omega_radps", std::nullopt, Range::Closed(-2.0, 2.0));
  if (c.omega_radps == 0.0) params.Fail("omega_radps", "must be non-zero (the direction of travel)");
  c.start_time_s = params.Number("start_time_s", 0.0, Range::NonNegative());
  c.min_radius_m = params.Number("min_radius_m", 0.2, Range::Positive());
  if (c.min_radius_m >= c.radius_m) {
    params.Fail("min_radius_m", "must be smaller than radius_m (" + std::to_string(c.radius_m) + ")");
  }
  c.yaw_rad = params.Number("yaw_rad", 0.0, Range::Closed(-std::numbers::pi, std::numbers::pi));
  c.plant = ctx.plant;
  // Optional (read only when given, so `tacsim tactics` lists it as optional: default "", the
  // vehicle's plant model, TacticContext::plant).
  std::filesystem::path p = params.Has("plant_model") ? params.String("plant_model", "") : "";
  if (!p.empty()) {
    if (p.is_relative()) {
      const auto rel = std::filesystem::path(params.file()).parent_path() / p;
      if (PathExists(rel)) p = rel;
    }
    c.plant = LoadPlantModel(p.string());
  }
  YamlMap t = params.OptionalMap("target_estimator");
  c.target.window_s = t.Number("window_s", c.target.window_s, Range::Positive());
  c.target.min_spacing_s = t.Number("min_spacing_s", c.target.min_spacing_s, Range::NonNegative());
  c.target.degree = t.Integer("degree", c.target.degree, Range::Closed(0, 2));
  c.target.extrapolate_max_s =
      t.Number("extrapolate_max_s", c.target.extrapolate_max_s, Range::NonNegative());
  c.target.lost_after_s = t.Number("lost_after_s", c.target.lost_after_s, Range::Positive());
  t.Finish();
  return c;
}

std::vector<std::string> CommonDiagnosticNames() {
  return {diag::kRadiusEst, diag::kThetaEst, diag::kOmegaEst, diag::kRadiusRef,
          diag::kOmegaRef,  diag::kMpcCost,  diag::kMpcU1,    diag::kMpcU2};
}

ReferenceCircle EncircleBase::Circle(bool encircling) const {
  ReferenceCircle c;
  c.centre = ReferenceCircle::Centre::kTarget;
  c.radius_m = config_.radius_m;
  c.omega_radps = config_.omega_radps;
  c.encircling = encircling;
  return c;
}

TacticReport EncircleBase::EncirclingReport() {
  TacticReport r;
  r.circle = Circle(true);
  r.mode_switch = searched_;
  searched_ = false;
  return r;
}

EncircleBase::EncircleBase(const TacticContext& ctx, EncircleConfig config)
    : ctx_(ctx), config_(std::move(config)), target_(config_.target) {
  last_setpoint_.position_m = ctx.initial_position_m;
  last_setpoint_.position_m.z() = ctx.cruise_altitude_m;
  last_setpoint_.yaw_rad = config_.yaw_rad;
}

bool EncircleBase::UpdateTarget(const Observation& obs) {
  if (obs.target) target_.Add(obs.target->stamp_s, obs.target->position_m.head<2>());
  return obs.time_s >= config_.start_time_s && target_.Valid(obs.time_s);
}

PolarState EncircleBase::PolarOf(const Observation& obs) const {
  const TargetKinematics t = TargetAt(obs.time_s);
  return CartesianToPolar(obs.estimate.position_m.head<2>() - t.position_m,
                          obs.estimate.velocity_mps.head<2>() - t.velocity_mps,
                          config_.min_radius_m);
}

PositionSetpoint EncircleBase::MakeSetpoint(const Eigen::Vector2d& xy_m, const Observation& obs) {
  if (xy_m.allFinite()) {
    last_setpoint_.position_m = Eigen::Vector3d(xy_m.x(), xy_m.y(), obs.cruise_altitude_m);
    last_setpoint_.yaw_rad = config_.yaw_rad;
  }
  return last_setpoint_;
}

void EncircleBase::RecordPrediction(double t0_s, const PolarState& s, const TargetKinematics& t,
                                    const Eigen::MatrixXd& y_predicted) {
  predicted_.clear();
  const int p = static_cast<int>(y_predicted.cols());
  if (y_predicted.rows() != 2 || p < 1 || !y_predicted.allFinite()) return;
  const double dt = ctx_.period_s;
  Eigen::MatrixXd rt(2, p + 1);
  rt.col(0) << s.r_m, s.theta_rad;
  double w = s.theta_dot_radps;
  for (int i = 1; i <= p; ++i) {
    rt(0, i) = y_predicted(0, i - 1);
    rt(1, i) = rt(1, i - 1) + 0.5 * dt * (w + y_predicted(1, i - 1));
    w = y_predicted(1, i - 1);
  }
  predicted_.t0_s = t0_s;
  predicted_.period_s = dt;
  predicted_.samples = rt;
  predicted_.rate_after = Eigen::Vector2d(0.0, w);
  predicted_target_m_ = t.position_m;
  predicted_target_mps_ = t.velocity_mps;
  if (!predicted_.finite() || !t.position_m.allFinite() || !t.velocity_mps.allFinite()) {
    predicted_.clear();
  }
}

std::optional<std::vector<Eigen::Vector2d>> EncircleBase::PredictedPath(double time_s, double step_s,
                                                                        int steps) const {
  if (predicted_.empty()) return std::nullopt;
  return predicted_.Resample(time_s, step_s, steps, [&](double t, const Eigen::VectorXd& rt) {
    return Eigen::Vector2d(predicted_target_m_ + predicted_target_mps_ * (t - predicted_.t0_s) +
                           rt(0) * Eigen::Vector2d(std::cos(rt(1)), std::sin(rt(1))));
  });
}

Command EncircleBase::HoldCommand(const Observation& obs, const std::string& mode) {
  predicted_.clear();
  Command cmd;
  cmd.setpoint = MakeSetpoint(ctx_.initial_position_m.head<2>(), obs);
  cmd.mode = mode;
  cmd.outgoing.push_back(StatusMessage(obs, cmd.setpoint, mode));
  cmd.report.circle = Circle(false);
  searched_ = obs.time_s >= config_.start_time_s;
  return cmd;
}

Message EncircleBase::StatusMessage(const Observation& obs, const PositionSetpoint& sp,
                                    const std::string& mode) const {
  Message m;
  m.sender = obs.self_index;
  m.sent_time_s = obs.time_s;
  m.position_m = obs.estimate.position_m;
  m.velocity_mps = obs.estimate.velocity_mps;
  m.setpoint_m = sp.position_m;
  m.has_target = target_.Valid(obs.time_s);
  if (m.has_target) {
    m.target_position_m.head<2>() = TargetAt(obs.time_s).position_m;
  }
  team::SetEncircling(m, mode == "encircle");
  m.mode = mode;
  return m;
}

std::vector<double> EncircleBase::CommonDiagnostics(const PolarState& s, double omega_ref_radps,
                                                    double mpc_cost, double u1,
                                                    double u2) const {
  return {s.r_m, s.theta_rad, s.theta_dot_radps, config_.radius_m, omega_ref_radps, mpc_cost, u1, u2};
}

void NeighbourTable::Update(const std::vector<Message>& inbox, int self_index) {
  for (const Message& m : inbox) {
    if (m.sender == self_index || m.sender < 0) continue;
    if (!m.position_m.allFinite() || !m.velocity_mps.allFinite()) continue;
    auto it = latest_.find(m.sender);
    if (it == latest_.end() || it->second.sent_time_s <= m.sent_time_s) latest_[m.sender] = m;
  }
}

std::vector<Eigen::Vector2d> NeighbourTable::Positions(double time_s, double timeout_s) const {
  std::vector<Eigen::Vector2d> out;
  for (const auto& [id, m] : latest_) {
    const double age = time_s - m.sent_time_s;
    if (age > timeout_s) continue;
    out.push_back(m.position_m.head<2>() + m.velocity_mps.head<2>() * std::max(0.0, age));
  }
  return out;
}

}  // namespace tacsim::encircle
