#!/usr/bin/env bash
# Runs one `stplan sweep` as N shards (`--shard i/N`) under GNU parallel, on this machine's cores or on many hosts,
# then `stplan merge`s them: DIR gets the files of the single run (up to the timing columns; docs/PARALLEL.md).
#
#   bash scripts/sweep_parallel.sh [--shards N] [--concurrent J] [--stplan PATH] [--sshloginfile FILE] --out DIR
#                                  [--] SWEEP_ARGS...
#
# SWEEP_ARGS are stplan sweep's options (--param, --scenario, --planner, --trials, --seed, --set, --jobs), passed
# to every shard unchanged; --shard is the script's to set. Options:
#   --out DIR             the merged files go into DIR; shard i into DIR/shards/i, its stdout and stderr into
#                         DIR/logs/shard_i/, GNU parallel's job log into DIR/logs/joblog.
#   --shards N            1-10000 shards; default: the number of cores here (nproc). Needed with --sshloginfile.
#   --concurrent J        shards running at once on each host (GNU parallel's -j); default: one per core.
#   --stplan PATH         the stplan binary; default $STPLAN, else build/benchmarks/stplan of this checkout.
#   --sshloginfile FILE   GNU parallel's list of hosts (":" is this machine). Every host must have the binary,
#                         its libraries, the data (STPLAN_DATA_DIR, forwarded when set) and DIR at the same
#                         absolute path, e.g. on a shared file system; jobs start in the same working folder.
# Safe to run again: a second run with the same shard count and SWEEP_ARGS resumes, rerunning only the shards
# without a finished folder (stplan writes a folder whole or not at all) and merging again. A non-empty DIR that
# holds shards of another sweep (DIR/sweep_parallel.args differs) or no sweep_parallel.sh run is refused.
# Exit: 0 merged; 2 bad arguments (or every failed shard exited 2: bad sweep options); 1 a shard or the merge failed
# (each failed shard is named with its last line of stderr).
set -euo pipefail

NAME=sweep_parallel.sh
die() { echo "$NAME: $*" >&2; exit 2; }
ROOT=$(cd "$(dirname "$0")/.." && pwd)

SHARDS=""
CONCURRENT=""
STPLAN=${STPLAN:-$ROOT/build/benchmarks/stplan}
SSHLOGINFILE=""
OUT=""
SWEEP_ARGS=()
needs_value() { [ "$2" -ge 2 ] || die "$1: needs a value"; }
while [ $# -gt 0 ]; do
    case "$1" in
        -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d' | sed 's/^# \{0,1\}//'; exit 0 ;;
        --shards) needs_value "$1" $#; SHARDS=$2; shift ;;
        --concurrent) needs_value "$1" $#; CONCURRENT=$2; shift ;;
        --stplan) needs_value "$1" $#; STPLAN=$2; shift ;;
        --sshloginfile) needs_value "$1" $#; SSHLOGINFILE=$2; shift ;;
        --out) needs_value "$1" $#; OUT=$2; shift ;;
        --shard) die "--shard: the script sets each shard's --shard i/N; give --shards N" ;;
        --) shift
            for a in "$@"; do
                case "$a" in
                    --out|--shard) die "$a after --: give the script's --out DIR (and --shards N) before --" ;;
                esac
            done
            SWEEP_ARGS+=("$@"); break ;;
        --*) needs_value "$1" $#; SWEEP_ARGS+=("$1" "$2"); shift ;;  # every stplan sweep option takes a value
        *) die "$1: unexpected argument (stplan sweep's options are --name value pairs; see --help)" ;;
    esac
    shift
done

