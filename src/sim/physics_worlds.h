// Where the team's physics runs (the scenario's physics_worlds), behind one interface: every
// vehicle in a MuJoCo world of its own (per_vehicle, the default), or the whole team in the
// composed scene (shared). It owns the MuJoCo models and data, the composed scene that renderers
// and observers see, the contact gates, the saved step state and the recovery from MuJoCo's
// resets, and the cage-to-cage collision test. The runner reads and writes vehicles by index
// (truth, motor inputs, external wrench) and never asks which strategy runs.
//
// Per-vehicle worlds: the world file and one vehicle, compiled once per vehicle model file and
// copied for the others, placed where the composed scene places them. The composed scene is then
// only drawn: its data is made on first use and brought up to date from the worlds when asked for
// (scene_data()), as the shared world's data reads after mj_step. Airborne, both strategies give
// the same states bit for bit (ARCHITECTURE.md, Physics worlds).
#ifndef TACSIM_SRC_SIM_PHYSICS_WORLDS_H_
#define TACSIM_SRC_SIM_PHYSICS_WORLDS_H_

#include <mujoco/mujoco.h>

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "src/io/scenario.h"
#include "src/sim/compose.h"
#include "src/sim/contact_gate.h"
#include "src/sim/thread_pool.h"
#include "src/vehicle/binding.h"
#include "src/vehicle/state.h"

namespace tacsim {

class PhysicsWorlds {
 public:
  // What the worlds ask of the runner while they step.
  struct StepHooks {
    // Vehicle i is out of the arena for good (removed and crashed): a reset recovery leaves it.
    std::function<bool(int i)> is_out;
    // A MuJoCo reset in world w was recovered from by taking vehicle i out of the arena (no
    // contacts, parked at rest under the floor, motors and external wrench zero; Remove(i)
    // included). Called on the thread that steps world w, before the step is redone.
    std::function<void(int i, int w)> on_reset;
    // Vehicle i after the step (its truth can be read). Per-vehicle worlds: right after its own
    // world's step, in the same pass; shared: after the step, once per vehicle.
    std::function<void(int i)> after;
  };

  // Loads the composed scene `scene_xml` (ComposeScene(scenario)); with per-vehicle worlds its
  // drawing-only version instead. `scenario` must outlive this object.
  PhysicsWorlds(const Scenario& scenario, const std::string& scene_xml);
  PhysicsWorlds(const PhysicsWorlds&) = delete;
  PhysicsWorlds& operator=(const PhysicsWorlds&) = delete;

  // Makes the worlds for the scenario's vehicles, whose bindings in the composed scene (in
  // scenario order) are `scene_ids`, and computes their initial kinematics (mj_forward). Throws
  // InputError if per-vehicle worlds are asked for and the world file has moving bodies.
  void Build(const std::vector<VehicleBinding>& scene_ids);

  bool shared() const { return scenario_.physics_worlds == Scenario::PhysicsWorlds::kShared; }
  int size() const { return static_cast<int>(ids_.size()); }
  // The composed scene (every vehicle, the world and the target).
  const mjModel* scene_model() const { return scene_model_.get(); }
  // Its data, as after the last step (per-vehicle worlds: brought up to date from them first).
  const mjData* scene_data() const;
  double timestep() const { return scene_model_->opt.timestep; }

  // Vehicle i's world, and its ids there.
  mjModel* model(int i) const { return worlds_[world_of_[i]].m; }
  mjData* data(int i) const { return worlds_[world_of_[i]].d; }
  const VehicleBinding& ids(int i) const { return ids_[i]; }

  // Vehicle i's true state from its free joint (linear velocity in the world frame, angular in
  // the body frame).
  void ReadTruth(int i, RigidBodyState* s) const;
  // Rotor r's motor input (the mixer's "+" order).
  double ctrl(int i, int r) const { return data(i)->ctrl[ids_[i].actuator_ids[r]]; }
  void set_ctrl(int i, int r, double u) { data(i)->ctrl[ids_[i].actuator_ids[r]] = u; }
  // External wrenches for the next step: every world's cleared, then a vehicle's (world frame,
  // at its COM). A vehicle out of the arena takes none: it rests under the floor.
  void ClearWrenches();
  void SetWrench(int i, const Eigen::Vector3d& force_n, const Eigen::Vector3d& torque_nm);
  // The target marker's position for the next step (it has no contacts and drives nothing).
  void PlaceTarget(const Eigen::Vector3d& p);

