// Cost of the safety layer per vehicle per tick (src/safety): a team of N vehicles on a jittered
// grid 2.5 m apart (the thesis' field spacing), each flying at 0.5 m/s in a random direction, each
// knowing every other's prediction. One iteration filters one vehicle's setpoint (round robin
// over the team); BM_Candidates is the neighbour search alone, BM_AllPairsScan what it replaces.
// Every fourth vehicle's setpoint points at a neighbour, so about a quarter of the ticks solve a QP.
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "src/safety/neighbour_table.h"
#include "src/safety/safety_filter.h"

namespace tacsim {
namespace {

struct Team {
  SafetyConfig config;
  std::vector<Eigen::Vector3d> pos, vel;
  std::vector<PositionSetpoint> setpoints;
  std::vector<std::unique_ptr<SafetyFilter>> filters;
  std::vector<std::unique_ptr<NeighbourTable>> tables;
  std::vector<std::string> names;
  StaticObstacles obstacles;

  explicit Team(int n) {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const int side = static_cast<int>(std::ceil(std::sqrt(n)));
    for (int i = 0; i < n; ++i) {
      pos.emplace_back(2.5 * (i % side) + 0.3 * u(rng), 2.5 * (i / side) + 0.3 * u(rng), 1.0);
      const double a = M_PI * u(rng);
      vel.emplace_back(0.5 * std::cos(a), 0.5 * std::sin(a), 0.0);
      names.push_back(std::string("v").append(std::to_string(i)));  // GCC 12 -Wrestrict false positive on "v" + ...
    }
    for (int i = 0; i < n; ++i) {
      PositionSetpoint s;
      // Every fourth one heads for its neighbour's place: a conflict.
      const int target = (i % 4 == 0 && i + 1 < n) ? i + 1 : i;
      s.position_m = target == i ? Eigen::Vector3d(pos[i] + 2.0 * vel[i]) : pos[target];
      setpoints.push_back(s);
      filters.push_back(std::make_unique<SafetyFilter>(config, PlantModel{}, i));
    }
    for (int i = 0; i < n; ++i) {
      tables.push_back(std::make_unique<NeighbourTable>(n, config.radius_m + config.max_stale_margin_m));
      for (int j = 0; j < n; ++j) {
        if (j != i) tables[i]->Offer(j, filters[j]->Predict(0.0, pos[j], vel[j], setpoints[j]));
      }
    }
  }
};

void BM_SafetyFilterPerVehicle(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Team team(n);
  int i = 0;
  long deflected = 0, ticks = 0;
  for (auto _ : state) {
    const SafetyResult r = team.filters[i]->Filter(0.05, team.pos[i], team.vel[i], team.setpoints[i],
                                                   *team.tables[i], team.obstacles, team.names);
    benchmark::DoNotOptimize(r.setpoint.position_m.data());
    deflected += r.deflected;
    ++ticks;
    i = (i + 1) % n;
  }
  state.counters["deflected_share"] = static_cast<double>(deflected) / ticks;
}
BENCHMARK(BM_SafetyFilterPerVehicle)->Arg(10)->Arg(100)->Arg(1000);

void BM_Candidates(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Team team(n);
  std::vector<int> c;
  int i = 0;
  long found = 0, ticks = 0;
  for (auto _ : state) {
    team.tables[i]->Candidates(team.pos[i].head<2>(), 2.0 + team.config.radius_m + team.config.max_stale_margin_m, &c);
    benchmark::DoNotOptimize(c.data());
    found += static_cast<long>(c.size());
    ++ticks;
    i = (i + 1) % n;
  }
  state.counters["candidates"] = static_cast<double>(found) / ticks;
}
BENCHMARK(BM_Candidates)->Arg(10)->Arg(100)->Arg(1000);

// What the grid replaces: every held prediction tested against the query range.
void BM_AllPairsScan(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  Team team(n);
  std::vector<int> c;
  int i = 0;
  for (auto _ : state) {
    c.clear();
    const double range = 2.0 + team.config.radius_m + team.config.max_stale_margin_m;
    for (int j = 0; j < n; ++j) {
      const PredictedTrajectory* p = team.tables[i]->Get(j);
      if (p && (p->position_m.front() - team.pos[i]).head<2>().norm() <= range + team.tables[i]->Reach(j)) c.push_back(j);
    }
    benchmark::DoNotOptimize(c.data());
    i = (i + 1) % n;
  }
}
BENCHMARK(BM_AllPairsScan)->Arg(10)->Arg(100)->Arg(1000);

}  // namespace
}  // namespace tacsim
