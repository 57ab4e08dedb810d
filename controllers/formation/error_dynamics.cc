#include "controllers/formation/error_dynamics.h"

#include <cmath>
#include <sstream>

#include "src/yaml/yaml_reader.h"

namespace tacsim::formation {

mpc::ContinuousModel ErrorDynamicsModel(const PlantModel& plant) {
  mpc::ContinuousModel m;
  m.a = Eigen::MatrixXd::Zero(4, 4);
  m.b = Eigen::MatrixXd::Zero(4, 2);
  m.c = Eigen::MatrixXd::Zero(2, 4);
  const AxisModel* axes[2] = {&plant.x, &plant.y};
  for (int k = 0; k < 2; ++k) {
    const int i = 2 * k;
    m.a(i, i + 1) = 1.0;
    m.a(i + 1, i) = -axes[k]->a0;
    m.a(i + 1, i + 1) = -axes[k]->a1;
    m.b(i + 1, k) = -axes[k]->b;  // the follower's own setpoint decreases E = p_l - p_f
    m.c(k, i) = 1.0;
  }
  m.bd = -m.b;  // the leader's setpoint increases E
  return m;
}

Eigen::Vector2d SteadyFollowerSetpoint(const PlantModel& plant, const Eigen::Vector2d& leader_sp_m,
                                       const Eigen::Vector2d& e_ref_m) {
  return {leader_sp_m.x() - plant.x.a0 / plant.x.b * e_ref_m.x(),
          leader_sp_m.y() - plant.y.a0 / plant.y.b * e_ref_m.y()};
}

Eigen::Vector2d InverseModelSetpoint(const PlantModel& plant, const Eigen::Vector2d& p,
                                     const Eigen::Vector2d& v, const Eigen::Vector2d& a) {
  return {(a.x() + plant.x.a1 * v.x() + plant.x.a0 * p.x()) / plant.x.b,
          (a.y() + plant.y.a1 * v.y() + plant.y.a0 * p.y()) / plant.y.b};
}

Eigen::Vector2d PathVelocityFromSetpointRate(const PlantModel& plant, const Eigen::Vector2d& r) {
  return {plant.x.b / plant.x.a0 * r.x(), plant.y.b / plant.y.a0 * r.y()};
}

std::vector<std::string> FormationNames() { return {"line_abreast", "triangle", "cross"}; }

Eigen::Vector2d NamedSlot(const std::string& formation, int slot) {
  std::vector<Eigen::Vector2d> slots;
  if (formation == "line_abreast") {
    slots = {{0, 1}, {0, -1}};
  } else if (formation == "triangle") {
    slots = {{-1, 1}, {-1, -1}};
  } else if (formation == "cross") {
    slots = {{-1, 1}, {-1, -1}, {-2, 0}};
  } else {
    std::ostringstream s;
    s << "unknown formation '" << formation << "'";
    const std::string near = ClosestKey(formation, FormationNames());
    if (!near.empty()) s << " (did you mean '" << near << "'?)";
    s << "; known: line_abreast, triangle, cross";
    throw InputError(s.str());
  }
  if (slot < 1 || slot > static_cast<int>(slots.size())) {
    std::ostringstream s;
    s << "formation '" << formation << "' has slots 1.." << slots.size() << ", got " << slot;
    throw InputError(s.str());
  }
  return slots[slot - 1];
}

Eigen::Vector2d BodyToWorld(const Eigen::Vector2d& fl, double heading_rad) {
  const double c = std::cos(heading_rad), s = std::sin(heading_rad);
  return {c * fl.x() - s * fl.y(), s * fl.x() + c * fl.y()};
}

}  // namespace tacsim::formation
