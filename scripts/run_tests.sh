#!/usr/bin/env bash
# Installs the dependencies, builds stplan with its tests and runs them under ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
BUILD_DIR=${STPLAN_BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DSTPLAN_BUILD_TESTS=ON -DSTPLAN_WARNINGS_AS_ERRORS=ON
cmake --build "$BUILD_DIR" -j2
ctest --test-dir "$BUILD_DIR" --output-on-failure -j2