  // Takes vehicle i out of the arena: no contacts any more (it must not lie on the floor as an
  // obstacle under the others' path); it falls through the floor and is parked kParkDepthM below
  // it, at rest. The composed scene is told too, so it shows the same model either way.
  void Remove(int i);
  bool removed(int i) const { return removed_[i] != 0; }
  static constexpr double kParkDepthM = 2.0;

  // One physics step of every world, with `pool` sharing the per-vehicle work (nullptr:
  // serially, in vehicle order). MuJoCo resets the whole mjData when any qpos, qvel or qacc is
  // non-finite or beyond mjMAXVAL (mj_checkPos/Vel/Acc); the step's start state is saved, and after
  // such a reset restored, the vehicle the bad value belongs to (and any other whose state is
  // already bad; if none can be named, every one of the world) taken out, and the step redone.
  void Step(const StepHooks& hooks, ThreadPool* pool);
  // The pairs of vehicles whose cages touched in the last step, each a vehicle pair (a, b):
  // shared world, MuJoCo's contacts in its order; per-vehicle worlds, MuJoCo's own test applied
  // between them (sorted, a < b).
  const std::vector<std::pair<int, int>>& Collisions();

 private:
  // One MuJoCo world and the vehicles stepping in it.
  struct World {
    MjModelPtr own_model;  // a vehicle's own world; the shared world is the composed scene
    MjDataPtr own_data;
    mjModel* m = nullptr;
    mjData* d = nullptr;
    std::vector<int> members;  // its vehicles
    // SaveStepState(): what mj_step reads, as it was before the step.
    std::vector<mjtNum> saved_qpos, saved_qvel, saved_act, saved_warmstart, saved_ctrl, saved_xfrc,
        saved_qfrc, saved_mocap_pos, saved_mocap_quat;
    mjtNum saved_time = 0.0;
    // A vehicle's own world: contacts off for a step that cannot have one (src/sim/contact_gate.h).
    std::optional<ContactGate> gate;
  };
  // Per-vehicle worlds: index maps from each vehicle's world into the composed scene.
  struct ViewMap {
    std::vector<std::pair<int, int>> qpos, qvel, ctrl, act, body;  // (world index, scene index)
  };
  void BuildVehicleWorlds(const std::vector<VehicleBinding>& scene_ids);
  void StepWorld(int w, const StepHooks& hooks);  // save, mj_step, recover (below)
  void SaveStepState(World& w);
  bool RecoverFromMujocoReset(int w, const StepHooks& hooks);
  void Park(int i);  // a removed vehicle that has fallen kParkDepthM under the floor stays there
  void SyncView() const;
  void CheckCageOverlaps();

  const Scenario& scenario_;
  MjModelPtr scene_model_;
  mutable MjDataPtr scene_data_;
  int target_mocap_id_ = -1;
  Eigen::Vector3d target_m_ = Eigen::Vector3d::Zero();  // per-vehicle worlds: for SyncView
  long steps_ = 0;
  std::vector<World> worlds_;    // one (shared) or one per vehicle
  std::vector<int> world_of_;    // vehicle -> its world
  std::vector<VehicleBinding> ids_;    // in its world
  std::vector<int> scene_body_;  // vehicle -> its root body in the composed scene
  std::vector<char> removed_;
  std::vector<ViewMap> view_maps_;
  mutable bool view_stale_ = false;
  std::vector<int> cage_owner_;  // shared world: geom id -> vehicle whose cage it is, or -1
  struct Cage {                  // CheckCageOverlaps scratch
    const mjtNum* pos;
    mjtNum r, margin, lo, hi;    // radius, margin, x interval
    int contype, conaffinity, vehicle;
  };
  std::vector<Cage> cages_;
  std::vector<std::pair<int, int>> collisions_;
};

}  // namespace tacsim

#endif  // TACSIM_SRC_SIM_PHYSICS_WORLDS_H_
