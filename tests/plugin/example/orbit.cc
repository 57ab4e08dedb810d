// `example_orbit`: fly a circle of radius_m around center_m, one lap per period_s, at the cruise
// altitude. A complete tactic in one file: parameters read (and checked) by the factory, one
// Step() that never throws and never returns NaN, a mode, diagnostics, and the entry point.
#include <cmath>
#include <memory>
#include <numbers>

#include "src/tactic/plugin.h"

namespace example {

class OrbitTactic : public tacsim::Tactic {
 public:
  OrbitTactic(const Eigen::Vector2d& center, double radius_m, double omega_radps, double z_m)
      : center_(center), radius_m_(radius_m), omega_radps_(omega_radps), z_m_(z_m) {}

  tacsim::Command Step(const tacsim::Observation& obs) override {
    const double a = omega_radps_ * obs.time_s;
    const Eigen::Vector2d dir(std::cos(a), std::sin(a));
    tacsim::Command c;
    c.setpoint.position_m << center_ + radius_m_ * dir, z_m_;
    c.setpoint.velocity_ff_mps << radius_m_ * omega_radps_ * Eigen::Vector2d(-dir.y(), dir.x()), 0.0;
    c.mode = "orbit";
    c.diagnostics = {(obs.estimate.position_m.head<2>() - center_).norm()};
    return c;
  }
  std::vector<std::string> DiagnosticNames() const override { return {"orbit_r_m"}; }

 private:
  Eigen::Vector2d center_;
  double radius_m_, omega_radps_, z_m_;
};

std::unique_ptr<tacsim::Tactic> MakeOrbit(const tacsim::TacticContext& ctx, tacsim::YamlMap& params) {
  const Eigen::Vector2d center = params.Vec2("center_m", Eigen::Vector2d::Zero());
  const double radius = params.Number("radius_m", 0.8, tacsim::Range::Positive());
  const double period = params.Number("period_s", 30.0, tacsim::Range::Positive());
  return std::make_unique<OrbitTactic>(center, radius, 2.0 * std::numbers::pi / period,
                                       ctx.cruise_altitude_m);
}

void Register(tacsim::TacticRegistrar& r) {
  // name, summary, factory and the examples `tacsim tactics example_orbit` builds it from to
  // list its parameters (one is enough: every key is read on the one path of the factory).
  r.Add({"example_orbit", "fly a circle around a fixed point (out-of-tree example)", MakeOrbit,
         {"{center_m: [0, 0], radius_m: 0.8, period_s: 30}"}});
}

}  // namespace example

TACSIM_PLUGIN(example::Register)
