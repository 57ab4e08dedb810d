#!/usr/bin/env bash
# Installs the dependencies, builds tacsim and runs the whole test suite with ctest (its JUnit
# report in build/ctest-junit.xml: .ci/run checks that every test ran).
set -euo pipefail
cd "$(dirname "$0")/.."
source tools/deps.sh
tacsim_install_deps
tacsim_build build
cd build
ctest --output-on-failure -j"$(nproc)" --timeout 900 --output-junit ctest-junit.xml
