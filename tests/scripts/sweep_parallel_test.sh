#!/usr/bin/env bash
# scripts/sweep_parallel.sh end to end: a small sweep (3 obstacle counts x 3 planners x 5 trials) run once as one
# process and once as 4 shards under GNU parallel, merged; every file of the single run must be equal in the merge,
# cell by cell, except the timing columns (those whose name ends in _ms; for those only the number of values must
# agree). Then a resume after a lost shard, a refused --out, a failed shard's message and the corrected rerun.
#
#   bash tests/scripts/sweep_parallel_test.sh [STPLAN] [WORK_DIR]
#
# STPLAN: the stplan binary ($STPLAN, else build/benchmarks/stplan). WORK_DIR (emptied first; default a temporary
# folder) keeps the outputs for a look after a failure. realtime=false and a 5 s planning budget keep the trials
# deterministic on a loaded machine: no planner's call comes near the budget, so only the timings differ.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../.." && pwd)
STPLAN=${1:-${STPLAN:-$ROOT/build/benchmarks/stplan}}
WORK=${2:-$(mktemp -d "${TMPDIR:-/tmp}/sweep_parallel_test.XXXXXX")}
fail() { echo "sweep_parallel_test: FAIL: $*" >&2; exit 1; }

command -v parallel > /dev/null && parallel --version < /dev/null 2> /dev/null | grep -q '^GNU parallel' ||
    fail "GNU parallel is not installed: 'sudo apt-get install parallel' (bash scripts/install_deps.sh installs it)"
[ -x "$STPLAN" ] || fail "$STPLAN: no stplan binary (build it, or pass its path as the first argument)"
rm -rf "$WORK"
mkdir -p "$WORK"

SWEEP=(--param obstacles=10,30,50 --scenario sim --planner ST,DC,WG --trials 5 --seed 1
       --set realtime=false --set time_limit=5)
"$STPLAN" sweep "${SWEEP[@]}" --out "$WORK/single" > "$WORK/single.table.txt" 2> "$WORK/single.log" ||
    fail "the single run failed: $(tail -n 1 "$WORK/single.log")"
bash "$ROOT/scripts/sweep_parallel.sh" --stplan "$STPLAN" --shards 4 --out "$WORK/parallel" "${SWEEP[@]}" \
    > "$WORK/parallel.table.txt" 2> "$WORK/parallel.log" ||
    fail "sweep_parallel.sh failed: $(tail -n 1 "$WORK/parallel.log")"

