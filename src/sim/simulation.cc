#include "src/sim/simulation.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>
#include <numbers>
#include <sstream>

#include "src/common/seed.h"
#include "src/vehicle/plant_model.h"
#include "src/yaml/yaml_reader.h"
#include "src/sim/aero_source.h"
#include "src/vehicle/binding.h"

namespace tacsim {
namespace {

bool SetpointFinite(const PositionSetpoint& s) {
  return s.position_m.allFinite() && std::isfinite(s.yaw_rad) && s.velocity_ff_mps.allFinite();
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Teams from this size on share their per-vehicle work over the pool (tactic and low-level ticks,
// mocap sampling, truth, crash tests); for smaller ones handing it over costs more than doing it
// (measured on 2 idle cores: 10 hovering vehicles, 20 s, 0.82 s wall at 1 thread, 0.94 s at 2).
constexpr int kParallelTeamMin = 16;

// Depth under the floor where removed vehicles are parked [m].
constexpr double kRemovedParkDepthM = 2.0;

// The vehicle whose work this thread runs (Simulation::ForEachVehicle), for held events.
thread_local int t_vehicle = 0;

std::string Fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.4g", v);
  return b;
}

// MuJoCo's default warning handler prints to stdout and appends to MUJOCO_LOG.TXT in the working
// directory; the runner's output is its files, so warnings go to stderr (an application that
// installed its own handler keeps it).
void WarnToStderr(const char* msg) { std::fprintf(stderr, "MuJoCo warning: %s\n", msg); }

}  // namespace

Simulation::Simulation(const Scenario& scenario, const TacticMaker& make_tactic)
    : scenario_(scenario) {
  if (mju_user_warning == nullptr) mju_user_warning = WarnToStderr;
  try {
    Build(make_tactic);
  } catch (const InputError& e) {
    if (scenario_.overrides.empty()) throw;
    throw AttributeToOverride(e, scenario_.path, scenario_.overrides);
  }
}

void Simulation::Build(const TacticMaker& make_tactic) {
  std::map<std::string, bool> validated;
  // Errors about files referenced by the scenario name the scenario key that referenced them.
  auto in_context = [](const InputLocation& where, const auto& f) {
    try {
      f();
    } catch (const InputError& e) {
      throw e.Within(where);
    }
  };
  for (const auto& v : scenario_.vehicles) {
    if (!validated[v.model_path]) {
      in_context(v.model_where, [&] { ValidateVehicleModel(v.model_path); });
      validated[v.model_path] = true;
    }
  }
  in_context(scenario_.world_where, [&] {
    ValidateWorldModel(scenario_.world_path);
    scene_xml_ = ComposeScene(scenario_);
  });
  // Per-vehicle worlds step elsewhere: their composed scene is only drawn (no contacts, no room
  // for them), and its data is made on first use (SyncView). scene_xml_ stays the full scene.
  if (shared_world()) {
    model_ = LoadModelFromString(scene_xml_, scenario_.path + " (composed scene)");
    data_.reset(mj_makeData(model_.get()));
  } else {
    model_ = LoadModelFromString(ComposeScene(scenario_, SceneUse::kView), scenario_.path + " (composed scene)");
  }
  dt_ = model_->opt.timestep;
  steps_per_low_level_ = scenario_.rates.physics_hz / scenario_.rates.low_level_hz;
  steps_per_tactic_ = std::lround(scenario_.rates.tactic_period_s * scenario_.rates.physics_hz);
  steps_per_log_ = scenario_.rates.physics_hz / scenario_.rates.log_hz;
  if (has_target()) {
    const int b = mj_name2id(model_.get(), mjOBJ_BODY, "target");
    target_mocap_id_ = b >= 0 ? model_->body_mocapid[b] : -1;
  }

  const int n = static_cast<int>(scenario_.vehicles.size());
  vehicles_.resize(n);
  for (int i = 0; i < n; ++i) {
    const VehicleConfig& cfg = scenario_.vehicles[i];
    VehicleRuntime& v = vehicles_[i];
    v.name = cfg.name;
    const VehicleBinding bind = VehicleBinding::FromModel(model_.get(), cfg.name + "/", cfg.model_path);
    v.body_id = bind.body_id;
    v.qpos_adr = bind.qpos_adr;
    v.qvel_adr = bind.qvel_adr;
    std::copy(std::begin(bind.actuator_ids), std::end(bind.actuator_ids), v.actuator_ids);
    std::copy(std::begin(bind.site_ids), std::end(bind.site_ids), v.site_ids);
    v.cage_geom = bind.cage_geom;
    v.params = bind.params;
    v.world_ids = bind;  // per-vehicle worlds rebind in BuildWorlds
    v.controller = std::make_unique<QballController>(v.params, cfg.gains);
    v.mocap = std::make_unique<VehicleSensing>(cfg.mocap, cfg.imu, cfg.estimator, v.params.gravity_mps2,
                                               DeriveSeed(scenario_.seed, kMocapSeeds, i),
                                               DeriveSeed(scenario_.seed, kImuSeeds, i),
                                               DeriveSeed(scenario_.seed, kDropoutSeeds, i));
    v.faults = cfg.faults;
    std::sort(v.faults.begin(), v.faults.end(),
              [](const FaultConfig& a, const FaultConfig& b) { return a.time_s < b.time_s; });

    TacticContext ctx;
    ctx.self_index = i;
    ctx.team_size = n;
    ctx.vehicle_name = cfg.name;
    ctx.initial_position_m = cfg.position_m;
    ctx.period_s = scenario_.rates.tactic_period_s;
    ctx.inner_period_s = 1.0 / scenario_.rates.low_level_hz;
    ctx.cruise_altitude_m = scenario_.cruise_altitude_m;
    ctx.plant = cfg.plant_model;
    YamlMap params = cfg.tactic_params.IsDefined() && !cfg.tactic_params.IsNull()
                         ? YamlMap(cfg.tactic_params, cfg.params_where, cfg.params_path)
                         : YamlMap::Empty(cfg.params_where, "vehicles." + std::to_string(i) + ".tactic.params");
    try {
      v.tactic = make_tactic(cfg.tactic, ctx, params);
    } catch (const InputError& e) {
      // Parameter errors already name the scenario file and key; an unknown tactic name does not.
      if (e.file() == cfg.params_where) throw;
      throw e.Within(cfg.tactic_where);
    }
    params.Finish();
    v.diag_names = v.tactic->DiagnosticNames();
    v.diagnostics.assign(v.diag_names.size(), std::numeric_limits<double>::quiet_NaN());
  }
  comms_ = std::make_unique<CommsChannel>(scenario_.comms, n, DeriveSeed(scenario_.seed, kCommsSeeds));
  std::vector<std::string> names;
  for (const auto& v : vehicles_) names.push_back(v.name);
  const double ss = scenario_.takeoff_s + 0.5 * (scenario_.duration_s - scenario_.takeoff_s);
  metrics_ = std::make_unique<MetricsAccumulator>(names, ss, scenario_.rates.tactic_period_s);
  force_.assign(n, Eigen::Vector3d::Zero());
  torque_.assign(n, Eigen::Vector3d::Zero());
  SafetyBuild();
  pool_ = std::make_unique<ThreadPool>(scenario_.threads);
  parallel_team_ = n >= kParallelTeamMin;
  SetWrenchSource(MakeAeroWrenchSource(scenario_));  // nullptr without an `aero:` section
  deferred_.resize(2 * n);  // per vehicle; a second set for the per-vehicle worlds' pass (Step)
  cage_owner_.assign(model_->ngeom, -1);
  for (int i = 0; i < n; ++i) {
    if (vehicles_[i].cage_geom >= 0) cage_owner_[vehicles_[i].cage_geom] = i;
  }
  // acos is decreasing: up.z above cos(crash tilt) by a margin means a tilt below it.
  cos_crash_tilt_ = std::cos(scenario_.crash_tilt_rad) + 1e-6;
  BuildWorlds();

  for (World& w : worlds_) mj_forward(w.m, w.d);
  if (!shared_world()) {
    for (int i = 0; i < n; ++i) {
      const VehicleBinding& ids = vehicles_[i].world_ids;
      worlds_[i].gate.emplace(worlds_[i].m, worlds_[i].d, ids.body_id, ids.qpos_adr, ids.qvel_adr);
    }
  }
  for (auto& v : vehicles_) {
    ReadTruth(v);
    v.mocap->Observe(0.0, v.truth);  // step 0's sample (later ones: AfterPhysics)
    v.start_z_m = v.truth.position_m.z();
    v.estimate = v.truth;
    v.setpoint.position_m = v.truth.position_m;
    v.setpoint.yaw_rad = RollPitchYaw(v.truth.attitude)[2];
  }
}

namespace {

// A vehicle's world without the geoms that only draw (named, contype and conaffinity 0: they
// never collide), whose poses mj_step would otherwise compute every step. Only when leaving them
// out changes no body's mass, inertia or frame, so the dynamics stay the same bit for bit;
// nullptr when there is nothing to leave out or it would change them.
MjModelPtr WithoutDrawnGeoms(const Scenario& one, const mjModel* full, const std::string& origin) {
  std::set<std::string> drawn;
  for (int g = 0; g < full->ngeom; ++g) {
    const char* name = mj_id2name(full, mjOBJ_GEOM, g);
    if (name && full->geom_contype[g] == 0 && full->geom_conaffinity[g] == 0) drawn.insert(name);
  }
  if (drawn.empty()) return nullptr;
  MjModelPtr lean = LoadModelFromString(ComposeScene(one, SceneUse::kVehicleWorld, drawn), origin);
  auto same = [](const mjtNum* a, const mjtNum* b, int n) { return std::memcmp(a, b, sizeof(mjtNum) * n) == 0; };
  const int nb = full->nbody;
  if (lean->nbody != nb || lean->nq != full->nq || lean->nv != full->nv || lean->nu != full->nu ||
      !same(lean->body_mass, full->body_mass, nb) || !same(lean->body_inertia, full->body_inertia, 3 * nb) ||
      !same(lean->body_ipos, full->body_ipos, 3 * nb) || !same(lean->body_iquat, full->body_iquat, 4 * nb) ||
      !same(lean->body_pos, full->body_pos, 3 * nb) || !same(lean->body_quat, full->body_quat, 4 * nb) ||
      !same(lean->dof_invweight0, full->dof_invweight0, full->nv) || lean->stat.meaninertia != full->stat.meaninertia) {
    return nullptr;
  }
  return lean;
}

}  // namespace

void Simulation::BuildWorlds() {
  const int n = static_cast<int>(vehicles_.size());
  if (shared_world()) {
    World& w = worlds_.emplace_back();
    w.m = model_.get();
    w.d = data_.get();
    for (int i = 0; i < n; ++i) {
      w.members.push_back(i);
      VehicleRuntime& v = vehicles_[i];
      v.world_model = w.m;
      v.world_data = w.d;  // world_ids: the composed scene's binding (Build)
    }
    return;
  }
  // Each vehicle's world: the world file and that vehicle alone (no target: it is a marker without
  // contacts). One is compiled per vehicle model file, with the first vehicle flying it, and
  // copied for the others, each placed where the composed scene places it (its free joint's qpos0
  // and its root body's pose); their dynamics depend on nothing else.
  worlds_.resize(n);
  view_maps_.resize(n);
  const mjModel* scene = model_.get();
  struct Template {
    MjModelPtr model;
    VehicleBinding ids;
  };
  std::map<std::string, Template> templates;  // by model file
  for (int i = 0; i < n; ++i) {
    const VehicleConfig& cfg = scenario_.vehicles[i];
    VehicleRuntime& v = vehicles_[i];
    auto it = templates.find(cfg.model_path);
    if (it == templates.end()) {
      Scenario one = scenario_;
      one.vehicles = {cfg};
      one.target.motion = TargetConfig::Motion::kNone;
      Template t;
      const std::string origin = scenario_.path + " (" + v.name + "'s world)";
      t.model = LoadModelFromString(ComposeScene(one, SceneUse::kVehicleWorld), origin);
      t.ids = VehicleBinding::FromModel(t.model.get(), v.name + "/", cfg.model_path);
      if (MjModelPtr lean = WithoutDrawnGeoms(one, t.model.get(), origin)) {
        t.model = std::move(lean);
        t.ids = VehicleBinding::FromModel(t.model.get(), v.name + "/", cfg.model_path);
      }
      // The world file's own bodies must not move: a movable object would be copied into every
      // vehicle's world.
      for (int dof = 0; dof < t.model->nv; ++dof) {
        if (t.model->body_rootid[t.model->dof_bodyid[dof]] != t.ids.body_id) {
          throw InputError(scenario_.physics_worlds_where, "per_vehicle needs a world whose bodies do not move, and " +
                           scenario_.world_path + " has degrees of freedom of its own; use physics_worlds: shared");
        }
      }
      it = templates.emplace(cfg.model_path, std::move(t)).first;
    }
    const Template& t = it->second;
    World& w = worlds_[i];
    w.own_model.reset(mj_copyModel(nullptr, t.model.get()));
    w.m = w.own_model.get();
    v.world_ids = t.ids;
    const int root_joint = scene->body_jntadr[v.body_id];
    mju_copy(w.m->qpos0 + v.world_ids.qpos_adr, scene->qpos0 + scene->jnt_qposadr[root_joint], 7);
    mju_copy(w.m->body_pos + 3 * v.world_ids.body_id, scene->body_pos + 3 * v.body_id, 3);
    mju_copy(w.m->body_quat + 4 * v.world_ids.body_id, scene->body_quat + 4 * v.body_id, 4);
    w.own_data.reset(mj_makeData(w.m));
    w.d = w.own_data.get();
    w.members = {i};
    v.world_model = w.m;
    v.world_data = w.d;
    // A vehicle's bodies, joints and actuators are contiguous, in its model file's order, in both
    // its world and the composed scene: an element's id there is its id here plus an offset.
    const int body_offset = v.body_id - t.ids.body_id;
    const int joint_offset = scene->body_jntadr[v.body_id] - w.m->body_jntadr[t.ids.body_id];
    const int actuator_offset = *std::min_element(std::begin(v.actuator_ids), std::end(v.actuator_ids)) -
                                *std::min_element(std::begin(t.ids.actuator_ids), std::end(t.ids.actuator_ids));
    // Index maps into the composed scene (every joint and actuator of the world is the vehicle's).
    ViewMap& map = view_maps_[i];
    for (int j = 0; j < w.m->njnt; ++j) {
      const int sj = j + joint_offset;
      const int nq = (j + 1 < w.m->njnt ? w.m->jnt_qposadr[j + 1] : w.m->nq) - w.m->jnt_qposadr[j];
      const int nv = (j + 1 < w.m->njnt ? w.m->jnt_dofadr[j + 1] : w.m->nv) - w.m->jnt_dofadr[j];
      for (int k = 0; k < nq; ++k) map.qpos.emplace_back(w.m->jnt_qposadr[j] + k, scene->jnt_qposadr[sj] + k);
      for (int k = 0; k < nv; ++k) map.qvel.emplace_back(w.m->jnt_dofadr[j] + k, scene->jnt_dofadr[sj] + k);
    }
    for (int a = 0; a < w.m->nu; ++a) {
      const int sa = a + actuator_offset;
      map.ctrl.emplace_back(a, sa);
      // MuJoCo 2.2.2: actuators with activation come last, actuator a's is act[a - (nu - na)].
      const int wa = a - (w.m->nu - w.m->na), scene_act = sa - (scene->nu - scene->na);
      if (wa >= 0 && scene_act >= 0) map.act.emplace_back(wa, scene_act);
    }
    for (int b = 1; b < w.m->nbody; ++b) {
      if (w.m->body_rootid[b] != v.world_ids.body_id) continue;
      map.body.emplace_back(b, b + body_offset);
    }
  }
  view_stale_ = true;
}

const mjData* Simulation::data() const {
  SyncView();
  return data_.get();
}

void Simulation::SyncView() const {
  if (shared_world() || !view_stale_) return;
  if (!data_) data_.reset(mj_makeData(model_.get()));
  // As the shared world's data reads after mj_step: the state is the new one, while positions,
  // frames and actuator forces are of the state the step started from (mj_step computes them,
  // then integrates). So the scene is computed from the saved start state (the current one before
  // the first step), and then given the new state.
  mjData* d = data_.get();
  auto copy = [](const std::vector<std::pair<int, int>>& map, const mjtNum* from, mjtNum* to) {
    for (const auto& [w, sc] : map) to[sc] = from[w];
  };
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t i = 0; i < vehicles_.size(); ++i) {
      const World& w = worlds_[i];
      const ViewMap& map = view_maps_[i];
      const bool start = pass == 0 && !w.saved_qpos.empty();
      copy(map.qpos, start ? w.saved_qpos.data() : w.d->qpos, d->qpos);
      copy(map.qvel, start ? w.saved_qvel.data() : w.d->qvel, d->qvel);
      copy(map.act, start ? w.saved_act.data() : w.d->act, d->act);
      if (pass == 1) continue;
      copy(map.qvel, w.d->qacc_warmstart, d->qacc_warmstart);
      copy(map.ctrl, w.d->ctrl, d->ctrl);
      for (const auto& [wb, sb] : map.body) mju_copy(d->xfrc_applied + 6 * sb, w.d->xfrc_applied + 6 * wb, 6);
    }
    if (pass == 1) break;
    if (target_mocap_id_ >= 0) {  // where the step put it: at its start time
      const Eigen::Vector3d tp = scenario_.target.PositionAt(std::max<long>(step_ - 1, 0) * dt_);
      for (int k = 0; k < 3; ++k) d->mocap_pos[3 * target_mocap_id_ + k] = tp[k];
    }
    mj_forward(model_.get(), d);
  }
  d->time = worlds_.empty() ? time_s() : worlds_[0].d->time;  // mj_step's sum of time steps
  view_stale_ = false;
}

