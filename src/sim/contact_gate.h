// Whether MuJoCo's collision detection can find a contact in a vehicle's own world (physics_worlds:
// per_vehicle) in the coming step. While it cannot (a vehicle in flight, far from the floor), the
// runner switches contacts off for that step (mjDSBL_CONTACT): mj_collision then returns at once,
// where it would have spent a fifth of the step's time to find nothing. With no contact either way
// the step is the same bit for bit (no contact rows; the vehicle's free joint has no other
// constraint).
#ifndef TACSIM_SRC_SIM_CONTACT_GATE_H_
#define TACSIM_SRC_SIM_CONTACT_GATE_H_

#include <mujoco/mujoco.h>

#include <vector>

namespace tacsim {

class ContactGate {
 public:
  // From the world `m` after mj_forward at any state `d`: the vehicle is the subtree of
  // `root_body`, whose free joint's position is qpos[root_qpos_adr .. +2]. Inactive (contacts
  // always on) if the world has explicit <pair>s, the vehicle has a joint besides its free root,
  // or a static geom that may collide with it has no bounding sphere.
  ContactGate(const mjModel* m, const mjData* d, int root_body, int root_qpos_adr, int root_qvel_adr);

  bool active() const { return active_; }
  // True only when no geom of the vehicle can be within reach of a static geom it may collide
  // with during the step from d's state (qpos, qvel): bounding spheres about the root, planes as
  // infinite planes, margins summed, the root's travel in the step added (|v| dt; with RK4, whose
  // stages collide too, (|v| + 10 m/s) dt), a 1e-6 m allowance on top.
  bool ContactsImpossible(const mjModel* m, const mjData* d) const;
  // Sets or clears mjDSBL_CONTACT in m->opt.disableflags for the next mj_step. A model whose own
  // flags disable contacts keeps them disabled.
  void Apply(mjModel* m, const mjData* d) const;

 private:
  struct Static {
    bool plane;
    mjtNum point[3];   // plane: a point on it; else the bounding sphere's centre
    mjtNum normal[3];  // plane only
    mjtNum reach;      // vehicle bound + static geom's rbound (0 for a plane) + both margins
  };
  bool active_ = false;
  int qpos_adr_ = 0, qvel_adr_ = 0;
  int own_flags_ = 0;  // the model's disableflags as compiled
  std::vector<Static> statics_;
};

}  // namespace tacsim

#endif  // TACSIM_SRC_SIM_CONTACT_GATE_H_
