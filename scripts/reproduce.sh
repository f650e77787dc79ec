#!/usr/bin/env bash
# Reproduces the paper's Section VI: the three simulation sweeps and the seven ETH/UCY sequences, for ST, ST-FE,
# WG, VO, DC and SIPP (100 trials a point, with the feasibility ceiling of every trial: --set ceiling=true),
# RRTConnect, RRTstar and STRRTstar (30 trials a point at a 0.02 s planning budget a cycle, SAMPLING_BUDGET
# overrides),
# and ST with the ground-truth future (oracle), all with the realtime deadline rule; then the figures and tables.
#
#   bash scripts/reproduce.sh [--quick] [--jobs N] [--seed S] [--out DIR] [--figures DIR]
#
# --seed: the trials' seed, 1 (the reproduction's) unless given; another seed is a fresh set of situations.
# --quick: 4 trials (2 for sampling planners) and two values per sweep: the CI check of the whole pipeline.
# Needs a built tool (build/benchmarks/stplan; STPLAN=path overrides) and /usr/bin/python3 with matplotlib.
set -euo pipefail
cd "$(dirname "$0")/.."

QUICK=0
JOBS=2
SEED=1
OUT=results/repro
FIGURES=""
while [ $# -gt 0 ]; do
    case "$1" in
        --quick) QUICK=1 ;;
        --jobs) JOBS="$2"; shift ;;
        --seed) SEED="$2"; shift ;;
        --out) OUT="$2"; shift ;;
        --figures) FIGURES="$2"; shift ;;
        *) echo "reproduce.sh: unknown argument $1" >&2; exit 2 ;;
    esac
    shift
done
FIGURES=${FIGURES:-$OUT/figures}
STPLAN=${STPLAN:-build/benchmarks/stplan}
[ -x "$STPLAN" ] || { echo "reproduce.sh: $STPLAN not found: build stplan first (scripts/run_main.sh does)" >&2; exit 2; }

DETERMINISTIC=${DETERMINISTIC:-ST,ST-FE,WG,VO,DC,SIPP}
SAMPLING=${SAMPLING:-RRTConnect,RRTstar,STRRTstar}
SAMPLING_BUDGET=${SAMPLING_BUDGET:-0.02}
if [ "$QUICK" = 1 ]; then
    TRIALS=4; SAMPLING_TRIALS=2
    SWEEPS=("obstacles=20,50" "safe_distance=0.2,0.4" "v_max=1.0,2.2")
    SEQUENCES="students003,biwi_hotel"
else
    TRIALS=100; SAMPLING_TRIALS=30
    SWEEPS=("obstacles=10,20,30,40,50,60" "safe_distance=0.1,0.2,0.3,0.4,0.5" "v_max=0.6,1.0,1.4,1.8,2.2,2.6")
    SEQUENCES="students001,students003,crowds_zara01,crowds_zara02,crowds_zara03,biwi_eth,biwi_hotel"
fi
mkdir -p "$OUT"
COMMON=(--seed "$SEED" --jobs "$JOBS" --set realtime=true)
started=$(date +%s)
run() {  # run NAME ARGS...: one stplan sweep into $OUT/NAME, logged
    local name=$1; shift
    echo "[$(( $(date +%s) - started )) s] $name: stplan $*" | tee -a "$OUT/commands.txt" >&2
    "$STPLAN" "$@" --out "$OUT/$name" > "$OUT/$name.table.txt" 2> "$OUT/$name.log"
    cat "$OUT/$name.table.txt"
}
: > "$OUT/commands.txt"
for sweep in "${SWEEPS[@]}"; do
    name=${sweep%%=*}
    run "sim_${name}" sweep --param "$sweep" --scenario sim --planner "$DETERMINISTIC" --trials "$TRIALS" \
        --set ceiling=true "${COMMON[@]}"
    run "sim_${name}_sampling" sweep --param "$sweep" --scenario sim --planner "$SAMPLING" \
        --trials "$SAMPLING_TRIALS" --set time_limit=$SAMPLING_BUDGET "${COMMON[@]}"
    run "sim_${name}_oracle" sweep --param "$sweep" --scenario sim --planner ST --trials "$TRIALS" \
        --set oracle=true "${COMMON[@]}"
done
run sequences sweep --param "scenario=$SEQUENCES" --planner "$DETERMINISTIC" --trials "$TRIALS" --set ceiling=true \
    "${COMMON[@]}"
run sequences_sampling sweep --param "scenario=$SEQUENCES" --planner "$SAMPLING" --trials "$SAMPLING_TRIALS" \
    --set time_limit=$SAMPLING_BUDGET "${COMMON[@]}"
run sequences_oracle sweep --param "scenario=$SEQUENCES" --planner ST --trials "$TRIALS" --set oracle=true \
    "${COMMON[@]}"

dirs=()
for d in "$OUT"/*/; do [ -f "$d/summary_full.csv" ] && dirs+=("${d%/}"); done
/usr/bin/python3 scripts/plot_results.py --out "$FIGURES" "${dirs[@]}"
/usr/bin/python3 scripts/results_tables.py "${dirs[@]}" > "$OUT/tables.md"
echo "reproduce.sh: done in $(( $(date +%s) - started )) s; tables in $OUT/tables.md, figures in $FIGURES" >&2