Simulation::~Simulation() = default;

void Simulation::SetWrenchSource(std::unique_ptr<WrenchSource> src) {
  wrench_source_ = std::move(src);
  if (!wrench_source_) return;
  if (parallel_team_ && pool_->size() > 1) {
    ThreadPool* pool = pool_.get();
    wrench_source_->SetParallel([pool](int n, const std::function<void(int)>& f) { pool->ForEach(n, f); });
  } else {
    wrench_source_->SetParallel(nullptr);
  }
}

Eigen::Vector3d Simulation::target_position() const {
  return has_target() ? scenario_.target.PositionAt(time_s()) : Eigen::Vector3d::Zero();
}

Eigen::Vector3d Simulation::target_velocity() const {
  return has_target() ? scenario_.target.VelocityAt(time_s()) : Eigen::Vector3d::Zero();
}

void Simulation::ReadTruth(VehicleRuntime& v) {
  const mjtNum* q = v.world_data->qpos + v.world_ids.qpos_adr;
  const mjtNum* w = v.world_data->qvel + v.world_ids.qvel_adr;
  v.truth.position_m = Eigen::Vector3d(q[0], q[1], q[2]);
  v.truth.attitude = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized();
  // Free joint: linear velocity in the world frame, angular velocity in the body frame.
  v.truth.velocity_mps = Eigen::Vector3d(w[0], w[1], w[2]);
  v.truth.body_rate_radps = Eigen::Vector3d(w[3], w[4], w[5]);
}

