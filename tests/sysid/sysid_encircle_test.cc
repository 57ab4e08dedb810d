// The sysid round trip: an encirclement scenario flown with the freshly identified model.yaml
// meets the same FL encirclement bounds as with the thesis' model. The sysid experiment is flown
// in-process in the full simulator, its model.yaml written to a temporary folder, and a shortened
// lab FL encirclement (scenes/thesis/lab_fl_2uav.yaml) flown with vehicle_defaults.plant_model
// pointing at it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "controllers/registry.h"
#include "src/vehicle/plant_model.h"
#include "src/io/scenario.h"
#include "src/sim/simulation.h"
#include "src/sysid/sysid_run.h"
#include "tests/graded_run.h"

namespace tacsim::sysid {
namespace {

TEST(SysidEncircleTest, FlEncirclementWithTheIdentifiedModelMeetsTheFlBounds) {
  // scenes/sysid.yaml as shipped (1 m steps held 15 s, both axes).
  const SysidResult id = RunSysid(LoadSysidSetup(SysidRequest{}), MakeTactic);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "tacsim_sysid_encircle_test";
  std::filesystem::remove_all(dir);
  WriteSysidOutputs(id, dir.string(), /*plot=*/false);
  const std::string model_path = (dir / "model.yaml").string();

  // The identified model is a re-identification, not a copy of the thesis file: at least one
  // coefficient differs from eq. 3.13 / 3.14 (which would make this test vacuous otherwise).
  const PlantModel identified = LoadPlantModel(model_path);
  const PlantModel thesis = LoadPlantModel(std::string(TACSIM_SOURCE_DIR) + "/models/plant_thesis.yaml");
  EXPECT_GT(std::abs(identified.x.a0 - thesis.x.a0) + std::abs(identified.y.a1 - thesis.y.a1), 1e-6);

  // Shortened lab_fl_2uav: 20 s take-off + 60 s of tactic, graded on the truth from 35 s: 45 s
  // at 0.15 rad/s, more than one revolution. In still air, the air the model was identified in
  // (scenes/sysid.yaml flies without src/aero): graded on the truth, this still-air model in the
  // lab's air misses w_D by 3.6 % (the lab scenarios fly models/plant_lab_aero.yaml).
  const std::string scenario = std::string(TACSIM_SOURCE_DIR) + "/scenes/thesis/lab_fl_2uav.yaml";
  Simulation sim(LoadScenario(scenario, {"duration_s=80", "aero.enabled=false",
                                         "vehicle_defaults.plant_model=" + model_path}),
                 MakeTactic);
  const auto graded = testing::FlyAndGrade(sim, 35.0);
  const auto& m = *graded;
  for (const auto& v : sim.vehicles()) EXPECT_FALSE(v.crashed) << v.name;
  // Absent metrics (a vehicle that never encircles) fail here instead of vanishing in a max.
  const auto all = testing::AllVehicles(sim);
  const double radius_err_pct = testing::Worst(m, all, "radius_err_ss_pct");
  const double radius_max_pct = testing::Worst(m, all, "radius_err_ss_max_pct");
  const double omega_err_pct = testing::Worst(m, all, "omega_err_ss_pct");
  // The FL encirclement bounds, and the worst tick.
  EXPECT_LT(radius_err_pct, 3.0);
  EXPECT_LT(radius_max_pct, 8.0);
  EXPECT_LT(omega_err_pct, 3.0);
  EXPECT_LT(testing::Team(m, "separation_err_ss_rad"), 0.05);
  EXPECT_GT(testing::Team(sim.metrics(), "min_pair_distance_m"), 0.5);
  EXPECT_EQ(sim.metrics().TeamValue("infeasible_count"), 0);
  RecordProperty("radius_err_ss_pct", std::to_string(radius_err_pct));
  RecordProperty("omega_err_ss_pct", std::to_string(omega_err_pct));
  std::printf("identified model: x %.4f/(s^2+%.4f s+%.4f), y %.4f/(s^2+%.4f s+%.4f); "
              "FL: radius %.3f %%, omega %.3f %%, sep %.4f rad, min pair %.2f m\n",
              identified.x.b, identified.x.a1, identified.x.a0, identified.y.b, identified.y.a1,
              identified.y.a0, radius_err_pct, omega_err_pct, m.TeamValue("separation_err_ss_rad"),
              sim.metrics().TeamValue("min_pair_distance_m"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace tacsim::sysid
