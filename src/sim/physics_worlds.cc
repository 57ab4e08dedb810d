#include "src/sim/physics_worlds.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <set>

#include "src/common/error.h"

namespace tacsim {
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

PhysicsWorlds::PhysicsWorlds(const Scenario& scenario, const std::string& scene_xml) : scenario_(scenario) {
  // Per-vehicle worlds step elsewhere: their composed scene is only drawn (no contacts, no room
  // for them), and its data is made on first use (SyncView).
  if (shared()) {
    scene_model_ = LoadModelFromString(scene_xml, scenario_.path + " (composed scene)");
    scene_data_.reset(mj_makeData(scene_model_.get()));
  } else {
    scene_model_ = LoadModelFromString(ComposeScene(scenario_, SceneUse::kView), scenario_.path + " (composed scene)");
  }
  if (scenario_.target.motion != TargetConfig::Motion::kNone) {
    const int b = mj_name2id(scene_model_.get(), mjOBJ_BODY, "target");
    target_mocap_id_ = b >= 0 ? scene_model_->body_mocapid[b] : -1;
    target_m_ = scenario_.target.PositionAt(0.0);
  }
}

void PhysicsWorlds::Build(const std::vector<VehicleBinding>& scene_ids) {
  const int n = static_cast<int>(scene_ids.size());
  removed_.assign(n, 0);
  scene_body_.resize(n);
  for (int i = 0; i < n; ++i) scene_body_[i] = scene_ids[i].body_id;
  cage_owner_.assign(scene_model_->ngeom, -1);
  for (int i = 0; i < n; ++i) {
    if (scene_ids[i].cage_geom >= 0) cage_owner_[scene_ids[i].cage_geom] = i;
  }
  if (shared()) {
    World& w = worlds_.emplace_back();
    w.m = scene_model_.get();
    w.d = scene_data_.get();
    for (int i = 0; i < n; ++i) w.members.push_back(i);
    world_of_.assign(n, 0);
    ids_ = scene_ids;
  } else {
    BuildVehicleWorlds(scene_ids);
  }
  for (World& w : worlds_) mj_forward(w.m, w.d);
  if (!shared()) {
    for (int i = 0; i < n; ++i) worlds_[i].gate.emplace(worlds_[i].m, worlds_[i].d, ids_[i].body_id, ids_[i].qpos_adr, ids_[i].qvel_adr);
  }
}

void PhysicsWorlds::BuildVehicleWorlds(const std::vector<VehicleBinding>& scene_ids) {
  // Each vehicle's world: the world file and that vehicle alone (no target: it is a marker without
  // contacts). One is compiled per vehicle model file, with the first vehicle flying it, and
  // copied for the others, each placed where the composed scene places it (its free joint's qpos0
  // and its root body's pose); their dynamics depend on nothing else.
  const int n = static_cast<int>(scene_ids.size());
  worlds_.resize(n);
  view_maps_.resize(n);
  ids_.resize(n);
  world_of_.resize(n);
  const mjModel* scene = scene_model_.get();
  struct Template {
    MjModelPtr model;
    VehicleBinding ids;
  };
  std::map<std::string, Template> templates;  // by model file
  for (int i = 0; i < n; ++i) {
    const VehicleConfig& cfg = scenario_.vehicles[i];
    const VehicleBinding& sv = scene_ids[i];
    auto it = templates.find(cfg.model_path);
    if (it == templates.end()) {
      Scenario one = scenario_;
      one.vehicles = {cfg};
      one.target.motion = TargetConfig::Motion::kNone;
      Template t;
      const std::string origin = scenario_.path + " (" + cfg.name + "'s world)";
      t.model = LoadModelFromString(ComposeScene(one, SceneUse::kVehicleWorld), origin);
      t.ids = VehicleBinding::FromModel(t.model.get(), cfg.name + "/", cfg.model_path);
      if (MjModelPtr lean = WithoutDrawnGeoms(one, t.model.get(), origin)) {
        t.model = std::move(lean);
        t.ids = VehicleBinding::FromModel(t.model.get(), cfg.name + "/", cfg.model_path);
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
    ids_[i] = t.ids;
    const VehicleBinding& wv = ids_[i];
    const int root_joint = scene->body_jntadr[sv.body_id];
    mju_copy(w.m->qpos0 + wv.qpos_adr, scene->qpos0 + scene->jnt_qposadr[root_joint], 7);
    mju_copy(w.m->body_pos + 3 * wv.body_id, scene->body_pos + 3 * sv.body_id, 3);
    mju_copy(w.m->body_quat + 4 * wv.body_id, scene->body_quat + 4 * sv.body_id, 4);
    w.own_data.reset(mj_makeData(w.m));
    w.d = w.own_data.get();
    w.members = {i};
    world_of_[i] = i;
    // A vehicle's bodies, joints and actuators are contiguous, in its model file's order, in both
    // its world and the composed scene: an element's id there is its id here plus an offset.
    const int body_offset = sv.body_id - t.ids.body_id;
    const int joint_offset = scene->body_jntadr[sv.body_id] - w.m->body_jntadr[t.ids.body_id];
    const int actuator_offset = *std::min_element(std::begin(sv.actuator_ids), std::end(sv.actuator_ids)) -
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
      if (w.m->body_rootid[b] != wv.body_id) continue;
      map.body.emplace_back(b, b + body_offset);
    }
  }
  view_stale_ = true;
}

const mjData* PhysicsWorlds::scene_data() const {
  SyncView();
  return scene_data_.get();
}

void PhysicsWorlds::SyncView() const {
  if (shared() || !view_stale_) return;
  if (!scene_data_) scene_data_.reset(mj_makeData(scene_model_.get()));
  // As the shared world's data reads after mj_step: the state is the new one, while positions,
  // frames and actuator forces are of the state the step started from (mj_step computes them,
  // then integrates). So the scene is computed from the saved start state (the current one before
  // the first step), and then given the new state.
  mjData* d = scene_data_.get();
  auto copy = [](const std::vector<std::pair<int, int>>& map, const mjtNum* from, mjtNum* to) {
    for (const auto& [w, sc] : map) to[sc] = from[w];
  };
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t i = 0; i < worlds_.size(); ++i) {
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
      for (int k = 0; k < 3; ++k) d->mocap_pos[3 * target_mocap_id_ + k] = target_m_[k];
    }
    mj_forward(scene_model_.get(), d);
  }
  d->time = worlds_.empty() ? steps_ * timestep() : worlds_[0].d->time;  // mj_step's sum of time steps
  view_stale_ = false;
}