Observation Simulation::MakeObservation(int i, bool with_inbox) {
  VehicleRuntime& v = vehicles_[i];
  Observation o;
  o.time_s = time_s();
  o.self_index = i;
  o.estimate = v.estimate;
  o.cruise_altitude_m = scenario_.cruise_altitude_m;
  o.tracked_setpoint = v.setpoint;
  if (has_target()) {
    const Eigen::Vector3d tp = target_position();
    const Eigen::Vector2d d = (tp - v.truth.position_m).head<2>();
    if (d.norm() <= scenario_.sensing_radius_m) o.target = TargetObservation{o.time_s, tp};
  }
  if (with_inbox) {
    o.inbox = comms_->Collect(i, o.time_s);
    if (event_sink_) {
      for (const auto& m : o.inbox) {
        Event(v.name, "packet_received", "from " + vehicles_[m.sender].name + " sent " + Fmt(m.sent_time_s));
      }
    }
  }
  return o;
}

void Simulation::Event(const std::string& vehicle, const std::string& event, const std::string& detail) {
  Event(vehicle, event, detail, time_s());
}

void Simulation::Event(const std::string& vehicle, const std::string& event, const std::string& detail, double t_s) {
  if (!event_sink_) return;
  if (deferring_) {
    deferred_[t_vehicle].push_back(EventRecord{t_s, vehicle, event, detail});
  } else {
    event_sink_(EventRecord{t_s, vehicle, event, detail});
  }
}

