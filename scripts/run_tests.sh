#!/usr/bin/env bash
# Installs the dependencies, then builds and runs the test suite twice under ctest: a Release build, and the same
# suite built with AddressSanitizer, UndefinedBehaviorSanitizer and float-cast-overflow (cmake -DSTPLAN_SANITIZE=ON;
# the runtimes' options and suppressions are in tests/sanitizers/SanitizerDefaults.cpp). Both must pass.
# STPLAN_BUILD_DIR and STPLAN_SANITIZE_BUILD_DIR name the build folders (build/, build-sanitize/);
# STPLAN_SANITIZERS=0 runs the Release suite alone. A third stage builds the Release suite against OMPL 2.0.2 when its
# release archive is at ../shared/third_party/ompl-2.0.2.tar.xz (beside the clone): scripts/build_ompl.sh builds that
# OMPL once into ~/.cache/stplan, and build-ompl2/ (STPLAN_OMPL2_BUILD_DIR) is configured against it. Without the
# archive the stage says so and is skipped; STPLAN_OMPL2=0 skips it.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh

stage() { echo "run_tests: $1 ($(( SECONDS - stage_start )) s)"; stage_start=$SECONDS; }
stage_start=$SECONDS

BUILD_DIR=${STPLAN_BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DSTPLAN_BUILD_TESTS=ON -DSTPLAN_WARNINGS_AS_ERRORS=ON
cmake --build "$BUILD_DIR" -j2
ctest --test-dir "$BUILD_DIR" --output-on-failure -j2
stage "Release suite passed"

if [ "${STPLAN_SANITIZERS:-1}" != "0" ]; then
    # -O1 -g1: half the compile time of -O2 -g under the sanitizers, with line numbers in every report.
    SANITIZE_DIR=${STPLAN_SANITIZE_BUILD_DIR:-build-sanitize}
    cmake -S . -B "$SANITIZE_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1 -DNDEBUG" \
        -DSTPLAN_BUILD_TESTS=ON -DSTPLAN_WARNINGS_AS_ERRORS=ON -DSTPLAN_SANITIZE=ON
    cmake --build "$SANITIZE_DIR" -j2
    ctest --test-dir "$SANITIZE_DIR" --output-on-failure -j2
    stage "sanitizer suite (ASan + UBSan) passed"
fi

OMPL2_ARCHIVE=../shared/third_party/ompl-2.0.2.tar.xz
if [ "${STPLAN_OMPL2:-1}" = "0" ]; then
    echo "run_tests: OMPL 2.0.2 stage skipped (STPLAN_OMPL2=0)"
elif [ ! -f "$OMPL2_ARCHIVE" ]; then
    echo "run_tests: OMPL 2.0.2 stage skipped: no release archive at $OMPL2_ARCHIVE"
else
    OMPL2_PREFIX=$(bash scripts/build_ompl.sh "$OMPL2_ARCHIVE" | tail -n 1)
    stage "OMPL 2.0.2 ready in $OMPL2_PREFIX"
    OMPL2_DIR=${STPLAN_OMPL2_BUILD_DIR:-build-ompl2}
    cmake -S . -B "$OMPL2_DIR" -DCMAKE_BUILD_TYPE=Release -DSTPLAN_BUILD_TESTS=ON -DSTPLAN_WARNINGS_AS_ERRORS=ON \
        "-DCMAKE_PREFIX_PATH=$OMPL2_PREFIX"
    cmake --build "$OMPL2_DIR" -j2
    ctest --test-dir "$OMPL2_DIR" --output-on-failure -j2
    stage "Release suite against OMPL 2.0.2 passed"
fi
