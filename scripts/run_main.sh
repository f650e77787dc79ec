#!/usr/bin/env bash
# Installs the dependencies, builds stplan and runs the main job: a closed-loop
# evaluation on the embedded default scenario (the paper's 10 m x 10 m simulation).
# Extra arguments are passed to `stplan eval` and override the defaults.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
BUILD_DIR=${STPLAN_BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD_DIR" -j2 --target stplan
"$BUILD_DIR/benchmarks/stplan" eval --scenario sim --planner ST,ST-FE,WG,VO,DC --trials 20 --seed 1 --jobs 2 --out results/main "$@"
/usr/bin/python3 scripts/plot_eval.py results/main