void PhysicsWorlds::ReadTruth(int i, RigidBodyState* s) const {
  const mjData* d = data(i);
  const mjtNum* q = d->qpos + ids_[i].qpos_adr;
  const mjtNum* w = d->qvel + ids_[i].qvel_adr;
  s->position_m = Eigen::Vector3d(q[0], q[1], q[2]);
  s->attitude = Eigen::Quaterniond(q[3], q[4], q[5], q[6]).normalized();
  // Free joint: linear velocity in the world frame, angular velocity in the body frame.
  s->velocity_mps = Eigen::Vector3d(w[0], w[1], w[2]);
  s->body_rate_radps = Eigen::Vector3d(w[3], w[4], w[5]);
}

void PhysicsWorlds::ClearWrenches() {
  for (World& w : worlds_) mju_zero(w.d->xfrc_applied, 6 * w.m->nbody);
}

void PhysicsWorlds::SetWrench(int i, const Eigen::Vector3d& force_n, const Eigen::Vector3d& torque_nm) {
  if (removed_[i]) return;
  mjtNum* x = data(i)->xfrc_applied + 6 * ids_[i].body_id;
  for (int k = 0; k < 3; ++k) {
    x[k] = force_n[k];
    x[3 + k] = torque_nm[k];
  }
}

void PhysicsWorlds::PlaceTarget(const Eigen::Vector3d& p) {
  if (target_mocap_id_ < 0) return;
  if (shared()) {
    for (int k = 0; k < 3; ++k) scene_data_->mocap_pos[3 * target_mocap_id_ + k] = p[k];
  } else {
    target_m_ = p;  // SyncView places it
  }
}

void PhysicsWorlds::Remove(int i) {
  removed_[i] = 1;
  auto no_contacts = [](mjModel* m, int root) {
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->body_rootid[m->geom_bodyid[g]] == root) {
        m->geom_contype[g] = 0;
        m->geom_conaffinity[g] = 0;
      }
    }
  };
  no_contacts(model(i), ids_[i].body_id);
  if (model(i) != scene_model_.get()) no_contacts(scene_model_.get(), scene_body_[i]);
}

