#include "src/safety/safety_config.h"

#include <algorithm>
#include <cmath>

namespace tacsim {

int SafetyConfig::Steps() const { return std::max(1, static_cast<int>(std::lround(horizon_s / step_s))); }

}  // namespace tacsim