# same_csv FILE: the single run's and the merge's FILE, row by row and column by column (found by the header's
# names), timing columns (*_ms) compared by their number of values only. Names the file, row and column.
same_csv() {
    awk -F, -v file="$1" '
        NR == FNR { a[FNR] = $0; na = FNR; next }
        { b[FNR] = $0; nb = FNR }
        END {
            if ((a[1] "") != (b[1] "")) { printf "%s: the headers differ:\n  single run: %s\n  merge:      %s\n", file, a[1], b[1]; exit 1 }
            if (na != nb) { printf "%s: the single run has %d rows, the merge %d\n", file, na - 1, nb - 1; exit 1 }
            columns = split(a[1], name, ",")
            for (r = 2; r <= na; r++) {
                if (split(a[r], x, ",") != columns || split(b[r], y, ",") != columns) {
                    printf "%s: row %d (line %d): not %d fields\n", file, r - 1, r, columns; exit 1 }
                for (c = 1; c <= columns; c++) {
                    if (name[c] ~ /_ms$/) {
                        if (split(x[c], u, " ") != split(y[c], v, " ")) {
                            printf "%s: row %d (line %d), timing column %s: %d values in the single run, %d in the merge\n",
                                   file, r - 1, r, name[c], split(x[c], u, " "), split(y[c], v, " "); differences++ }
                    } else if ((x[c] "") != (y[c] "")) {  # as text: "-0.000000" is not "0.000000"
                        printf "%s: row %d (line %d), column %s: single run %s, merge %s\n", file, r - 1, r, name[c], x[c], y[c]
                        differences++ }
                    if (differences >= 5) exit 1
                }
            }
            exit differences > 0
        }' "$WORK/single/$1" "$2/$1"
}
# compare DIR: every file of the single run is in DIR and equal up to the timing columns; DIR has no other
# outputs of stplan's (its shards/, logs/ and sweep_parallel.args are the script's).
compare() {
    local dir=$1 f
    for f in "$WORK/single"/*; do
        f=$(basename "$f")
        [ -f "$dir/$f" ] || fail "$dir/$f: missing (the single run wrote $f)"
        case "$f" in
            *.csv) same_csv "$f" "$dir" >&2 || fail "$dir/$f differs from $WORK/single/$f beyond the timing columns" ;;
            *) cmp -s "$WORK/single/$f" "$dir/$f" ||
                   fail "$dir/$f differs from $WORK/single/$f: $(diff "$WORK/single/$f" "$dir/$f" | sed -n 2p)" ;;
        esac
    done
    for f in "$dir"/*; do
        f=$(basename "$f")
        case "$f" in shards|logs|sweep_parallel.args) continue ;; esac
        [ -e "$WORK/single/$f" ] || fail "$dir/$f: not a file of the single run"
    done
}
compare "$WORK/parallel"
[ "$(grep -c . "$WORK/parallel/runs.csv")" = 46 ] || fail "$WORK/parallel/runs.csv: not 45 trials"
echo "sweep_parallel_test: 4 shards merged equal the single run up to the timing columns"

# Run again after losing a shard: only that shard runs, and the merge is again the single run's.
rm -rf "$WORK/parallel/shards/2"
bash "$ROOT/scripts/sweep_parallel.sh" --stplan "$STPLAN" --shards 4 --out "$WORK/parallel" "${SWEEP[@]}" \
    > /dev/null 2> "$WORK/resume.log" || fail "the resumed run failed: $(tail -n 1 "$WORK/resume.log")"
grep -q 'running 1 of 4 shards' "$WORK/resume.log" || fail "the resumed run did not rerun exactly one shard"
compare "$WORK/parallel"

# Another sweep into the same folder is refused, naming --out; a failing shard is named with stplan's reason.
status=0
bash "$ROOT/scripts/sweep_parallel.sh" --stplan "$STPLAN" --shards 3 --out "$WORK/parallel" "${SWEEP[@]}" \
    > /dev/null 2> "$WORK/refused.log" || status=$?
[ "$status" = 2 ] && grep -q -- '--out .*holds shards of another sweep' "$WORK/refused.log" ||
    fail "another shard count into the same --out: expected exit 2 naming --out, got $status: $(cat "$WORK/refused.log")"
status=0
bash "$ROOT/scripts/sweep_parallel.sh" --stplan "$STPLAN" --shards 2 --out "$WORK/bad" \
    --param obstacles=10 --scenario sim --planner NoSuchPlanner --trials 2 --seed 1 > /dev/null 2> "$WORK/bad.log" ||
    status=$?
[ "$status" = 2 ] && grep -q 'shards 0,1 of 2 failed (exit 2): stplan: --planner NoSuchPlanner' "$WORK/bad.log" ||
    fail "a bad --planner: expected exit 2 naming each shard and stplan's reason, got $status: $(cat "$WORK/bad.log")"
# A folder that holds no finished shard may take the corrected command.
bash "$ROOT/scripts/sweep_parallel.sh" --stplan "$STPLAN" --shards 2 --out "$WORK/bad" \
    --param obstacles=10 --scenario sim --planner DC --trials 2 --seed 1 > /dev/null 2> "$WORK/fixed.log" ||
    fail "the corrected command into the failed run's --out: $(tail -n 1 "$WORK/fixed.log")"
if [ -n "${2:-}" ]; then
    echo "sweep_parallel_test: passed (outputs in $WORK)"
else
    rm -rf "$WORK"
    echo "sweep_parallel_test: passed"
fi
