// Scheduled failures of a vehicle: the entries of a scenario's `vehicles[i].faults` list, applied
// by the runner at their time.
#ifndef TACSIM_SRC_VEHICLE_FAULT_H_
#define TACSIM_SRC_VEHICLE_FAULT_H_

#include "src/yaml/yaml_reader.h"

namespace tacsim {

enum class FaultType {
  kMotorOff,       // "motor_off": one motor stops
  kAllMotorsOff,   // "all_motors_off": the vehicle falls and lies on the floor
  kRemove,         // "remove": all motors off and out of the arena (no contacts, falls through
                   // the floor, parked 2 m under it)
};
// The scenario's name of a fault type ("motor_off", ...).
const char* FaultTypeName(FaultType type);

struct FaultConfig {
  double time_s = 0.0;         // when it happens [s]
  FaultType type = FaultType::kMotorOff;
  int motor = -1;              // motor index for motor_off
};

// Reads one entry of a faults list ({time_s, type, motor}). Calls Finish(). Throws InputError
// (file, line, key).
FaultConfig ReadFaultConfig(YamlMap& m);

}  // namespace tacsim

#endif  // TACSIM_SRC_VEHICLE_FAULT_H_