void Simulation::FlushEvents() {
  deferring_ = false;
  for (auto& held : deferred_) {
    for (const auto& e : held) event_sink_(e);
    held.clear();
  }
}

void Simulation::ForEachVehicle(const std::function<void(int)>& f, bool parallel) {
  const int n = static_cast<int>(vehicles_.size());
  if (!parallel || pool_->size() == 1) {
    for (int i = 0; i < n; ++i) f(i);  // events go out as they happen, in this same order
    return;
  }
  deferring_ = true;
  pool_->ForEach(n, [&f](int i) {
    t_vehicle = i;
    f(i);
  });
  FlushEvents();
}

void Simulation::TacticTick() {
  const int n = static_cast<int>(vehicles_.size());
  positions_.resize(n);
  flying_.resize(n);
  for (int i = 0; i < n; ++i) {
    positions_[i] = vehicles_[i].truth.position_m;
    flying_[i] = vehicles_[i].alive && !vehicles_[i].crashed;
  }
  // A packet sent now reaches the later vehicles of this same tick when the radio has no
  // latency; then the tactics run in vehicle order. Otherwise every inbox is known before any
  // tactic runs, and the tactics run in parallel: inboxes first, then the steps, then their
  // results in vehicle order, events held per vehicle (the same log as the serial loop).
  if (pool_->size() == 1 || !parallel_team_ || scenario_.comms.latency_s <= 1e-6) {
    for (int i = 0; i < n; ++i) {
      if (!flying_[i]) continue;
      Observation obs = MakeObservation(i, true);
      ApplyCommand(i, vehicles_[i].tactic->Step(obs));
    }
    return;
  }
  deferring_ = true;
  observations_.resize(n);
  commands_.resize(n);
  for (int i = 0; i < n; ++i) {
    t_vehicle = i;
    if (flying_[i]) observations_[i] = MakeObservation(i, true);
  }
  pool_->ForEach(n, [this](int i) {
    if (flying_[i]) commands_[i] = vehicles_[i].tactic->Step(observations_[i]);
  });
  for (int i = 0; i < n; ++i) {
    t_vehicle = i;
    if (flying_[i]) ApplyCommand(i, std::move(commands_[i]));
    commands_[i] = Command{};
    observations_[i] = Observation{};
  }
  FlushEvents();
}

