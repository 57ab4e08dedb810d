// Leader-follower error dynamics (Iskandarani 2014, section 3.2.3, eq. 3.44-3.47), written in
// physical units from the identified closed-loop plant of each axis (eq. 3.13/3.14, the
// authoritative form; the state-space forms (3.44)-(3.47) transpose digits: a thesis erratum).
//
// Both vehicles obey  p_ddot = -a1 p_dot - a0 p + b Pd  per axis (X/Xd = b / (s^2 + a1 s + a0)).
// With E = p_leader - p_follower (per axis) subtraction gives
//   E_ddot = -a1 E_dot - a0 E + b (Pd_leader - Pd_follower)
// so with x = [Ex, Ex_dot, Ey, Ey_dot], u = [Xd_f, Yd_f] (the follower's setpoint, manipulated),
// v = [Xd_l, Yd_l] (the leader's commanded setpoint, measured disturbance), y = [Ex, Ey]:
//   A = blkdiag([0 1; -a0x -a1x], [0 1; -a0y -a1y])
//   B = [0 0; -bx 0; 0 0; 0 -by],  Bd = -B,  C = [1 0 0 0; 0 0 1 0].
// The thesis writes the same system in the controllable-canonical coordinates of eq. 3.15-3.18
// (state scaled by 1/b, output row [b 0]); the input matrix [0 0; -1 1] of eq. 3.44 is our B, Bd
// columns divided by b. Our state is directly the measured position/velocity difference.
#ifndef TACSIM_CONTROLLERS_FORMATION_ERROR_DYNAMICS_H_
#define TACSIM_CONTROLLERS_FORMATION_ERROR_DYNAMICS_H_

#include <Eigen/Core>
#include <string>
#include <vector>

#include "src/vehicle/plant_model.h"
#include "src/mpc/linear_model.h"

namespace tacsim::formation {

// The 4-state, 2-input, 2-disturbance, 2-output model above.
mpc::ContinuousModel ErrorDynamicsModel(const PlantModel& plant);

// The follower setpoint that holds E = e_ref [m] in steady state when the leader commands
// Pd_leader: from 0 = -a0 e_ref + b (Pd_l - Pd_f), Pd_f = Pd_l - a0 / b * e_ref (per axis).
Eigen::Vector2d SteadyFollowerSetpoint(const PlantModel& plant, const Eigen::Vector2d& leader_sp_m,
                                       const Eigen::Vector2d& e_ref_m);

// The setpoint that makes the identified plant follow p(t) exactly (model inversion):
//   Pd = (p_ddot + a1 p_dot + a0 p) / b   per axis.
Eigen::Vector2d InverseModelSetpoint(const PlantModel& plant, const Eigen::Vector2d& p_m,
                                     const Eigen::Vector2d& v_mps, const Eigen::Vector2d& a_mps2);

// The velocity of the path a leader's setpoint encodes: for Pd = (a0 p + a1 v)/b at constant v,
// Pd_dot = a0 / b v, so v = b / a0 Pd_dot (per axis).
Eigen::Vector2d PathVelocityFromSetpointRate(const PlantModel& plant,
                                             const Eigen::Vector2d& setpoint_rate_mps);

// Named formations of thesis figure 3.4, as follower slots (forward, left) relative to the
// leader in units of the spacing [m], in the order slot 1, 2, ...:
//   line_abreast: (0, +1), (0, -1)
//   triangle:     (-1, +1), (-1, -1)            (leader at the apex; 3 m "in x and y", sec. 4.3.1)
//   cross:        (-1, +1), (-1, -1), (-2, 0)   (sec. 4.3.1.2: two at 3 m, the fourth at 6 m)
// Throws InputError for an unknown name (message lists the names) or a slot out of range.
Eigen::Vector2d NamedSlot(const std::string& formation, int slot);
std::vector<std::string> FormationNames();

// (forward, left) in a frame whose forward axis points at heading_rad -> world (x, y).
Eigen::Vector2d BodyToWorld(const Eigen::Vector2d& fwd_left, double heading_rad);

}  // namespace tacsim::formation

#endif  // TACSIM_CONTROLLERS_FORMATION_ERROR_DYNAMICS_H_
