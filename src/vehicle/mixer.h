// Control allocation of a multirotor: collective thrust and body torques -> N motor commands, from
// the rotor layout read from the vehicle's model (src/vehicle/binding.h). Rotor i sits at (x_i, y_i)
// in the body frame, pushes F_i = K u_i along body +z (steady state of the first-order motor lag)
// and reacts with a yaw torque k_i F_i (k_i = gear[5] / gear[2] of its actuator: its sign is the
// spin direction). The forward map is the 4 x N allocation matrix B:
//   T = sum F_i      tau_x = sum y_i F_i      tau_y = sum -x_i F_i      tau_z = sum k_i F_i
// and the mixer applies its pseudo-inverse M = B^T (B B^T)^-1 (the exact inverse for four rotors),
// the least-norm motor thrusts that give the wrench.
//
// The "+" quad (rotor 0 at +x, 1 at +y, 2 at -x, 3 at -y, k = -c, +c, -c, +c: models/qball_x4.xml)
// keeps its closed form, the same expressions in the same order as before the layout became data:
//   F0 = T/4 - tau_y/(2L) - tau_z/(4c)   F1 = T/4 + tau_x/(2L) + tau_z/(4c)
//   F2 = T/4 + tau_y/(2L) - tau_z/(4c)   F3 = T/4 - tau_x/(2L) + tau_z/(4c)
// It is M of that layout (tests/vehicle/allocation_test.cc checks it), written so that the Qball's
// logs stay bit for bit what they were; a layout that is exactly "+" uses it, any other M.
#ifndef TACSIM_SRC_VEHICLE_MIXER_H_
#define TACSIM_SRC_VEHICLE_MIXER_H_

#include <array>

namespace tacsim {

inline constexpr int kMaxRotors = 8;  // octo

struct Rotor {
  double x_m = 0.0, y_m = 0.0;  // position in the body frame, relative to the COM [m]
  double yaw_moment_m = 0.0;    // k: signed reaction torque about body +z per newton of thrust [m]
};

struct VehicleParams {
  double mass_kg = 1.4;                 // Qball-X4 manual (models/qball_x4.xml)
  double inertia_kgm2[3] = {0.03, 0.03, 0.04};
  double arm_m = 0.2;                   // rotor 0's distance from the COM [m]
  double thrust_gain_n = 120.0;         // K: thrust per unit command [N] (the same for every rotor)
  double yaw_moment_m = 0.0333;         // c = |k| of rotor 0 [m]
  double u_max = 0.05;                  // command saturation (ctrlrange upper bound)
  double gravity_mps2 = 9.81;
  int rotor_count = 4;                  // N
  // The layout, ordered by angle around body z from +x; default: the Qball's "+".
  std::array<Rotor, kMaxRotors> rotors{{{0.2, 0.0, -0.0333}, {0.0, 0.2, 0.0333},
                                        {-0.2, 0.0, -0.0333}, {0.0, -0.2, 0.0333}}};
  double HoverCommand() const { return mass_kg * gravity_mps2 / (rotor_count * thrust_gain_n); }
  // True when the layout is exactly the "+" quad of arm arm_m and yaw moment yaw_moment_m.
  bool PlusLayout() const;
};

// The 4 x N matrix B (rows T, tau_x, tau_y, tau_z; column i = rotor i) and its pseudo-inverse.
using AllocationMatrix = std::array<std::array<double, kMaxRotors>, 4>;
using MixingMatrix = std::array<std::array<double, 4>, kMaxRotors>;
AllocationMatrix Allocation(const VehicleParams& p);
MixingMatrix MixingFromAllocation(const VehicleParams& p);
// True when B has rank 4 (every wrench is reachable, so B B^T is invertible).
bool AllocationFullRank(const VehicleParams& p);

struct MixerOutput {
  std::array<double, kMaxRotors> u{};  // motor commands in [0, u_max]; rotors >= N stay 0
  bool saturated = false;              // some command was clipped
};

// Allocates (T, tau) to the motors of one airframe; the mixing matrix is computed once.
// Saturation keeps roll/pitch authority first: the yaw torque is scaled down, then the collective
// is shifted, then commands are clipped to [0, u_max]. Non-finite inputs give all-zero output
// (u = 0 is never NaN).
class Mixer {
 public:
  explicit Mixer(const VehicleParams& p);
  MixerOutput Mix(double thrust_n, double tau_x_nm, double tau_y_nm, double tau_z_nm) const;
  const MixingMatrix& mixing() const { return m_; }

 private:
  std::array<double, kMaxRotors> Thrusts(double t, double tx, double ty, double tz) const;

  VehicleParams p_;
  bool plus_;
  MixingMatrix m_{};
};

// One-off allocation (builds a Mixer): for tests and tools, not for the control loop.
MixerOutput Mix(const VehicleParams& p, double thrust_n, double tau_x_nm, double tau_y_nm,
                double tau_z_nm);

// Forward map B: motor thrusts (not commands) -> (T, tau_x, tau_y, tau_z). For tests and logs.
std::array<double, 4> Wrench(const VehicleParams& p, const std::array<double, kMaxRotors>& thrust_n);

}  // namespace tacsim

#endif  // TACSIM_SRC_VEHICLE_MIXER_H_