void PhysicsWorlds::SaveStepState(World& w) {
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

void PhysicsWorlds::StepWorld(int wi, const StepHooks& hooks) {
  World& w = worlds_[wi];
  if (w.gate) w.gate->Apply(w.m, w.d);
  SaveStepState(w);
  mj_step(w.m, w.d);
  // Each redo takes at least one more vehicle out (or all of them).
  for (size_t redo = 0; redo <= w.members.size() && RecoverFromMujocoReset(wi, hooks); ++redo) mj_step(w.m, w.d);
}

bool PhysicsWorlds::RecoverFromMujocoReset(int wi, const StepHooks& hooks) {
  World& w = worlds_[wi];
  const mjModel* m = w.m;
  mjData* d = w.d;
  const int kinds[] = {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC};
  int kind = -1;
  for (int k : kinds) {
    if (kind < 0 && d->warning[k].number > 0) kind = k;
  }
  if (kind < 0) return false;
  // mj_resetData zeroed the counters before counting this one: clear it, so the next is seen.
  const int info = d->warning[kind].lastinfo;
  for (int k : kinds) d->warning[k].number = 0;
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
    if (hooks.is_out(i)) continue;  // already out
    const VehicleBinding& ids = ids_[i];
    if ((body >= 0 && m->body_rootid[body] == ids.body_id) || bad(d->qpos + ids.qpos_adr, 7) ||
        bad(d->qvel + ids.qvel_adr, 6)) {
      out.push_back(i);
    }
  }
  if (out.empty()) {
    for (int i : w.members) {
      if (!hooks.is_out(i)) out.push_back(i);
    }
  }
  for (int i : out) {
    Remove(i);
    hooks.on_reset(i, wi);
    // Parked at rest under the floor below its last finite horizontal position, motors off and
    // no external wrench; its subtree's dofs come to rest too.
    const VehicleBinding& ids = ids_[i];
    mjtNum* q = d->qpos + ids.qpos_adr;
    for (int k = 0; k < 2; ++k) q[k] = std::abs(q[k]) <= 1e6 ? q[k] : 0.0;
    q[2] = -kParkDepthM;
    q[3] = 1.0;
    q[4] = q[5] = q[6] = 0.0;
    for (int dof = 0; dof < m->nv; ++dof) {
      if (m->body_rootid[m->dof_bodyid[dof]] != ids.body_id) continue;
      d->qvel[dof] = d->qacc_warmstart[dof] = d->qfrc_applied[dof] = 0.0;
    }
    for (int b = 0; b < m->nbody; ++b) {
      if (m->body_rootid[b] == ids.body_id) mju_zero(d->xfrc_applied + 6 * b, 6);
    }
    for (int a : ids.actuator_ids) d->ctrl[a] = 0.0;
  }
  return true;
}

void PhysicsWorlds::Park(int i) {
  if (!removed_[i]) return;
  mjData* d = data(i);
  const VehicleBinding& ids = ids_[i];
  if (d->qpos[ids.qpos_adr + 2] <= -kParkDepthM) {
    d->qpos[ids.qpos_adr + 2] = -kParkDepthM;
    for (int k = 0; k < 6; ++k) d->qvel[ids.qvel_adr + k] = 0.0;
  }
}

void PhysicsWorlds::Step(const StepHooks& hooks, ThreadPool* pool) {
  const int n = size();
  auto for_each = [pool, n](const std::function<void(int)>& f) {
    if (pool) {
      pool->ForEach(n, f);
    } else {
      for (int i = 0; i < n; ++i) f(i);
    }
  };
  if (shared()) {
    StepWorld(0, hooks);
    for_each([this, &hooks](int i) {
      Park(i);
      hooks.after(i);
    });
  } else {
    // Each vehicle's step and what follows it in one pass.
    for_each([this, &hooks](int i) {
      StepWorld(i, hooks);
      Park(i);
      hooks.after(i);
    });
    view_stale_ = true;
  }
  ++steps_;
}

const std::vector<std::pair<int, int>>& PhysicsWorlds::Collisions() {
  collisions_.clear();
  if (shared()) {
    const mjData* d = scene_data_.get();
    for (int c = 0; c < d->ncon; ++c) {
      const int a = cage_owner_[d->contact[c].geom1], b = cage_owner_[d->contact[c].geom2];
      if (a >= 0 && b >= 0) collisions_.emplace_back(a, b);
    }
  } else {
    CheckCageOverlaps();
  }
  return collisions_;
}

// MuJoCo's own test for two cages in one world: they may collide (contype of one and conaffinity
// of the other share a bit), and their centres, as placed by this step's kinematics
// (geom_xpos, before integration), are no farther apart than the radii plus the larger margin
// (MuJoCo 2.2.2 mj_collideGeoms and the sphere-sphere test of engine_collision_primitive.c). A
// cage that is not a sphere counts as its bounding sphere (geom_rbound).
void PhysicsWorlds::CheckCageOverlaps() {
  // The cages, and a sweep along x: two cages may touch only if their x intervals, widened by
  // radius plus margin, overlap. The candidates then take MuJoCo's test in pair order.
  cages_.clear();
  for (int i = 0; i < size(); ++i) {
    const int g = ids_[i].cage_geom;
    if (g < 0) continue;
    const mjModel* m = model(i);
    const mjtNum* p = data(i)->geom_xpos + 3 * g;
    const mjtNum r = m->geom_type[g] == mjGEOM_SPHERE ? m->geom_size[3 * g] : m->geom_rbound[g];
    const mjtNum half = (r + m->geom_margin[g]) * (1.0 + 1e-9) + 1e-12;
    cages_.push_back({p, r, m->geom_margin[g], p[0] - half, p[0] + half, m->geom_contype[g], m->geom_conaffinity[g], i});
  }
  std::sort(cages_.begin(), cages_.end(), [](const Cage& a, const Cage& b) { return a.lo < b.lo || (a.lo == b.lo && a.vehicle < b.vehicle); });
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
      collisions_.emplace_back(std::min(a.vehicle, b.vehicle), std::max(a.vehicle, b.vehicle));
    }
  }
  std::sort(collisions_.begin(), collisions_.end());
}

}  // namespace tacsim
