// The runner's disturbance hook: a source of external wrenches on the vehicles (src/aero's rotor
// wakes, ground effect and drag are the first, src/sim/aero_source.h). The runner holds a list of
// them (Simulation::AddWrenchSource) and sums their wrenches every physics step.
#ifndef TACSIM_SRC_SIM_WRENCH_SOURCE_H_
#define TACSIM_SRC_SIM_WRENCH_SOURCE_H_

#include <functional>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "src/sim/vehicle_runtime.h"

namespace tacsim {

// External wrenches (world frame force/torque about each vehicle's COM), e.g. src/aero.
class WrenchSource {
 public:
  virtual ~WrenchSource() = default;
  // Adds to force/torque (one entry per vehicle; zeroed by the runner before the first source,
  // the sources add in the order they were added). Each vehicle's physics state is in its
  // world_data, indexed by its world_ids.
  virtual void Apply(double t_s, double dt_s, const std::vector<VehicleRuntime>& vehicles,
                     std::vector<Eigen::Vector3d>* force_n, std::vector<Eigen::Vector3d>* torque_nm) = 0;
  // The runner's way to run f(i) for i in [0, n) on its thread pool (unset: serially). A source
  // may use it for per-vehicle work that writes only vehicle i's results.
  using ParallelFor = std::function<void(int n, const std::function<void(int)>& f)>;
  void SetParallel(ParallelFor parallel) { parallel_ = std::move(parallel); }

 protected:
  ParallelFor parallel_;
};

}  // namespace tacsim

#endif  // TACSIM_SRC_SIM_WRENCH_SOURCE_H_
