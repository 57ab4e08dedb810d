#!/usr/bin/env bash
# ThreadSanitizer check of the runner's thread pool and parallel per-vehicle work: a
# -DTACSIM_TSAN=ON build (Release) of only what it needs (the tacsim binary and the
# tests/sim program) into build-tsan/, then
#   1. the thread tests (tests/sim/threads_test.cc: a 16-vehicle team at 1, 2 and 3 threads, the
#      team-size threshold, the pool's own tests);
#   2. a short flight of a 20-vehicle team (encircling a moving target over a radio with latency,
#      so the tactic ticks run on the pool too; safety layer and aero on) at --threads 2.
# Any data race TSan reports fails the script (halt_on_error). MuJoCo itself is not instrumented:
# races inside libmujoco would not be seen, but each vehicle steps its own mjData.
#
#   tools/tsan.sh            (environment: TACSIM_JOBS build jobs, default nproc)
set -euo pipefail
cd "$(dirname "$0")/.."
source tools/deps.sh
tacsim_install_deps
jobs="${TACSIM_JOBS:-$(nproc)}"
cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=Release -DTACSIM_TSAN=ON -DTACSIM_BUILD_BENCH=OFF >/dev/null
cmake --build build-tsan -j"$jobs" --target tacsim sim_test
export TSAN_OPTIONS="halt_on_error=1 exitcode=66 second_deadlock_stack=1"

echo "tsan: thread tests"
build-tsan/tests/sim_test --gtest_filter='ThreadsTest.*'

echo "tsan: 20 vehicles, 3 s, --threads 2"
team=build-tsan/tsan_team.yaml
{
  echo "name: tsan_team"
  echo "world: $PWD/scenes/worlds/field.xml"
  echo "duration_s: 3"
  echo "seed: 2"
  echo "flight: {altitude_m: 1.0, takeoff_s: 1}"
  echo "target: {motion: line, position_m: [0, 0, 0], velocity_mps: [0.1, 0, 0]}"
  echo "comms: {latency_s: 0.05, loss_prob: 0.1}"
  echo "aero: {}"
  echo "vehicle_defaults: {tactic: {type: encircle_fl, params: {radius_m: 2.5, omega_radps: 0.3}}}"
  echo "vehicles:"
  for i in $(seq 0 19); do
    awk -v i="$i" 'BEGIN { a = 2 * 3.14159265358979 * i / 20
      printf "  - {name: uav%d, position_m: [%.4f, %.4f, 0]}\n", i + 1, 2.8 * cos(a), 2.8 * sin(a) }'
  done
} >"$team"
rm -rf build-tsan/tsan_run
build-tsan/tools/tacsim run "$team" --threads 2 --out build-tsan/tsan_run
echo "tsan: clean"
