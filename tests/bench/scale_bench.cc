// Scale: N = 1, 3, 10, 30, 100 vehicles, hovering (PID cascade only) and encircling a target
// (encircle_fl: FL + LMPC + separation rule, every vehicle broadcasting to every other, safety
// layer on), at 1 and 2 threads (the scenario's `threads`).
// Each iteration times one whole run of kSimSeconds; composing and compiling the scene is not
// timed. From the floor: 1 s take-off from z = 0, then the tactics. Airborne (BM_*Airborne): the
// vehicles start at the cruise altitude and the tactics start at once (no ground contacts).
// Rates are per wall second (UseRealTime: the thread pool's work is not on the benchmark
// thread's CPU clock). Counters: sim_s_per_wall_s (real-time factor) and wall_ms_per_sim_s;
// per_vehicle_us_per_sim_s shows whether the cost grows linearly in N (flat column = linear).
// Arguments: N, threads.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "controllers/registry.h"
#include "src/io/scenario.h"
#include "src/yaml/yaml_reader.h"
#include "src/sim/simulation.h"

namespace tacsim {
namespace {

constexpr double kSimSeconds = 4.0;

// N vehicles: hover on a square grid 1.2 m apart, or encircle on a circle of radius
// max(1.5, 1.2 N / 2 pi) m (1.2 m between neighbours) around a stationary target.
Scenario Compose(int n, bool encircle, bool airborne, int threads) {
  std::ostringstream y;
  const double radius = std::max(1.5, 1.2 * n / (2 * std::numbers::pi));
  y << "name: scale\nworld: worlds/field.xml\nduration_s: " << kSimSeconds << "\nseed: 1\n"
    << "threads: " << threads << "\n"
    << "flight: {altitude_m: 1.0, takeoff_s: " << (airborne ? 0 : 1) << "}\n";
  if (encircle) {
    y << "target: {motion: stationary, position_m: [0, 0, 0]}\n"
      << "vehicle_defaults: {tactic: {type: encircle_fl, params: {radius_m: " << radius
      << ", omega_radps: 0.1, gamma_per_s: 0.3}}}\n";
  } else {
    y << "vehicle_defaults: {tactic: {type: hover}}\n";
  }
  y << "vehicles:\n";
  const int side = static_cast<int>(std::ceil(std::sqrt(n)));
  for (int i = 0; i < n; ++i) {
    double x, yy;
    if (encircle) {
      const double a = 2 * std::numbers::pi * i / n;
      x = radius * std::cos(a);
      yy = radius * std::sin(a);
    } else {
      x = 1.2 * (i % side);
      yy = 1.2 * (i / side);
    }
    y << "  - {name: uav" << i + 1 << ", position_m: [" << x << ", " << yy << ", " << (airborne ? 1 : 0) << "]}\n";
  }
  const std::string file = std::string(TACSIM_SOURCE_DIR) + "/scenes/scale.yaml";
  return ParseScenario(LoadYamlString(y.str(), file), file);
}

void Run(benchmark::State& state, bool encircle, bool airborne) {
  const int n = static_cast<int>(state.range(0));
  const Scenario sc = Compose(n, encircle, airborne, static_cast<int>(state.range(1)));
  double sim_s = 0.0;
  for (auto _ : state) {
    state.PauseTiming();
    auto sim = std::make_unique<Simulation>(sc, MakeTactic);
    state.ResumeTiming();
    sim->Run();
    sim_s += sim->time_s();
    state.PauseTiming();
    sim.reset();
    state.ResumeTiming();
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
  state.counters["wall_ms_per_sim_s"] =
      benchmark::Counter(sim_s / 1000.0, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["per_vehicle_us_per_sim_s"] =
      benchmark::Counter(sim_s * n / 1e6, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_Hover(benchmark::State& state) { Run(state, false, false); }
void BM_Encircle(benchmark::State& state) { Run(state, true, false); }
void BM_HoverAirborne(benchmark::State& state) { Run(state, false, true); }
void BM_EncircleAirborne(benchmark::State& state) { Run(state, true, true); }

void Sizes(benchmark::internal::Benchmark* b) {
  for (int n : {1, 3, 10, 30, 100}) b->Args({n, 1});
  for (int n : {10, 100}) b->Args({n, 2});
  b->ArgNames({"n", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
}
void Large(benchmark::internal::Benchmark* b) {
  b->Args({100, 1})->Args({100, 2})->ArgNames({"n", "threads"})->Unit(benchmark::kMillisecond)->UseRealTime();
}

BENCHMARK(BM_Hover)->Apply(Sizes);
BENCHMARK(BM_Encircle)->Apply(Sizes);
BENCHMARK(BM_HoverAirborne)->Apply(Large);
BENCHMARK(BM_EncircleAirborne)->Apply(Large);

}  // namespace
}  // namespace tacsim
