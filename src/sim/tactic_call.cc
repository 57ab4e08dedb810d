#include "src/sim/tactic_call.h"

#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <utility>

namespace tacsim {
namespace {

bool Finite(const PositionSetpoint& s) {
  return s.position_m.allFinite() && std::isfinite(s.yaw_rad) && s.velocity_ff_mps.allFinite();
}

std::string Time(double t_s) {
  char s[32];
  std::snprintf(s, sizeof(s), "%.3f", t_s);
  return s;
}

// What a catch-all saw, as text.
std::string CurrentException() {
  try {
    throw;
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
    return "an exception that is not a std::exception";
  }
}

}  // namespace

std::string TacticFailure::Describe() const {
  return "vehicle " + vehicle + ", tactic '" + tactic + "', t = " + Time(time_s) + " s: " + message;
}

TacticGuard::TacticGuard(std::string vehicle, std::string tactic, size_t diagnostics, int team_size)
    : vehicle_(std::move(vehicle)), tactic_(std::move(tactic)), diagnostics_(diagnostics), team_size_(team_size) {}

void TacticGuard::Fail(double time_s, const std::string& message) {
  failure_ = TacticFailure{vehicle_, tactic_, time_s, message};
  notes_.push_back({"tactic_failed", "tactic '" + tactic_ + "': " + message});
}

void TacticGuard::CheckReport(TacticReport& report) {
  std::string why;
  if (const auto& c = report.circle; c && c->encircling) {  // only encircling ticks are graded
    if (!(std::isfinite(c->radius_m) && c->radius_m > 0.0)) {
      why = "circle radius_m " + std::to_string(c->radius_m);
    } else if (!std::isfinite(c->omega_radps)) {
      why = "circle omega_radps " + std::to_string(c->omega_radps);
    } else if (c->centre == ReferenceCircle::Centre::kPoint && !c->centre_m.allFinite()) {
      why = "circle centre_m not finite";
    }
    if (!why.empty()) report.circle.reset();
  }
  if (const auto& s = report.slot) {
    std::string slot;
    if (!s->offset_m.allFinite()) slot = "slot offset_m not finite";
    if (s->leader_index < 0 || s->leader_index >= team_size_) {
      slot = "slot leader_index " + std::to_string(s->leader_index) + " (team of " + std::to_string(team_size_) + ")";
    }
    if (!slot.empty()) {
      why += (why.empty() ? "" : ", ") + slot;
      report.slot.reset();
    }
  }
  const double v = report.reference_speed_mps;
  if (std::isinf(v) || v < 0.0) {  // NaN is valid: speed not graded
    why += (why.empty() ? "" : ", ") + ("reference_speed_mps " + std::to_string(v));
    report.reference_speed_mps = std::numeric_limits<double>::quiet_NaN();
  }
  if (why.empty()) return;
  if (invalid_reports_++ == 0) {
    notes_.push_back({"report_invalid", why + ": not graded (the first; metrics.json counts them in invalid_reports)"});
  }
}

std::optional<Command> TacticGuard::Step(Tactic& tactic, const Observation& obs) {
  if (failed()) return std::nullopt;
  std::optional<Command> cmd;
  try {
    cmd = tactic.Step(obs);
  } catch (...) {
    Fail(obs.time_s, "Step() threw: " + CurrentException());
    return std::nullopt;
  }
  if (cmd->diagnostics.size() != diagnostics_) {
    Fail(obs.time_s, "Step() returned " + std::to_string(cmd->diagnostics.size()) +
                         " diagnostics, DiagnosticNames() names " + std::to_string(diagnostics_) +
                         " (one value per name, NaN when not applicable)");
    return std::nullopt;
  }
  if (!Finite(cmd->setpoint)) {
    ++setpoint_rejections_;
    notes_.push_back({"setpoint_rejected", "non-finite tactic setpoint; holding the previous one"});
  }
  CheckReport(cmd->report);
  return cmd;
}

std::optional<PositionSetpoint> TacticGuard::Inner(Tactic& tactic, const Observation& obs) {
  if (failed()) return std::nullopt;
  PositionSetpoint sp;
  try {
    sp = tactic.InnerStep(obs);
  } catch (...) {
    Fail(obs.time_s, "InnerStep() threw: " + CurrentException());
    return std::nullopt;
  }
  if (Finite(sp)) return sp;
  ++setpoint_rejections_;
  if (inner_rejections_++ == 0) {
    notes_.push_back({"setpoint_rejected",
                      "non-finite InnerStep() setpoint; holding the tracked one (the first; metrics.json "
                      "counts them all in setpoint_rejections)"});
  }
  return std::nullopt;
}

std::vector<TacticNote> TacticGuard::TakeNotes() {
  std::vector<TacticNote> out;
  out.swap(notes_);
  return out;
}

}  // namespace tacsim
