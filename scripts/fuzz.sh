#!/usr/bin/env bash
# Runs each libFuzzer harness of tests/fuzz/ for MINUTES minutes (default 10), under ASan and UBSan, built with
# Debian's clang in build-fuzz/. Usage: bash scripts/fuzz.sh [MINUTES] [--jobs N] [--only NAME[,NAME...]]
#   --jobs N     run N harnesses at a time (default 1; each harness is one process)
#   --only NAMES run these harnesses (EthUcyReader, YamlScenarioReader, Merge), comma-separated
# The corpus each run grows is kept in build-fuzz/corpus/<name>/ (seeded from tests/fuzz/corpus/<name>/, which it
# does not change); a crash, leak, slow input (more than STPLAN_FUZZ_TIMEOUT s under the sanitizers, default 5) or
# out-of-memory (2 GB) input is written to
# build-fuzz/artifacts/<name>/. Add such an input to tests/fuzz/corpus/<name>/ with the fix that it found, so that
# the FuzzReplay tests of the normal build replay it from then on. Exit status 1 if any harness found anything.
set -euo pipefail
cd "$(dirname "$0")/.."

MINUTES=10
JOBS=1
TIMEOUT=${STPLAN_FUZZ_TIMEOUT:-5}
ONLY=""
while [ $# -gt 0 ]; do
    case "$1" in
        --jobs) JOBS=${2:?--jobs needs a number}; shift 2 ;;
        --only) ONLY=${2:?--only needs harness names}; shift 2 ;;
        *) MINUTES=$1; shift ;;
    esac
done
[[ "$MINUTES" =~ ^[0-9]+$ && "$MINUTES" -ge 1 ]] || { echo "fuzz.sh: MINUTES must be a whole number >= 1, got '$MINUTES'" >&2; exit 2; }
[[ "$JOBS" =~ ^[0-9]+$ && "$JOBS" -ge 1 ]] || { echo "fuzz.sh: --jobs must be a whole number >= 1, got '$JOBS'" >&2; exit 2; }

bash scripts/install_deps.sh
missing=()
for p in clang libclang-rt-14-dev; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
    SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

BUILD_DIR=${STPLAN_FUZZ_BUILD_DIR:-build-fuzz}
HARNESSES=(EthUcyReader:eth_ucy YamlScenarioReader:yaml Merge:merge)
targets=()
for h in "${HARNESSES[@]}"; do
    name=${h%%:*}
    if [ -z "$ONLY" ] || [[ ",$ONLY," == *",$name,"* ]]; then targets+=("${name}Fuzzer"); fi
done
for name in ${ONLY//,/ }; do
    case "$name" in EthUcyReader|YamlScenarioReader|Merge) ;; *) targets=() ;; esac
done
[ ${#targets[@]} -gt 0 ] || { echo "fuzz.sh: --only $ONLY: no such harness (known: EthUcyReader, YamlScenarioReader, Merge)" >&2; exit 2; }

cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DSTPLAN_FUZZ=ON \
      -DSTPLAN_BUILD_TESTS=OFF -DSTPLAN_BUILD_BENCHMARKS=ON > "$BUILD_DIR.configure.log" 2>&1 ||
    { cat "$BUILD_DIR.configure.log"; exit 1; }
cmake --build "$BUILD_DIR" -j2 --target "${targets[@]}"

run_one() {
    local name=$1 corpus=$2
    local work="$BUILD_DIR/corpus/$name" artifacts="$BUILD_DIR/artifacts/$name" log="$BUILD_DIR/fuzz-$name.log"
    mkdir -p "$work" "$artifacts"
    "$BUILD_DIR/tests/fuzz/${name}Fuzzer" -max_total_time=$((MINUTES * 60)) -timeout="$TIMEOUT" -rss_limit_mb=2048 \
        -max_len=8192 -print_final_stats=1 -artifact_prefix="$artifacts/" "$work" "tests/fuzz/corpus/$corpus" \
        > "$log" 2>&1 || true
    local runs found
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
    found=$(find "$artifacts" -type f | wc -l)
    echo "fuzz.sh: $name: $runs executions in $MINUTES min, corpus $(find "$work" -type f | wc -l) files, $found findings in $artifacts (log $log)"
}
export -f run_one
export BUILD_DIR MINUTES TIMEOUT
for h in "${HARNESSES[@]}"; do
    name=${h%%:*}
    if [ -z "$ONLY" ] || [[ ",$ONLY," == *",$name,"* ]]; then echo "$name ${h##*:}"; fi
done | xargs -P "$JOBS" -L 1 bash -c 'run_one "$0" "$1"'

if [ -n "$(find "$BUILD_DIR/artifacts" -type f 2>/dev/null)" ]; then
    echo "fuzz.sh: findings:"; find "$BUILD_DIR/artifacts" -type f
    exit 1
fi
echo "fuzz.sh: no findings"
