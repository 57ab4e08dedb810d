#!/usr/bin/env bash
# Runs every benchmark program of BUILD/tests/bench once, so that none can rot unnoticed: each
# benchmark for one iteration (--benchmark_min_time=0), every argument set except the slowest
# ones of two programs, which run one smaller set each (render_bench: 640x360 only, it fixes its
# own 120 frames; scale_bench: 1 and 10 vehicles, the airborne cases at 100 on one thread), no
# timing assertions. A program that crashes, exits non-zero or reports
# an error (SkipWithError) fails the script. Figures from this run mean nothing: the
# performance table comes from tools/perf_table.sh.
#
#   tools/bench_smoke.sh [BUILD]      (default build)
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
shopt -s nullglob
benches=("$build"/tests/bench/*_bench)
((${#benches[@]} > 0)) || { echo "bench_smoke: no benchmarks in $build/tests/bench (build with TACSIM_BUILD_BENCH=ON)" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for b in "${benches[@]}"; do
  name=$(basename "$b")
  start=$(date +%s)
  filter=.
  case "$name" in
    render_bench) filter='/640/' ;;
    scale_bench) filter='/n:(1|10)/|Airborne/n:100/threads:1' ;;
  esac
  if ! "$b" --benchmark_filter="$filter" --benchmark_min_time=0 --benchmark_format=json --benchmark_out="$out/$name.json" >"$out/$name.log" 2>&1; then
    cat "$out/$name.log" >&2
    echo "bench_smoke: $name failed" >&2
    exit 1
  fi
  n=$(jq '.benchmarks | length' "$out/$name.json")
  errors=$(jq '[.benchmarks[] | select(.error_occurred == true)] | length' "$out/$name.json")
  if [ "$n" -eq 0 ] || [ "$errors" -ne 0 ]; then
    jq -r '.benchmarks[] | select(.error_occurred == true) | .name + ": " + .error_message' "$out/$name.json" >&2
    echo "bench_smoke: $name ran $n benchmarks, $errors with an error" >&2
    exit 1
  fi
  echo "bench_smoke: $name: $n benchmarks ran ($(( $(date +%s) - start )) s)"
done
