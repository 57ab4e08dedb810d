// The low-level controller seam: what flies one airframe from a position setpoint. The runner
// calls Update() once per low-level tick and writes output().u[0 .. N-1] to the N rotors (the
// order of VehicleBinding::actuator_ids). The Qball-X4 cascade (src/vehicle/qball_controller.h) is
// the first implementation; MakeLowLevelController picks one by its registered name (the
// scenario's vehicle key `low_level`, default "qball_cascade"). Adding one: src/vehicle/README.md.
#ifndef TACSIM_SRC_VEHICLE_LOW_LEVEL_CONTROLLER_H_
#define TACSIM_SRC_VEHICLE_LOW_LEVEL_CONTROLLER_H_

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "src/vehicle/mixer.h"
#include "src/vehicle/state.h"

namespace tacsim {

struct QballGains;

struct ControllerOutput {
  std::array<double, kMaxRotors> u{};  // motor commands [0, u_max]; rotors >= N stay 0
  double thrust_n = 0.0;               // collective thrust requested [N]
  double roll_ref_rad = 0.0;
  double pitch_ref_rad = 0.0;
  bool saturated = false;
};

class LowLevelController {
 public:
  virtual ~LowLevelController() = default;
  // One tick of dt_s [s]: state estimate + setpoint -> motor commands in output(). Never throws,
  // never leaves a NaN in output().u; returns false when the input was not usable (see the
  // implementation for what it then commands).
  virtual bool Update(const RigidBodyState& state, const PositionSetpoint& setpoint, double dt_s) = 0;
  virtual const ControllerOutput& output() const = 0;
  virtual void Reset() = 0;
};

// What a factory gets: the airframe read from the model and the vehicle's `gains:` section.
using LowLevelFactory =
    std::unique_ptr<LowLevelController> (*)(const VehicleParams& params, const QballGains& gains);

inline constexpr const char* kDefaultLowLevel = "qball_cascade";

// The registered names, in registry order (for the scenario reader's check and messages).
std::vector<std::string> LowLevelControllerNames();
// Builds the controller registered as `name`; throws InputError naming the known ones otherwise.
std::unique_ptr<LowLevelController> MakeLowLevelController(const std::string& name, const VehicleParams& params,
                                                           const QballGains& gains);

}  // namespace tacsim

#endif  // TACSIM_SRC_VEHICLE_LOW_LEVEL_CONTROLLER_H_