void Simulation::ApplyCommand(int i, Command cmd) {
  const double t = time_s();
  VehicleRuntime& v = vehicles_[i];
  if (SetpointFinite(cmd.setpoint)) {
    v.setpoint = cmd.setpoint;
  } else {
    ++v.setpoint_rejections;
    Event(v.name, "setpoint_rejected", "non-finite tactic setpoint; holding the previous one");
  }
  if (cmd.diagnostics.size() == v.diagnostics.size()) v.diagnostics = cmd.diagnostics;
  if (!cmd.mode.empty() && cmd.mode != v.mode) {
    Event(v.name, "mode", v.mode + " -> " + cmd.mode);
    v.mode = cmd.mode;
  }
  v.report = cmd.report;
  if (cmd.report.mode_switch) metrics_->OnSwitch(i, t);
  if (cmd.mpc_solve_us >= 0.0 || cmd.mpc_failed) metrics_->OnMpcSolve(cmd.mpc_solve_us, cmd.mpc_failed);
  metrics_->OnMpcIterations(cmd.mpc_qp_iterations, cmd.mpc_sqp_iterations);
  if (cmd.mpc_failed) Event(v.name, "mpc_failed", "QP failed; previous input held");
  for (Message m : cmd.outgoing) {
    m.sender = i;
    m.sent_time_s = t;
    comms_->Broadcast(m, t, positions_, flying_);
    if (event_sink_) Event(v.name, "packet_sent", m.summary);
  }
}

void Simulation::LowLevelTick() {
  const double t = time_s();
  const double dt_ll = steps_per_low_level_ * dt_;
  const bool tactic_phase = t >= scenario_.takeoff_s - 1e-9;
  // Each vehicle: its estimate, setpoint, safety filter, PID and its own four motor inputs.
  ForEachVehicle([&](int i) {
    VehicleRuntime& v = vehicles_[i];
    v.estimate = v.mocap->Estimate(t, v.truth);
    double* ctrl = v.world_data->ctrl;
    const int* actuator = v.world_ids.actuator_ids;
    if (v.crashed || !v.alive) {
      for (int r = 0; r < 4; ++r) ctrl[actuator[r]] = 0.0;
      return;
    }
    if (!tactic_phase) {
      // Take-off: climb at the configured rate to the cruise altitude above the start point.
      const VehicleConfig& cfg = scenario_.vehicles[i];
      v.setpoint.position_m = Eigen::Vector3d(
          cfg.position_m.x(), cfg.position_m.y(),
          std::min(scenario_.cruise_altitude_m, v.start_z_m + scenario_.climb_rate_mps * t));
      v.setpoint.yaw_rad = cfg.yaw_rad;
      const bool climbing = v.setpoint.position_m.z() < scenario_.cruise_altitude_m;
      v.setpoint.velocity_ff_mps = Eigen::Vector3d(0, 0, climbing ? scenario_.climb_rate_mps : 0.0);
    } else if (v.tactic->HasInnerLoop()) {
      const PositionSetpoint sp = v.tactic->InnerStep(MakeObservation(i, false));
      if (SetpointFinite(sp)) {
        v.setpoint = sp;
      } else {
        ++v.setpoint_rejections;
      }
    }
    v.controller->Update(v.estimate, SafeSetpoint(i, tactic_phase), dt_ll);
    const auto& u = v.controller->output().u;
    for (int r = 0; r < 4; ++r) {
      const double c = v.motor_failed[r] || !std::isfinite(u[r]) ? 0.0 : u[r];
      ctrl[actuator[r]] = c;
    }
  }, parallel_team_);
  // Safety interventions are counted per vehicle in the parallel part; the team's total here.
  long interventions = 0;
  for (const auto& v : vehicles_) interventions += v.safety_interventions;
  if (interventions != safety_interventions_) {
    safety_interventions_ = interventions;
    metrics_->AddExtra("safety_interventions", static_cast<double>(interventions));
  }
  // Closest pair (vehicles still flying). sqrt is correctly rounded and increasing, so the
  // root of the smallest squared distance is the smallest distance, bit for bit.
  double closest_sq = std::numeric_limits<double>::infinity();
  for (size_t a = 0; a < vehicles_.size(); ++a) {
    if (vehicles_[a].crashed || !vehicles_[a].alive) continue;
    const Eigen::Vector3d pa = vehicles_[a].truth.position_m;
    for (size_t b = a + 1; b < vehicles_.size(); ++b) {
      if (vehicles_[b].crashed || !vehicles_[b].alive) continue;
      closest_sq = std::min(closest_sq, (pa - vehicles_[b].truth.position_m).squaredNorm());
    }
  }
  if (closest_sq < std::numeric_limits<double>::infinity()) metrics_->OnPairDistance(std::sqrt(closest_sq));
}

void Simulation::ApplyFaults() {
  const double t = time_s();
  for (auto& v : vehicles_) {
    while (!v.faults.empty() && v.faults.front().time_s <= t + 1e-9) {
      const FaultConfig f = v.faults.front();
      v.faults.erase(v.faults.begin());
      if (f.type == FaultType::kMotorOff) {
        v.motor_failed[f.motor] = true;
      } else {
        for (bool& m : v.motor_failed) m = true;
        if (f.type == FaultType::kRemove) TakeOutOfArena(v);
      }
      Event(v.name, "fault", FaultTypeName(f.type) + (f.motor >= 0 ? " motor " + std::to_string(f.motor) : ""));
    }
  }
}

// Taken out of the arena: motors off, no contacts any more (it must not lie on the floor as an
// obstacle under the others' path); it falls through the floor and is parked below it. The
// composed scene is told too, so it shows the same model either way.
void Simulation::TakeOutOfArena(VehicleRuntime& v) {
  v.alive = false;
  for (bool& m : v.motor_failed) m = true;
  auto no_contacts = [](mjModel* m, int root) {
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->body_rootid[m->geom_bodyid[g]] == root) {
        m->geom_contype[g] = 0;
        m->geom_conaffinity[g] = 0;
      }
    }
  };
  no_contacts(v.world_model, v.world_ids.body_id);
  if (v.world_model != model_.get()) no_contacts(model_.get(), v.body_id);
}

