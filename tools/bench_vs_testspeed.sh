#!/usr/bin/env bash
# Our runner's overhead over bare MuJoCo stepping the composed scene of the same N vehicles
# (tacsim steps them in per-vehicle worlds unless `-- --set physics_worlds=shared`).
#   tools/bench_vs_testspeed.sh [SECONDS=20] [BUILD=build] [N=3] [RUNS=3] [-- tacsim run args...]
# Fair comparison: both keep the vehicles airborne, without ground contacts.
#  - tacsim: N hovering Qball-X4 on a grid 1.2 m apart starting at the cruise altitude (take-off
#    phase 0 s), the full loop (mocap model, PID cascade at 200 Hz, tactics, crash checks, 20 Hz
#    log to disk).
#  - mujoco-testspeed: the composed scene of the same scenario with gravity off, so the
#    uncontrolled vehicles float in place (same bodies, actuators, no contacts) for the same
#    number of physics steps, one thread, no control noise.
# Both are timed as whole processes (model loading, composing and logging included), best of
# RUNS taken one after another. Prints both wall times and the ratio.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-20}"
build="${2:-build}"
n="${3:-3}"
runs="${4:-3}"
shift $(($# < 4 ? $# : 4))
[[ "${1:-}" == "--" ]] && shift
tacsim="$build/tools/tacsim"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
world="$PWD/scenes/worlds/field.xml"
[[ "$n" -le 3 ]] && world="$PWD/scenes/worlds/lab_4x4.xml"
{
  echo "name: airborne_$n"
  echo "world: $world"
  echo "duration_s: $seconds"
  echo "flight: {altitude_m: 0.6, takeoff_s: 0}"
  echo "vehicle_defaults: {tactic: {type: hover}}"
  echo "vehicles:"
  side="$(awk -v n="$n" 'BEGIN {s = int(sqrt(n)); if (s * s < n) s++; print s}')"
  for ((i = 0; i < n; i++)); do
    awk -v i="$i" -v s="$side" -v n="$n" 'BEGIN {
      printf "  - {name: uav%d, position_m: [%.2f, %.2f, 0.6]}\n", i + 1, 1.2 * (i % s) - (n <= 3 ? 1 : 0), 1.2 * int(i / s)
    }'
  done
} > "$tmp/scene.yaml"
steps=$((seconds * 1000))
"$tacsim" compose "$tmp/scene.yaml" --out "$tmp/scene.xml" 2>/dev/null
sed -i -E 's|(<option[^>]*) gravity="[^"]*"|\1|; s|<option |<option gravity="0 0 0" |' "$tmp/scene.xml"
grep -q 'gravity="0 0 0"' "$tmp/scene.xml" || { echo "could not switch gravity off" >&2; exit 1; }
now() { date +%s.%N; }
best_ts=1e30 best_our=1e30 ts_step_ms=0
for ((r = 0; r < runs; r++)); do
  t0="$(now)"
  ts_out="$(mujoco-testspeed "$tmp/scene.xml" "$steps" 1 0 2>&1)" || { echo "$ts_out" >&2; exit 1; }
  t1="$(now)"
  "$tacsim" run "$tmp/scene.yaml" --out "$tmp/out" "$@" > "$tmp/run.txt" 2>&1 || { cat "$tmp/run.txt" >&2; exit 1; }
  t2="$(now)"
  read -r best_ts best_our < <(awk -v a="$t0" -v b="$t1" -v c="$t2" -v bt="$best_ts" -v bo="$best_our" \
    'BEGIN {x = b - a; y = c - b; print (x < bt ? x : bt), (y < bo ? y : bo)}')
  # testspeed's own "Time per step" (its stepping loop only), for MuJoCo's share.
  ts_step_ms="$(echo "$ts_out" | awk -F: '/Time per step/ {gsub(/[^0-9.e-]/, "", $2); print $2}')"
done
grep -q '"crashed": true' "$tmp/out/metrics.json" && echo "warning: a vehicle crashed" >&2
awk -v a="$best_our" -v b="$best_ts" -v n="$steps" -v v="$n" -v r="$runs" -v s="$ts_step_ms" 'BEGIN {
  printf "physics steps: %d (%d vehicles, airborne), best of %d whole-process runs\n", n, v, r
  printf "mujoco-testspeed: %.3f s (%.2f us/step; its stepping loop alone %.2f us/step)\n", b, 1e6 * b / n, 1000 * s
  printf "tacsim run:       %.3f s (%.2f us/step)\n", a, 1e6 * a / n
  printf "ratio tacsim/testspeed: %.2f (overhead %+.0f %%)\n", a / b, 100 * (a / b - 1)
}'
