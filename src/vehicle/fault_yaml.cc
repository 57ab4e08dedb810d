#include "src/vehicle/fault.h"

namespace tacsim {

FaultConfig ReadFaultConfig(YamlMap& m) {
  FaultConfig f;
  f.time_s = m.Number("time_s", std::nullopt, Range::NonNegative());
  const std::string type = m.String("type", std::nullopt, {"motor_off", "all_motors_off", "remove"});
  f.type = type == "motor_off" ? FaultType::kMotorOff
           : type == "remove"  ? FaultType::kRemove
                               : FaultType::kAllMotorsOff;
  f.motor = m.Integer("motor", -1, Range::Closed(-1, 3));
  if (f.type == FaultType::kMotorOff && f.motor < 0) m.Fail("motor", "motor_off needs motor: 0..3");
  m.Finish();
  return f;
}

}  // namespace tacsim