void Simulation::Crash(int i, const std::string& why) { Crash(i, why, time_s()); }

void Simulation::Crash(int i, const std::string& why, double t) {
  VehicleRuntime& v = vehicles_[i];
  if (v.crashed) return;
  v.crashed = true;
  v.crash_time_s = t;
  v.mode = "crashed";
  metrics_->OnCrash(i, t);
  Event(v.name, "crash", why, t);
}

void Simulation::SaveStepState(World& w) {
  const mjModel* m = w.m;
  const mjData* d = w.d;
  auto save = [](std::vector<mjtNum>& to, const mjtNum* from, int n) { to.assign(from, from + n); };
  save(w.saved_qpos, d->qpos, m->nq);
  save(w.saved_qvel, d->qvel, m->nv);
  save(w.saved_act, d->act, m->na);
  save(w.saved_warmstart, d->qacc_warmstart, m->nv);
  save(w.saved_ctrl, d->ctrl, m->nu);
  save(w.saved_xfrc, d->xfrc_applied, 6 * m->nbody);
  save(w.saved_qfrc, d->qfrc_applied, m->nv);
  save(w.saved_mocap_pos, d->mocap_pos, 3 * m->nmocap);
  save(w.saved_mocap_quat, d->mocap_quat, 4 * m->nmocap);
  w.saved_time = d->time;
}

void Simulation::StepWorld(World& w) {
  if (w.gate) w.gate->Apply(w.m, w.d);
  SaveStepState(w);
  mj_step(w.m, w.d);
  // Each redo takes at least one more vehicle out (or all of them).
  for (size_t redo = 0; redo <= w.members.size() && RecoverFromMujocoReset(w); ++redo) mj_step(w.m, w.d);
}

bool Simulation::RecoverFromMujocoReset(World& w) {
  const mjModel* m = w.m;
  mjData* d = w.d;
  const int kinds[] = {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC};
  int kind = -1;
  for (int w : kinds) {
    if (kind < 0 && d->warning[w].number > 0) kind = w;
  }
  if (kind < 0) return false;
  // mj_resetData zeroed the counters before counting this one: clear it, so the next is seen.
  const int info = d->warning[kind].lastinfo;
  for (int w : kinds) d->warning[w].number = 0;
  // The body the bad number belongs to: a qpos address (BADQPOS) or a dof (BADQVEL, BADQACC).
  int body = -1;
  if (kind == mjWARN_BADQPOS) {
    for (int j = 0; j < m->njnt; ++j) {
      if (m->jnt_qposadr[j] <= info) body = m->jnt_bodyid[j];
    }
  } else if (info >= 0 && info < m->nv) {
    body = m->dof_bodyid[info];
  }
  auto restore = [](const std::vector<mjtNum>& from, mjtNum* to) { std::copy(from.begin(), from.end(), to); };
  restore(w.saved_qpos, d->qpos);
  restore(w.saved_qvel, d->qvel);
  restore(w.saved_act, d->act);
  restore(w.saved_warmstart, d->qacc_warmstart);
  restore(w.saved_ctrl, d->ctrl);
  restore(w.saved_xfrc, d->xfrc_applied);
  restore(w.saved_qfrc, d->qfrc_applied);
  restore(w.saved_mocap_pos, d->mocap_pos);
  restore(w.saved_mocap_quat, d->mocap_quat);
  d->time = w.saved_time;
  // Out go the vehicle the number belongs to and any other whose state is already bad; if none
  // can be named, every vehicle (the world itself went bad).
  auto bad = [](const mjtNum* x, int n) {
    for (int k = 0; k < n; ++k) {
      if (!(std::abs(x[k]) <= mjMAXVAL)) return true;
    }
    return false;
  };
  std::vector<int> out;
  for (int i : w.members) {
    const VehicleRuntime& v = vehicles_[i];
    if (!v.alive && v.crashed) continue;  // already out
    if ((body >= 0 && m->body_rootid[body] == v.world_ids.body_id) || bad(d->qpos + v.world_ids.qpos_adr, 7) ||
        bad(d->qvel + v.world_ids.qvel_adr, 6)) {
      out.push_back(i);
    }
  }
  if (out.empty()) {
    for (int i : w.members) {
      if (vehicles_[i].alive || !vehicles_[i].crashed) out.push_back(i);
    }
  }
  for (int i : out) {
    VehicleRuntime& v = vehicles_[i];
    TakeOutOfArena(v);
    Crash(i, "non-finite state");
    // Parked at rest under the floor below its last finite horizontal position, motors off and
    // no external wrench; its subtree's dofs come to rest too.
    mjtNum* q = d->qpos + v.world_ids.qpos_adr;
    for (int k = 0; k < 2; ++k) q[k] = std::abs(q[k]) <= 1e6 ? q[k] : 0.0;
    q[2] = -kRemovedParkDepthM;
    q[3] = 1.0;
    q[4] = q[5] = q[6] = 0.0;
    for (int dof = 0; dof < m->nv; ++dof) {
      if (m->body_rootid[m->dof_bodyid[dof]] != v.world_ids.body_id) continue;
      d->qvel[dof] = d->qacc_warmstart[dof] = d->qfrc_applied[dof] = 0.0;
    }
    for (int b = 0; b < m->nbody; ++b) {
      if (m->body_rootid[b] == v.world_ids.body_id) mju_zero(d->xfrc_applied + 6 * b, 6);
    }
    for (int r = 0; r < 4; ++r) d->ctrl[v.world_ids.actuator_ids[r]] = 0.0;
  }
  return true;
}

