// `hover`: hold one point (default: above the start position at the cruise altitude).
#ifndef TACSIM_CONTROLLERS_HOVER_HOVER_H_
#define TACSIM_CONTROLLERS_HOVER_HOVER_H_

#include <memory>

#include "src/tactic/tactic.h"
#include "src/yaml/yaml_reader.h"

namespace tacsim::hover {

class HoverTactic : public Tactic {
 public:
  explicit HoverTactic(const PositionSetpoint& point) : point_(point) {}
  Command Step(const Observation& obs) override;

 private:
  PositionSetpoint point_;
};

// Parameters: position_m [x, y, z] (default: start x, y at the cruise altitude), yaw_rad (0).
std::unique_ptr<Tactic> MakeHoverTactic(const TacticContext& ctx, YamlMap& params);

}  // namespace tacsim::hover

#endif  // TACSIM_CONTROLLERS_HOVER_HOVER_H_
