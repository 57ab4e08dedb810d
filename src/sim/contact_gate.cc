#include "src/sim/contact_gate.h"

#include <algorithm>
#include <cmath>

namespace tacsim {
namespace {

// MuJoCo 2.2.2 (engine_collision_driver.c) pairs two geoms when (contype1 & conaffinity2) or
// (contype2 & conaffinity1) is non-zero.
bool MayPair(const mjModel* m, int a, int b) {
  return (m->geom_contype[a] & m->geom_conaffinity[b]) || (m->geom_contype[b] & m->geom_conaffinity[a]);
}

constexpr mjtNum kAllowanceM = 1e-6;  // far above the rounding of the distances below

}  // namespace

ContactGate::ContactGate(const mjModel* m, const mjData* d, int root_body, int root_qpos_adr, int root_qvel_adr)
    : qpos_adr_(root_qpos_adr), qvel_adr_(root_qvel_adr), own_flags_(m->opt.disableflags) {
  if (m->npair > 0) return;
  for (int j = 0; j < m->njnt; ++j) {
    if (m->body_rootid[m->jnt_bodyid[j]] == root_body && !(m->jnt_type[j] == mjJNT_FREE && m->jnt_bodyid[j] == root_body)) {
      return;  // a moving part: its geoms' distances from the root are not fixed
    }
  }
  std::vector<int> own, others;
  for (int g = 0; g < m->ngeom; ++g) {
    (m->body_rootid[m->geom_bodyid[g]] == root_body ? own : others).push_back(g);
  }
  const mjtNum* root = d->xpos + 3 * root_body;
  for (int s : others) {
    // The farthest reach from the root of the vehicle's geoms that may collide with s.
    mjtNum bound = -1.0, margin = 0.0;
    for (int g : own) {
      if (!MayPair(m, g, s)) continue;
      bound = std::max(bound, mju_dist3(d->geom_xpos + 3 * g, root) + m->geom_rbound[g]);
      margin = std::max(margin, m->geom_margin[g]);
    }
    if (bound < 0.0) continue;  // s collides with none of them
    Static st{};
    st.plane = m->geom_type[s] == mjGEOM_PLANE;
    if (!st.plane && !(m->geom_rbound[s] > 0.0)) return;
    mju_copy3(st.point, d->geom_xpos + 3 * s);
    const mjtNum* r = d->geom_xmat + 9 * s;  // the plane's normal: its frame's z axis
    st.normal[0] = r[2];
    st.normal[1] = r[5];
    st.normal[2] = r[8];
    // 2.2.2 takes the larger of the two margins; their sum is never less.
    st.reach = bound + (st.plane ? 0.0 : m->geom_rbound[s]) + margin + m->geom_margin[s];
    statics_.push_back(st);
  }
  active_ = true;
}

bool ContactGate::ContactsImpossible(const mjModel* m, const mjData* d) const {
  if (!active_) return false;
  const mjtNum* p = d->qpos + qpos_adr_;  // the root body's position (its free joint's)
  // Euler and implicit collide at the step's start state only. RK4 also collides at its stages,
  // whose positions move by at most dt x the stages' speeds: |v| plus what the acceleration adds
  // within the step, allowed for as 10 m/s (10^4 m/s^2 at 1 kHz, far beyond any flight).
  const mjtNum speed = mju_norm3(d->qvel + qvel_adr_) + (m->opt.integrator == mjINT_RK4 ? 10.0 : 0.0);
  const mjtNum travel = speed * m->opt.timestep;
  if (!std::isfinite(travel)) return false;
  for (const Static& s : statics_) {
    const mjtNum need = s.reach + travel + kAllowanceM;
    mjtNum dist;
    if (s.plane) {
      const mjtNum rel[3] = {p[0] - s.point[0], p[1] - s.point[1], p[2] - s.point[2]};
      dist = mju_dot3(rel, s.normal);
    } else {
      dist = mju_dist3(p, s.point);
    }
    if (!(dist > need)) return false;
  }
  return true;
}

void ContactGate::Apply(mjModel* m, const mjData* d) const {
  if (!active_) return;
  m->opt.disableflags = ContactsImpossible(m, d) ? (own_flags_ | mjDSBL_CONTACT) : own_flags_;
}

}  // namespace tacsim
