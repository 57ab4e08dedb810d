// Connects src/aero (pure physics) to the runner: converts each vehicle's mjData into aero::VehicleAeroState
// each physics step and returns aero::AeroModel's wrenches through the WrenchSource hook.
#ifndef TACSIM_SRC_SIM_AERO_SOURCE_H_
#define TACSIM_SRC_SIM_AERO_SOURCE_H_

#include <memory>
#include <vector>

#include "src/aero/aero_model.h"
#include "src/io/scenario.h"
#include "src/sim/wrench_source.h"

namespace tacsim {

class AeroWrenchSource : public WrenchSource {
 public:
  AeroWrenchSource(const aero::AeroConfig& config, uint64_t seed);
  void Apply(double t_s, double dt_s, const std::vector<VehicleRuntime>& vehicles, std::vector<Eigen::Vector3d>* force_n,
             std::vector<Eigen::Vector3d>* torque_nm) override;
  const aero::AeroModel& model() const { return model_; }

 private:
  aero::AeroModel model_;
  std::vector<aero::VehicleAeroState> states_;
  std::vector<aero::Wrench> wrenches_;
};

// The source of the scenario's `aero:` section (read and validated by LoadScenario); nullptr when
// the section is absent (no aero effects at all).
std::unique_ptr<WrenchSource> MakeAeroWrenchSource(const Scenario& scenario);

}  // namespace tacsim

#endif  // TACSIM_SRC_SIM_AERO_SOURCE_H_
