#include "src/vehicle/binding.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "src/common/error.h"

namespace tacsim {

VehicleBinding VehicleBinding::FromModel(const mjModel* m, const std::string& prefix,
                                         const std::string& where) {
  VehicleBinding v;
  const std::string name = prefix.empty() ? "the vehicle" : prefix.substr(0, prefix.size() - 1);
  for (int b = 1; b < m->nbody; ++b) {
    const char* bn = mj_id2name(m, mjOBJ_BODY, b);
    if (bn && m->body_parentid[b] == 0 && std::string(bn).rfind(prefix, 0) == 0) {
      v.body_id = b;
      break;
    }
  }
  if (v.body_id < 0) throw InputError(where + ": composed scene has no body for " + name);
  const int jnt = m->body_jntadr[v.body_id];
  v.qpos_adr = m->jnt_qposadr[jnt];
  v.qvel_adr = m->jnt_dofadr[jnt];
  // Rotors: the vehicle's site actuators, ordered by the site's angle around the body from +x
  // (the Qball's +x, +y, -x, -y).
  std::vector<std::pair<double, int>> rotors;
  for (int a = 0; a < m->nu; ++a) {
    const char* an = mj_id2name(m, mjOBJ_ACTUATOR, a);
    if (!an || std::string(an).rfind(prefix, 0) != 0 || m->actuator_trntype[a] != mjTRN_SITE) continue;
    const int s = m->actuator_trnid[2 * a];
    double ang = std::atan2(m->site_pos[3 * s + 1], m->site_pos[3 * s + 0]);
    if (ang < -1e-6) ang += 2 * std::numbers::pi;
    rotors.push_back({ang, a});
  }
  const int n = static_cast<int>(rotors.size());
  if (n < 4 || n > kMaxRotors) {
    throw InputError(where + ": expected 4 to " + std::to_string(kMaxRotors) + " rotor actuators, found " +
                     std::to_string(n));
  }
  std::sort(rotors.begin(), rotors.end());
  for (int r = 0; r < n; ++r) {
    v.actuator_ids.push_back(rotors[r].second);
    v.site_ids.push_back(m->actuator_trnid[2 * rotors[r].second]);
  }
  for (int g = 0; g < m->ngeom; ++g) {
    const char* gn = mj_id2name(m, mjOBJ_GEOM, g);
    if (gn && std::string(gn) == prefix + "cage") v.cage_geom = g;
  }
  VehicleParams& p = v.params;
  p.mass_kg = m->body_subtreemass[v.body_id];
  for (int k = 0; k < 3; ++k) p.inertia_kgm2[k] = m->body_inertia[3 * v.body_id + k];
  const int a0 = v.actuator_ids[0], s0 = v.site_ids[0];
  p.arm_m = std::hypot(m->site_pos[3 * s0], m->site_pos[3 * s0 + 1]);
  p.thrust_gain_n = m->actuator_gainprm[a0 * mjNGAIN];
  p.yaw_moment_m = std::fabs(m->actuator_gear[6 * a0 + 5] / m->actuator_gear[6 * a0 + 2]);
  p.u_max = m->actuator_ctrlrange[2 * a0 + 1];
  p.gravity_mps2 = -m->opt.gravity[2];
  p.rotor_count = n;
  const mjtNum* com = m->body_ipos + 3 * v.body_id;  // the COM in the body frame
  for (int r = 0; r < n; ++r) {
    const int a = v.actuator_ids[r], s = v.site_ids[r];
    const char* an = mj_id2name(m, mjOBJ_ACTUATOR, a);
    if (m->actuator_gainprm[a * mjNGAIN] != p.thrust_gain_n || m->actuator_ctrlrange[2 * a + 1] != p.u_max) {
      throw InputError(where + ": rotor actuator '" + an + "' has another gainprm or ctrlrange than '" +
                       mj_id2name(m, mjOBJ_ACTUATOR, a0) + "' (the mixer takes one thrust gain)");
    }
    if (m->actuator_gear[6 * a + 2] == 0.0) {
      throw InputError(where + ": rotor actuator '" + std::string(an) + "' has no thrust (gear[2] = 0)");
    }
    Rotor& rotor = p.rotors[r];
    rotor.x_m = m->site_pos[3 * s] - com[0];
    rotor.y_m = m->site_pos[3 * s + 1] - com[1];
    rotor.yaw_moment_m = m->actuator_gear[6 * a + 5] / m->actuator_gear[6 * a + 2];
  }
  for (int r = n; r < kMaxRotors; ++r) p.rotors[r] = Rotor{};
  if (!AllocationFullRank(p)) {
    throw InputError(where + ": the rotor layout cannot make every roll, pitch and yaw torque "
                     "(its allocation matrix is rank-deficient: check the rotor sites and the gear's yaw signs)");
  }
  return v;
}

}  // namespace tacsim
