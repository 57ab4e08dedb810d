// PhysicsWorlds alone (src/sim/physics_worlds.h), without the runner: motor inputs and wrenches
// written by hand, truth read back. Checked against free fall (analytic), between the two
// strategies (bit for bit), and for what it reports as data: cage-to-cage pairs and MuJoCo
// resets.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <utility>
#include <vector>

#include "src/io/scenario.h"
#include "tests/harness/mujoco_warnings.h"
#include "src/sim/compose.h"
#include "src/sim/physics_worlds.h"
#include "src/vehicle/binding.h"
#include "src/yaml/yaml_reader.h"

namespace tacsim {
namespace {

// Vehicles at the given positions (no target); `worlds`: per_vehicle or shared.
Scenario Team(const std::vector<Eigen::Vector3d>& at, const std::string& worlds) {
  std::ostringstream y;
  y << "name: alone\nworld: worlds/field.xml\nduration_s: 5\nflight: {takeoff_s: 0}\nphysics_worlds: " << worlds << "\n"
    << "vehicle_defaults: {tactic: {type: hover}}\nvehicles:\n";
  for (size_t i = 0; i < at.size(); ++i) {
    y << "  - {name: uav" << i + 1 << ", position_m: [" << at[i].x() << ", " << at[i].y() << ", " << at[i].z() << "]}\n";
  }
  const std::string file = std::string(TACSIM_SOURCE_DIR) + "/scenes/alone.yaml";
  return ParseScenario(LoadYamlString(y.str(), file), file);
}

struct Built {
  explicit Built(Scenario s) : scenario(std::move(s)), worlds(scenario, ComposeScene(scenario)) {
    std::vector<VehicleBinding> ids;
    for (const auto& v : scenario.vehicles) {
      ids.push_back(VehicleBinding::FromModel(worlds.scene_model(), v.name + "/", v.model_path));
    }
    worlds.Build(ids);
  }
  Scenario scenario;
  PhysicsWorlds worlds;
};

// What the hooks saw.
struct Seen {
  std::vector<std::pair<int, int>> resets;  // (vehicle, world)
  std::vector<int> after;
  PhysicsWorlds::StepHooks Hooks() {
    PhysicsWorlds::StepHooks h;
    h.is_out = [this](int i) {
      for (const auto& r : resets) {
        if (r.first == i) return true;
      }
      return false;
    };
    h.on_reset = [this](int i, int w) { resets.emplace_back(i, w); };
    h.after = [this](int i) { after.push_back(i); };
    return h;
  }
};

// Rotor inputs that differ per vehicle and rotor, and a wrench: the vehicles climb, turn and
// drift. A removed vehicle's motors stay off, as the runner keeps them.
void Drive(PhysicsWorlds& w, int step) {
  for (int i = 0; i < w.size(); ++i) {
    if (w.removed(i)) continue;
    for (int r = 0; r < 4; ++r) w.set_ctrl(i, r, 0.3 + 0.05 * r + 0.02 * i + 1e-4 * step);
  }
  w.ClearWrenches();
  for (int i = 0; i < w.size(); ++i) w.SetWrench(i, Eigen::Vector3d(0.1 * i, -0.05, 0.2), Eigen::Vector3d(0, 0, 0.001 * i));
}

bool Same(const RigidBodyState& a, const RigidBodyState& b) {
  auto eq = [](const double* x, const double* y, int n) { return std::memcmp(x, y, sizeof(double) * n) == 0; };
  return eq(a.position_m.data(), b.position_m.data(), 3) && eq(a.velocity_mps.data(), b.velocity_mps.data(), 3) &&
         eq(a.attitude.coeffs().data(), b.attitude.coeffs().data(), 4) &&
         eq(a.body_rate_radps.data(), b.body_rate_radps.data(), 3);
}

const std::vector<Eigen::Vector3d> kApart = {{0, 0, 1.5}, {3, 0, 2.0}, {0, 3, 2.5}};

TEST(PhysicsWorldsAlone, FreeFallMatchesSemiImplicitEulerInEitherStrategy) {
  for (const char* worlds : {"per_vehicle", "shared"}) {
    Built b(Team(kApart, worlds));
    EXPECT_EQ(b.worlds.shared(), std::string(worlds) == "shared");
    Seen seen;
    const auto hooks = seen.Hooks();
    std::vector<RigidBodyState> start(3);
    for (int i = 0; i < 3; ++i) b.worlds.ReadTruth(i, &start[i]);
    const int steps = 300;
    for (int k = 0; k < steps; ++k) b.worlds.Step(hooks, nullptr);  // motors off, no wrench
    // MuJoCo's Euler: v += a dt, then z += v dt, so z_k = z_0 - g dt^2 k (k + 1) / 2.
    const double dt = b.worlds.timestep(), g = 9.81;
    for (int i = 0; i < 3; ++i) {
      RigidBodyState s;
      b.worlds.ReadTruth(i, &s);
      EXPECT_NEAR(s.position_m.z(), start[i].position_m.z() - g * dt * dt * steps * (steps + 1) / 2.0, 1e-9)
          << worlds << " " << i;
      EXPECT_NEAR(s.velocity_mps.z(), -g * dt * steps, 1e-9) << worlds;
      EXPECT_NEAR(s.position_m.x(), kApart[i].x(), 1e-12) << worlds;
    }
    EXPECT_EQ(seen.after.size(), 3u * steps);  // once per vehicle and step, in vehicle order
    EXPECT_EQ(seen.after[3], 0);
    EXPECT_EQ(seen.after[5], 2);
    EXPECT_TRUE(seen.resets.empty());
  }
}

TEST(PhysicsWorldsAlone, BothStrategiesGiveTheSameAirborneTruthBitForBit) {
  Built split(Team(kApart, "per_vehicle")), shared(Team(kApart, "shared"));
  Seen a, b;
  auto ha = a.Hooks();
  ha.after = [](int) {};  // called on the pool's threads
  const auto hb = b.Hooks();
  ThreadPool pool(2);  // the pool shares the per-vehicle work: still the same bits
  for (int k = 0; k < 500; ++k) {
    Drive(split.worlds, k);
    Drive(shared.worlds, k);
    split.worlds.Step(ha, &pool);
    shared.worlds.Step(hb, nullptr);
  }
  double moved = 0.0;
  for (int i = 0; i < 3; ++i) {
    RigidBodyState x, y;
    split.worlds.ReadTruth(i, &x);
    shared.worlds.ReadTruth(i, &y);
    EXPECT_TRUE(Same(x, y)) << i;
    moved = std::max(moved, (x.position_m - kApart[i]).norm());
  }
  EXPECT_GT(moved, 0.05);  // the inputs did act
  // The composed scene shows the same state either way.
  const mjModel* m = shared.worlds.scene_model();
  EXPECT_EQ(std::memcmp(split.worlds.scene_data()->qpos, shared.worlds.scene_data()->qpos, sizeof(mjtNum) * m->nq), 0);
  EXPECT_EQ(std::memcmp(split.worlds.scene_data()->xpos, shared.worlds.scene_data()->xpos, sizeof(mjtNum) * 3 * m->nbody), 0);
}

TEST(PhysicsWorldsAlone, TouchingCagesAreReportedAsAPairAndDistantOnesAreNot) {
  // uav1 and uav3 0.2 m apart (cages touch), uav2 far from both.
  const std::vector<Eigen::Vector3d> at = {{0, 0, 1.5}, {4, 0, 1.5}, {0.2, 0, 1.5}};
  for (const char* worlds : {"per_vehicle", "shared"}) {
    Built b(Team(at, worlds));
    Seen seen;
    b.worlds.Step(seen.Hooks(), nullptr);
    const auto& pairs = b.worlds.Collisions();
    ASSERT_FALSE(pairs.empty()) << worlds;
    for (const auto& [x, y] : pairs) {
      EXPECT_EQ(std::min(x, y), 0) << worlds;
      EXPECT_EQ(std::max(x, y), 2) << worlds;
    }
  }
  Built apart(Team(kApart, "per_vehicle"));
  Seen seen;
  apart.worlds.Step(seen.Hooks(), nullptr);
  EXPECT_TRUE(apart.worlds.Collisions().empty());
}

TEST(PhysicsWorldsAlone, ANonFiniteStateIsRecoveredReportedAndParkedWhileTheOthersStepOn) {
  for (const char* worlds : {"per_vehicle", "shared"}) {
    SCOPED_TRACE(worlds);
    // MuJoCo says what it found (and reset): in each world whose state went bad.
    testing::ExpectMujocoWarnings warned("Nan, Inf or huge value in Q");
    Built bad(Team(kApart, worlds)), ref(Team(kApart, worlds));
    Seen seen, ref_seen;
    const auto hooks = seen.Hooks(), ref_hooks = ref_seen.Hooks();
    for (int k = 0; k < 50; ++k) {
      Drive(bad.worlds, k);
      Drive(ref.worlds, k);
      if (k == 20) bad.worlds.data(1)->qvel[bad.worlds.ids(1).qvel_adr + 2] = std::numeric_limits<double>::quiet_NaN();
      bad.worlds.Step(hooks, nullptr);
      ref.worlds.Step(ref_hooks, nullptr);
    }
    ASSERT_EQ(seen.resets.size(), 1u) << worlds;
    EXPECT_EQ(seen.resets[0].first, 1) << worlds;
    EXPECT_EQ(seen.resets[0].second, bad.worlds.shared() ? 0 : 1) << worlds;
    EXPECT_TRUE(bad.worlds.removed(1));
    EXPECT_FALSE(bad.worlds.removed(0));
    RigidBodyState s;
    bad.worlds.ReadTruth(1, &s);
    EXPECT_TRUE(s.position_m.allFinite()) << worlds;
    EXPECT_EQ(s.position_m.z(), -PhysicsWorlds::kParkDepthM) << worlds;  // parked under the floor, at rest
    EXPECT_EQ(s.velocity_mps.norm(), 0.0) << worlds;
    for (int r = 0; r < 4; ++r) EXPECT_EQ(bad.worlds.ctrl(1, r), 0.0) << worlds;
    // The others flew on as if nothing had happened, bit for bit.
    for (int i : {0, 2}) {
      RigidBodyState x, y;
      bad.worlds.ReadTruth(i, &x);
      ref.worlds.ReadTruth(i, &y);
      EXPECT_TRUE(Same(x, y)) << worlds << " " << i;
    }
  }
}

}  // namespace
}  // namespace tacsim