[ -n "$OUT" ] || die "--out DIR: missing (the folder of the merged files; see --help)"
[ ${#SWEEP_ARGS[@]} -gt 0 ] || die "no stplan sweep options given (--param, --planner, --trials, --seed, ...)"
is_count() { [[ "$1" =~ ^[1-9][0-9]{0,4}$ ]] && [ "$1" -le "$2" ]; }
if [ -z "$SHARDS" ]; then
    [ -z "$SSHLOGINFILE" ] || die "--shards N: needed with --sshloginfile (e.g. the total number of cores)"
    SHARDS=$(nproc)
fi
is_count "$SHARDS" 10000 || die "--shards $SHARDS: must be a whole number in [1, 10000]"
[ -z "$CONCURRENT" ] || is_count "$CONCURRENT" 10000 || die "--concurrent $CONCURRENT: must be a whole number in [1, 10000]"
if [ -n "$SSHLOGINFILE" ]; then
    [ -f "$SSHLOGINFILE" ] && [ -r "$SSHLOGINFILE" ] || die "--sshloginfile $SSHLOGINFILE: not a readable file"
    SSHLOGINFILE=$(realpath "$SSHLOGINFILE")
fi
case "$STPLAN" in */*) ;; *) STPLAN=$(command -v "$STPLAN" || echo "$STPLAN") ;; esac
[ -f "$STPLAN" ] && [ -x "$STPLAN" ] || die "--stplan $STPLAN: not an executable file (build stplan first: scripts/run_main.sh does)"
STPLAN=$(realpath "$STPLAN")
command -v parallel > /dev/null ||
    die "GNU parallel not found: install it with 'apt-get install parallel' (scripts/install_deps.sh does)"
parallel --version 2> /dev/null < /dev/null | grep -q '^GNU parallel' ||
    die "$(command -v parallel) is not GNU parallel (moreutils' parallel?): install Debian's 'parallel' package"

OUT=$(realpath -m "$OUT")
SHARD_DIR=$OUT/shards
LOG_DIR=$OUT/logs
ARGS_FILE=$OUT/sweep_parallel.args
[ ! -e "$OUT" ] || [ -d "$OUT" ] || die "--out $OUT: exists and is not a folder"
args_text=$(printf 'shards=%s\n' "$SHARDS"; printf '%s\n' "${SWEEP_ARGS[@]}")
if [ -d "$OUT" ] && [ -n "$(ls -A "$OUT")" ]; then
    [ -f "$ARGS_FILE" ] ||
        die "--out $OUT: not empty and not a sweep_parallel.sh folder (no sweep_parallel.args); choose another"
fi
mkdir -p "$SHARD_DIR" "$LOG_DIR" || die "--out $OUT: cannot create the folder"
exec 9> "$OUT/.sweep_parallel.lock"
flock -n 9 || die "--out $OUT: another sweep_parallel.sh is running on it"
if [ ! -f "$ARGS_FILE" ] || [ "$(cat "$ARGS_FILE")" != "$args_text" ]; then
    # Another sweep's folder may be reused only while it holds no result (say, after every shard failed on a typo).
    if [ -f "$ARGS_FILE" ] && compgen -G "$SHARD_DIR/*/batch.info" > /dev/null; then
        die "--out $OUT: holds shards of another sweep or shard count (see $ARGS_FILE); choose another folder or remove it"
    fi
    rm -rf "$SHARD_DIR" "$LOG_DIR" && mkdir -p "$SHARD_DIR" "$LOG_DIR" || die "--out $OUT: cannot create the folder"
    printf '%s\n' "$args_text" > "$ARGS_FILE" || die "--out $OUT: cannot write $ARGS_FILE"
fi

finished() { [ -f "$SHARD_DIR/$1/batch.info" ] && [ -f "$SHARD_DIR/$1/runs_detail.csv" ]; }
pending=()
for ((i = 0; i < SHARDS; i++)); do
    if ! finished "$i"; then
        pending+=("$i")
        rm -rf "${SHARD_DIR:?}/$i" "$SHARD_DIR/$i".partial-* "$LOG_DIR/shard_$i"  # a stopped run's leftovers
    fi
done

started=$SECONDS
if [ ${#pending[@]} -gt 0 ]; then
    echo "$NAME: running ${#pending[@]} of $SHARDS shards with GNU parallel into $SHARD_DIR" \
         "($(( SHARDS - ${#pending[@]} )) finished before)" >&2
    PARALLEL_OPTIONS=(--will-cite --quote -I '{shard}' --joblog "$LOG_DIR/joblog" --results "$LOG_DIR/shard_{shard}/")
    [ -z "$CONCURRENT" ] || PARALLEL_OPTIONS+=(-j "$CONCURRENT")
    if [ -n "$SSHLOGINFILE" ]; then
        PARALLEL_OPTIONS+=(--sshloginfile "$SSHLOGINFILE" --workdir .)
        for v in STPLAN_DATA_DIR LD_LIBRARY_PATH; do [ -z "${!v:-}" ] || PARALLEL_OPTIONS+=(--env "$v"); done
    fi
    [ ! -t 2 ] || PARALLEL_OPTIONS+=(--bar)
    status=0
    rm -f "$LOG_DIR/joblog"
    parallel "${PARALLEL_OPTIONS[@]}" \
        "$STPLAN" sweep "${SWEEP_ARGS[@]}" --shard "{shard}/$SHARDS" --out "$SHARD_DIR/{shard}" \
        ::: "${pending[@]}" < /dev/null || status=$?
    # The job log's lines: Seq Host Starttime JobRuntime Send Receive Exitval Signal Command; Seq k is pending[k-1].
    declare -A exit_of=()
    if [ -f "$LOG_DIR/joblog" ]; then
        while IFS=$'\t' read -r seq _ _ _ _ _ exitval signal _; do
            [[ "$seq" =~ ^[0-9]+$ ]] && [ "$seq" -ge 1 ] && [ "$seq" -le ${#pending[@]} ] || continue
            exit_of[${pending[seq - 1]}]="exit $exitval$([ "$signal" = 0 ] || echo ", signal $signal")"
        done < "$LOG_DIR/joblog"
    fi
    # The failed shards, grouped by how they ended and their last line of stderr (bad options fail every shard alike).
    failed=0
    only_bad_input=1
    declare -A shards_of=()
    reasons=()
    for i in "${pending[@]}"; do
        finished "$i" && continue
        failed=$((failed + 1))
        how=${exit_of[$i]:-not run}
        [ "$how" = "exit 2" ] || only_bad_input=0
        last=""
        [ ! -f "$LOG_DIR/shard_$i/stderr" ] || last=$(tr '\r' '\n' < "$LOG_DIR/shard_$i/stderr" | grep -v '^ *$' | tail -n 1)
        reason="($how): ${last:-no output}"
        [ -n "${shards_of[$reason]:-}" ] || reasons+=("$reason")
        shards_of[$reason]+=" $i"
    done
    if [ "$failed" -gt 0 ]; then
        for reason in "${reasons[@]}"; do
            read -r -a list <<< "${shards_of[$reason]}"
            if [ ${#list[@]} = 1 ]; then
                echo "$NAME: shard ${list[0]}/$SHARDS failed $reason; log: $LOG_DIR/shard_${list[0]}/stderr" >&2
            else
                shown=$(printf '%s,' "${list[@]:0:10}"); shown=${shown%,}
                [ ${#list[@]} -le 10 ] || shown="$shown,... (${#list[@]} shards)"
                echo "$NAME: shards $shown of $SHARDS failed $reason; logs: $LOG_DIR/shard_I/stderr" >&2
            fi
        done
        echo "$NAME: $failed of $SHARDS shards failed; run the same command again to rerun only those" >&2
        [ "$only_bad_input" = 1 ] && exit 2 || exit 1
    fi
    [ "$status" = 0 ] || { echo "$NAME: GNU parallel failed (exit $status) though every shard finished" >&2; exit 1; }
    echo "$NAME: $SHARDS shards finished in $(( SECONDS - started )) s" >&2
else
    echo "$NAME: all $SHARDS shards finished before; merging again" >&2
fi

# Relative shard names keep merge's argument list short.
names=()
for ((i = 0; i < SHARDS; i++)); do names+=("$i"); done
(cd "$SHARD_DIR" && "$STPLAN" merge --out "$OUT" "${names[@]}") 2> "$LOG_DIR/merge.stderr" || {
    echo "$NAME: stplan merge failed: $(tail -n 1 "$LOG_DIR/merge.stderr")" >&2; exit 1; }

# merge does not know the shard count, so it cannot tell a missing trial; the batch's size is in batch.info.
expected=$(awk -F= '$1 == "batch.trials" { t = $2 }
                    $1 == "batch.planners" { p = split($2, names, ",") }
                    $1 ~ /^batch\.setting\.[0-9]+\.value$/ { s++ }
                    END { print t * p * s }' "$OUT/batch.info")
found=$(( $(wc -l < "$OUT/runs_detail.csv") - 1 ))
[ "$found" = "$expected" ] ||
    { echo "$NAME: the merge has $found trials, the batch $expected (a shard missing or from another run?)" >&2; exit 1; }
echo "$NAME: merged $found trials of $SHARDS shards into $OUT in $(( SECONDS - started )) s" >&2