void Simulation::AfterPhysics(int i, double t) {
  VehicleRuntime& v = vehicles_[i];
  // A removed vehicle that has fallen kRemovedParkDepth under the floor stays there, at rest.
  mjData* d = v.world_data;
  if (!v.alive && d->qpos[v.world_ids.qpos_adr + 2] <= -kRemovedParkDepthM) {
    d->qpos[v.world_ids.qpos_adr + 2] = -kRemovedParkDepthM;
    for (int k = 0; k < 6; ++k) d->qvel[v.world_ids.qvel_adr + k] = 0.0;
  }
  ReadTruth(v);
  v.mocap->Observe(t, v.truth);  // the next step's sample, at its start time t
  if (v.crashed) return;
  const double z = v.truth.position_m.z();
  if (z > scenario_.min_airborne_z_m) v.airborne = true;
  const Eigen::Vector3d up = v.truth.attitude * Eigen::Vector3d::UnitZ();
  // acos only when the tilt may exceed the bound (NaN fails the first test and is evaluated).
  const double tilt = up.z() >= cos_crash_tilt_ ? 0.0 : std::acos(std::clamp(up.z(), -1.0, 1.0));
  if (tilt > scenario_.crash_tilt_rad) {
    Crash(i, "tilt " + Fmt(tilt) + " rad", t);
  } else if (v.airborne && z < 0.5 * scenario_.min_airborne_z_m) {
    Crash(i, "hit the floor at z " + Fmt(z) + " m", t);
  } else if (!v.truth.position_m.allFinite()) {
    Crash(i, "non-finite state", t);
  }
}

void Simulation::CheckContacts() {
  for (int c = 0; c < data_->ncon; ++c) {
    const int a = cage_owner_[data_->contact[c].geom1], b = cage_owner_[data_->contact[c].geom2];
    if (a >= 0 && b >= 0) {
      Crash(a, "collision with " + vehicles_[b].name);
      Crash(b, "collision with " + vehicles_[a].name);
    }
  }
}

// MuJoCo's own test for two cages in one world: they may collide (contype of one and conaffinity
// of the other share a bit), and their centres, as placed by this step's kinematics
// (geom_xpos, before integration), are no farther apart than the radii plus the larger margin
// (MuJoCo 2.2.2 mj_collideGeoms and the sphere-sphere test of engine_collision_primitive.c). A
// cage that is not a sphere counts as its bounding sphere (geom_rbound).
void Simulation::CheckCageOverlaps() {
  // The cages, and a sweep along x: two cages may touch only if their x intervals, widened by
  // radius plus margin, overlap. The candidates then take MuJoCo's test in pair order.
  cages_.clear();
  for (int i = 0; i < static_cast<int>(vehicles_.size()); ++i) {
    const VehicleRuntime& v = vehicles_[i];
    const int g = v.world_ids.cage_geom;
    if (g < 0) continue;
    const mjModel* m = v.world_model;
    const mjtNum* p = v.world_data->geom_xpos + 3 * g;
    const mjtNum r = m->geom_type[g] == mjGEOM_SPHERE ? m->geom_size[3 * g] : m->geom_rbound[g];
    const mjtNum half = (r + m->geom_margin[g]) * (1.0 + 1e-9) + 1e-12;
    cages_.push_back({p, r, m->geom_margin[g], p[0] - half, p[0] + half, m->geom_contype[g], m->geom_conaffinity[g], i});
  }
  std::sort(cages_.begin(), cages_.end(), [](const Cage& a, const Cage& b) { return a.lo < b.lo || (a.lo == b.lo && a.vehicle < b.vehicle); });
  cage_pairs_.clear();
  for (size_t s = 0; s < cages_.size(); ++s) {
    const Cage& a = cages_[s];
    for (size_t t = s + 1; t < cages_.size() && cages_[t].lo <= a.hi; ++t) {
      const Cage& b = cages_[t];
      if (!(a.contype & b.conaffinity) && !(b.contype & a.conaffinity)) continue;
      const mjtNum reach = std::max(a.margin, b.margin) + a.r + b.r;
      // Far apart beyond doubt without the square root; else MuJoCo's own test.
      const mjtNum dx = a.pos[0] - b.pos[0], dy = a.pos[1] - b.pos[1], dz = a.pos[2] - b.pos[2];
      if (dx * dx + dy * dy + dz * dz > 1.000001 * reach * reach) continue;
      if (mju_dist3(a.pos, b.pos) > reach) continue;
      cage_pairs_.emplace_back(std::min(a.vehicle, b.vehicle), std::max(a.vehicle, b.vehicle));
    }
  }
  std::sort(cage_pairs_.begin(), cage_pairs_.end());
  for (const auto& [a, b] : cage_pairs_) {
    Crash(a, "collision with " + vehicles_[b].name);
    Crash(b, "collision with " + vehicles_[a].name);
  }
}

std::vector<LogColumn> Simulation::LogColumns() const {
  std::vector<LogColumn> c{{"t_s"}};
  for (const auto& v : vehicles_) {
    for (const char* k : {"x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps", "roll_rad", "pitch_rad",
                          "yaw_rad", "xd_m", "yd_m", "zd_m", "yawd_rad", "motor0", "motor1", "motor2", "motor3"}) {
      c.push_back({v.name + "." + k});
    }
    c.push_back({v.name + ".mode", true});
    c.push_back({v.name + ".crashed"});
    for (const char* k : kReportColumns) c.push_back({v.name + "." + k});
    for (const auto& d : v.diag_names) c.push_back({v.name + "." + d});
  }
  if (has_target()) {
    for (const char* k : {"x_m", "y_m", "z_m"}) c.push_back({std::string("target.") + k});
  }
  // The safety layer's setpoint change (flown - tactic's), zero when it does not act.
  for (const auto& v : vehicles_) {
    for (const char* k : {"safety_dx_m", "safety_dy_m"}) c.push_back({v.name + "." + k});
  }
  return c;
}

std::vector<GradedVehicle> Simulation::GradedVehicles() const {
  std::vector<GradedVehicle> graded;
  for (const auto& v : vehicles_) {
    graded.push_back({v.truth.position_m, v.truth.velocity_mps, v.report, v.crashed || !v.alive});
  }
  return graded;
}

TargetTruth Simulation::TrueTarget() const {
  return {has_target(), target_position(), target_velocity()};
}

