#!/usr/bin/env bash
# Checks a ctest JUnit report (ctest --output-junit FILE) so that a green ctest cannot hide tests
# that did not run: fails if any test was skipped or not run, except those named by --allow-skip
# (a regular expression over test names, for skips that are the design, each stated where the
# caller passes it), and if any test named by --require (a regular expression) is missing or did
# not pass.
#
#   tools/ctest_ran.sh REPORT.xml [--require REGEX]... [--allow-skip REGEX]...
#
# Used by .ci/run after tools/test.sh and tools/sanitize.sh.
set -euo pipefail
report="${1:?usage: ctest_ran.sh REPORT.xml [--require REGEX]... [--allow-skip REGEX]...}"
shift
require=()
allow=()
while [ $# -gt 0 ]; do
  case "$1" in
    --require) require+=("$2"); shift 2 ;;
    --allow-skip) allow+=("$2"); shift 2 ;;
    *) echo "ctest_ran: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
[ -s "$report" ] || { echo "ctest_ran: no report at $report (did ctest run?)" >&2; exit 1; }

# One line per test case: NAME<TAB>STATUS. CTest writes <testcase name=".." status="run|fail|
# notrun|disabled">, with a <skipped> child for a skip (SKIP_RETURN_CODE, SKIP_REGULAR_EXPRESSION).
cases=$(awk '
  /<testcase / {
    name = $0; sub(/.*<testcase [^>]*name="/, "", name); sub(/".*/, "", name)
    status = $0; if (status ~ /status="/) { sub(/.*status="/, "", status); sub(/".*/, "", status) } else status = "run"
    if ($0 ~ /\/>[[:space:]]*$/) { print name "\t" status; name = ""; next }
    open = 1; next
  }
  open && /<skipped/ { status = "skipped" }
  open && /<failure/ { if (status == "run") status = "fail" }
  open && /<\/testcase>/ { print name "\t" status; open = 0 }
' "$report")
[ -n "$cases" ] || { echo "ctest_ran: $report lists no tests" >&2; exit 1; }

status=0
total=$(printf '%s\n' "$cases" | wc -l)
while IFS=$'\t' read -r name st; do
  [ "$st" = run ] && continue
  if [ "$st" = fail ]; then
    echo "ctest_ran: FAILED: $name" >&2
    status=1
    continue
  fi
  allowed=0
  for a in "${allow[@]}"; do [[ "$name" =~ $a ]] && allowed=1; done
  if [ $allowed = 1 ]; then
    echo "ctest_ran: skipped as designed: $name"
  else
    echo "ctest_ran: NOT RUN ($st): $name" >&2
    status=1
  fi
done <<<"$cases"
for r in "${require[@]}"; do
  if ! printf '%s\n' "$cases" | awk -F'\t' -v re="$r" '$1 ~ re && $2 == "run" { found = 1 } END { exit !found }'; then
    echo "ctest_ran: required test matching '$r' did not run and pass" >&2
    status=1
  fi
done
[ $status = 0 ] && echo "ctest_ran: $total tests in $(basename "$report"), every one ran"
exit $status
