#include "src/sim/aero_source.h"

#include "src/common/seed.h"

namespace tacsim {

AeroWrenchSource::AeroWrenchSource(const aero::AeroConfig& config, uint64_t seed)
    : model_(config, seed) {}

void AeroWrenchSource::Apply(double /*t_s*/, double dt_s, const std::vector<VehicleRuntime>& vehicles,
                             std::vector<Eigen::Vector3d>* force_n,
                             std::vector<Eigen::Vector3d>* torque_nm) {
  states_.resize(vehicles.size());
  for (size_t i = 0; i < vehicles.size(); ++i) {
    const VehicleRuntime& v = vehicles[i];
    const mjData* d = v.world_data;
    const VehicleBinding& ids = v.world_ids;
    aero::VehicleAeroState& s = states_[i];
    // xfrc_applied acts at the body's COM (xipos) in MuJoCo; torques are about that point.
    const mjtNum* com = d->xipos + 3 * ids.body_id;
    s.com_m = Eigen::Vector3d(com[0], com[1], com[2]);
    s.velocity_mps = v.truth.velocity_mps;
    s.attitude = v.truth.attitude;
    s.active = v.alive && !v.crashed;
    for (int r = 0; r < 4; ++r) {
      const int site = ids.site_ids[r];
      const mjtNum* p = d->site_xpos + 3 * site;
      const mjtNum* R = d->site_xmat + 9 * site;  // row-major; thrust along the site's +z
      s.rotors[r].position_m = Eigen::Vector3d(p[0], p[1], p[2]);
      s.rotors[r].axis_world = Eigen::Vector3d(R[2], R[5], R[8]);
      // gear (0 0 1 ...): the actuator force is the thrust [N].
      s.rotors[r].thrust_N = d->actuator_force[ids.actuator_ids[r]];
    }
  }
  model_.Compute(dt_s, states_, &wrenches_, parallel_);
  for (size_t i = 0; i < vehicles.size(); ++i) {
    (*force_n)[i] += wrenches_[i].force_N;
    (*torque_nm)[i] += wrenches_[i].torque_Nm;
  }
}

std::unique_ptr<WrenchSource> MakeAeroWrenchSource(const Scenario& scenario) {
  if (!scenario.aero) return nullptr;
  // Its own random stream, decorrelated from the mocap and comms streams.
  return std::make_unique<AeroWrenchSource>(*scenario.aero, DeriveSeed(scenario.seed, kAeroSeeds));
}

}  // namespace tacsim