void Simulation::LogTick() {
  metrics_->OnTick(time_s(), GradedVehicles(), TrueTarget());
  if (sinks_.empty()) return;
  if (!header_written_) {
    const auto cols = LogColumns();
    for (auto* s : sinks_) s->Header(cols);
    header_written_ = true;
  }
  std::vector<double> row{time_s()};
  std::vector<std::string> texts;
  for (const auto& v : vehicles_) {
    const Eigen::Vector3d rpy = RollPitchYaw(v.truth.attitude);
    for (int k = 0; k < 3; ++k) row.push_back(v.truth.position_m[k]);
    for (int k = 0; k < 3; ++k) row.push_back(v.truth.velocity_mps[k]);
    for (int k = 0; k < 3; ++k) row.push_back(rpy[k]);
    for (int k = 0; k < 3; ++k) row.push_back(v.setpoint.position_m[k]);
    row.push_back(v.setpoint.yaw_rad);
    for (int r = 0; r < 4; ++r) row.push_back(v.world_data->ctrl[v.world_ids.actuator_ids[r]]);
    texts.push_back(v.mode);
    row.push_back(v.crashed ? 1.0 : 0.0);
    // kReportColumns (src/tactic/report.h), in its order.
    const auto& circle = v.report.circle;
    const bool on_circle = circle && circle->encircling;
    row.push_back(on_circle ? circle->radius_m : kNaN);
    row.push_back(on_circle ? circle->omega_radps : kNaN);
    row.push_back(v.report.slot ? v.report.slot->offset_m.x() : kNaN);
    row.push_back(v.report.slot ? v.report.slot->offset_m.y() : kNaN);
    row.push_back(v.report.reference_speed_mps);
    for (double d : v.diagnostics) row.push_back(d);
  }
  if (has_target()) {
    const Eigen::Vector3d tp = target_position();
    for (int k = 0; k < 3; ++k) row.push_back(tp[k]);
  }
  for (const auto& v : vehicles_) {
    for (int k = 0; k < 2; ++k) row.push_back(v.flown_setpoint.position_m[k] - v.setpoint.position_m[k]);
  }
  for (auto* s : sinks_) s->Row(row, texts);
}

void Simulation::Step() {
  const double t = time_s();
  if (target_mocap_id_ >= 0 && shared_world()) {  // per-vehicle worlds: SyncView places it
    const Eigen::Vector3d tp = target_position();
    for (int k = 0; k < 3; ++k) data_->mocap_pos[3 * target_mocap_id_ + k] = tp[k];
  }
  ApplyFaults();
  // The motion-capture samples of this step were taken at the end of the last one (AfterPhysics;
  // the first in Build): the same truth at the same time, one pass over the vehicles fewer.
  if (step_ % steps_per_log_ == 0) LogTick();
  if (step_ % steps_per_tactic_ == 0 && t >= scenario_.takeoff_s - 1e-9) TacticTick();
  if (step_ % steps_per_low_level_ == 0) LowLevelTick();
  if (step_ % steps_per_low_level_ == 0) SafetyTick();

  for (World& w : worlds_) mju_zero(w.d->xfrc_applied, 6 * w.m->nbody);
  if (wrench_source_) {
    for (size_t i = 0; i < vehicles_.size(); ++i) {
      force_[i].setZero();
      torque_[i].setZero();
    }
    wrench_source_->Apply(t, dt_, vehicles_, &force_, &torque_);
    for (size_t i = 0; i < vehicles_.size(); ++i) {
      if (!force_[i].allFinite() || !torque_[i].allFinite()) continue;  // never inject NaN
      const VehicleRuntime& v = vehicles_[i];
      if (!v.alive) continue;  // out of the arena: at rest under the floor
      mjtNum* x = v.world_data->xfrc_applied + 6 * v.world_ids.body_id;
      for (int k = 0; k < 3; ++k) {
        x[k] = force_[i][k];
        x[3 + k] = torque_[i][k];
      }
    }
  }
  const double t_next = (step_ + 1) * dt_;
  if (shared_world()) {
    StepWorld(worlds_[0]);
    ForEachVehicle([this, t_next](int i) { AfterPhysics(i, t_next); }, parallel_team_);
  } else {
    // Each vehicle's step and what follows it in one pass. Events are held, and those of the
    // steps (at t) go out before those after them (at t + dt), in vehicle order each, as from
    // the shared world's two passes.
    const int n = static_cast<int>(vehicles_.size());
    deferring_ = static_cast<bool>(event_sink_);
    auto step_vehicle = [this, n, t_next](int i) {
      t_vehicle = i;
      StepWorld(worlds_[i]);
      t_vehicle = n + i;
      AfterPhysics(i, t_next);
    };
    if (parallel_team_ && pool_->size() > 1) {
      pool_->ForEach(n, step_vehicle);
    } else {
      for (int i = 0; i < n; ++i) step_vehicle(i);
    }
    if (deferring_) FlushEvents();
    view_stale_ = true;
  }
  ++step_;
  if (shared_world()) {
    CheckContacts();
  } else {
    CheckCageOverlaps();
  }
  for (const auto& o : observers_) o(*this);
}

void Simulation::Run(double until_s) {
  const double end = until_s > 0.0 ? std::min(until_s, scenario_.duration_s) : scenario_.duration_s;
  const long last = std::lround(end / dt_);
  const long per_second = std::lround(1.0 / dt_);
  while (step_ < last) {
    if (stop_flag_ && stop_flag_->load(std::memory_order_relaxed) != 0) {
      stopped_early_ = true;
      if (step_ % steps_per_log_ != 0) LogTick();  // a last row at the time it stopped
      break;
    }
    Step();
    if (progress_ && step_ % per_second == 0) progress_(time_s(), scenario_.duration_s);
  }
  if (step_ % steps_per_log_ == 0) LogTick();  // final row at the end time
}

}  // namespace tacsim
