#include "src/vehicle/fault.h"

namespace tacsim {

const char* FaultTypeName(FaultType type) {
  switch (type) {
    case FaultType::kMotorOff: return "motor_off";
    case FaultType::kAllMotorsOff: return "all_motors_off";
    case FaultType::kRemove: return "remove";
  }
  return "unknown";
}

}  // namespace tacsim
