// The runner's side of the safety layer (src/safety/README.md): builds one filter per vehicle,
// filters the tactic's setpoint at every low-level tick, delivers and broadcasts predictions over
// a radio with the scenario's comms model, announces fallen and removed vehicles, and records
// interventions. With the layer off (or a vehicle opted out) the setpoint passes untouched and
// no random number is drawn: the safety radio has its own seeded loss stream.
#include <cmath>
#include <map>

#include "src/sim/simulation.h"

#include "src/common/seed.h"

namespace tacsim {
namespace {

// An intervention ends after this long without a deflection [s] (one event per episode, not
// per tick).
constexpr double kEpisodeGapS = 1.0;

std::string Cm(double m) { return std::to_string(static_cast<int>(std::lround(100.0 * m))) + " cm"; }

}  // namespace

void Simulation::SafetyBuild() {
  const SafetyConfig& c = scenario_.safety;
  const int n = static_cast<int>(vehicles_.size());
  for (auto& v : vehicles_) safety_names_.push_back(v.name);
  safety_gone_.assign(n, 0);
  if (!c.enabled) return;
  // Cells of the largest separation kept; queries widen by the reaches of the predictions.
  const double cell = c.radius_m + c.max_stale_margin_m;
  for (int i = 0; i < n; ++i) {
    vehicles_[i].safety = std::make_unique<SafetyFilter>(c, scenario_.vehicles[i].plant_model, i);
    vehicles_[i].known = std::make_unique<NeighbourTable>(n, cell);
  }
  safety_comms_ = std::make_unique<CommsChannel>(scenario_.comms, n, DeriveSeed(scenario_.seed, kSafetySeeds));
  steps_per_broadcast_ = std::max(1L, std::lround(c.broadcast_period_s / dt_));
  // Static boxes of the world body that collide (walls). Geoms that collide with nothing are
  // scenery: worlds/lab_4x4.xml's room walls are drawn for the eye and the wake only, and taking
  // them as obstacles would break lab_switch, whose circle (target (1.9, 0.4), R_D = 1 m) reaches
  // x = 2.9 m, 8 cm from the drawn wall's face (src/safety/README.md, Walls).
  const mjModel* scene = model();
  for (int g = 0; g < scene->ngeom; ++g) {
    if (scene->geom_bodyid[g] != 0 || scene->geom_type[g] != mjGEOM_BOX) continue;
    if (scene->geom_contype[g] == 0 && scene->geom_conaffinity[g] == 0) continue;
    const mjtNum* q = scene->geom_quat + 4 * g;
    ObstacleBox b;
    b.centre_m = Eigen::Vector2d(scene->geom_pos[3 * g], scene->geom_pos[3 * g + 1]);
    b.half_m = Eigen::Vector2d(scene->geom_size[3 * g], scene->geom_size[3 * g + 1]);
    b.yaw_rad = std::atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
    obstacles_.boxes.push_back(b);
  }
  metrics_->AddExtra("safety_interventions", 0);
}

const PositionSetpoint& Simulation::SafeSetpoint(int i, bool tactic_phase) {
  VehicleRuntime& v = vehicles_[i];
  v.flown_setpoint = v.setpoint;
  v.deflected = false;
  const bool failed = std::any_of(v.motor_failed.begin(), v.motor_failed.end(), [](char f) { return f != 0; });
  if (!v.safety || !scenario_.vehicles[i].safety_enabled || !tactic_phase || !v.airborne || failed) {
    return v.flown_setpoint;
  }
  const double t = time_s();
  const SafetyResult r = v.safety->Filter(t, v.estimate.position_m, v.estimate.velocity_mps, v.setpoint,
                                          *v.known, obstacles_, safety_names_);
  if (r.deflected && r.setpoint.position_m.allFinite() && r.setpoint.velocity_ff_mps.allFinite()) {
    v.flown_setpoint = r.setpoint;
    v.deflected = true;
    v.last_deflected_s = t;
    if (!v.in_intervention) {
      v.in_intervention = true;
      ++v.safety_interventions;  // the team's total: after the vehicles' parallel part
      Event(v.name, "safety", "yields to " + r.cause + ": predicted " + Cm(r.cause_violation_m) +
                                  " inside the bound; setpoint moved " + Cm(r.deflection_m.norm()));
    }
  } else if (v.in_intervention && t - v.last_deflected_s >= kEpisodeGapS - 1e-9) {
    v.in_intervention = false;
    Event(v.name, "safety_clear", "tactic setpoint flown again");
  }
  return v.flown_setpoint;
}

PredictedTrajectory Simulation::OwnPrediction(int i, double t) const {
  const VehicleRuntime& v = vehicles_[i];
  const SafetyConfig& c = scenario_.safety;
  // An MPC tactic's own prediction while its setpoint is flown as it is (tactic phase, not
  // deflected); else, and for every other tactic, the closed loop under the flown setpoint.
  if (t >= scenario_.takeoff_s - 1e-9 && !v.deflected) {
    const auto path = v.tactic->PredictedPath(t, c.step_s, c.Steps());
    bool ok = path && static_cast<int>(path->size()) == c.Steps() + 1;
    for (size_t k = 0; ok && k < path->size(); ++k) ok = (*path)[k].allFinite();
    if (ok) {
      PredictedTrajectory p;
      p.stamp_s = t;
      p.step_s = c.step_s;
      p.position_m.reserve(path->size());
      // Altitude held, as in the closed-loop prediction.
      for (const auto& q : *path) p.position_m.emplace_back(q.x(), q.y(), v.estimate.position_m.z());
      return p;
    }
  }
  return v.safety->Predict(t, v.estimate.position_m, v.estimate.velocity_mps, v.flown_setpoint);
}

void Simulation::SafetyTick() {
  if (!safety_comms_) return;
  const double t = time_s();
  const int n = static_cast<int>(vehicles_.size());
  // Announcements (the ground station's map): fallen vehicles are static obstacles where they
  // lie; removed ones have left the arena. Either way their last prediction is forgotten.
  obstacles_.fallen_m.clear();
  for (int j = 0; j < n; ++j) {
    const VehicleRuntime& w = vehicles_[j];
    if (w.crashed && w.alive) obstacles_.fallen_m.push_back(w.truth.position_m.head<2>());
    if ((w.crashed || !w.alive) && !safety_gone_[j]) {
      safety_gone_[j] = 1;
      for (auto& v : vehicles_) v.known->Forget(j);
    }
  }
  // Each vehicle's inbox into its own table (on the pool: it touches only that vehicle's).
  ForEachVehicle([this, t](int i) {
    if (safety_gone_[i]) return;
    for (const Message& m : safety_comms_->Collect(i, t)) {
      if (!safety_gone_[m.sender]) vehicles_[i].known->Offer(m.sender, m.prediction);
    }
  }, parallel_team_);
  if (step_ % steps_per_broadcast_ != 0) return;
  std::vector<Eigen::Vector3d> positions;
  std::vector<bool> alive;
  for (const auto& v : vehicles_) {
    positions.push_back(v.truth.position_m);
    alive.push_back(v.alive && !v.crashed);
  }
  const SafetyConfig& c = scenario_.safety;
  // The predictions on the pool (each reads only its vehicle), the broadcasts in vehicle order
  // (the radio's loss stream is drawn in that order).
  predictions_.resize(n);
  ForEachVehicle([this, t, &c](int i) {
    const VehicleRuntime& v = vehicles_[i];
    if (safety_gone_[i]) return;
    const bool failed = std::any_of(v.motor_failed.begin(), v.motor_failed.end(), [](char f) { return f != 0; });
    if (failed) {
      predictions_[i] = BallisticPrediction(t, v.estimate.position_m, v.estimate.velocity_mps, c.step_s,
                                            c.Steps(), v.params.gravity_mps2);
    } else {
      predictions_[i] = OwnPrediction(i, t);
      predictions_[i].yields = scenario_.vehicles[i].safety_enabled;
    }
  }, parallel_team_);
  for (int i = 0; i < n; ++i) {
    VehicleRuntime& v = vehicles_[i];
    if (safety_gone_[i]) continue;
    Message m;
    m.sender = i;
    m.sent_time_s = t;
    m.position_m = v.estimate.position_m;
    m.velocity_mps = v.estimate.velocity_mps;
    m.setpoint_m = v.flown_setpoint.position_m;
    m.mode = v.mode;
    m.prediction = std::move(predictions_[i]);
    safety_comms_->Broadcast(m, t, positions, alive);
  }
  const CommsStats s = safety_comms_->stats();
  metrics_->AddExtra("safety_packets_sent", static_cast<double>(s.sent));
  metrics_->AddExtra("safety_packets_lost", static_cast<double>(s.lost));
}

}  // namespace tacsim
