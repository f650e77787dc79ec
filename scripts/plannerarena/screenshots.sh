#!/bin/bash
# Screenshots of OMPL's Planner Arena for one benchmark database, headless.
#
# usage: bash scripts/plannerarena/screenshots.sh DB_FILE OUT_DIR
#
#   DB_FILE  a database made by `ompl_benchmark_statistics FILE.log -d DB_FILE`
#   OUT_DIR  where the PNGs, attributes.txt (the names the app lists), app.log
#            and chromium.log go (created; old PNGs in it are removed)
#
# environment (all optional):
#   LOAD=upload|url   how the app gets the database: through its "Change
#                     database" upload widget (default), or through the app's
#                     ?user=U&job=J URL, which reads /tmp/omplweb_sessions/U/J
#   PERF_ATTRS=a,b|c  performance attributes to plot besides `time`; b|c
#                     means the first of b and c that the database has (default
#                     solution_length,path_length_m,arrival_time_s|arrival_time,
#                     min_clearance_m|min_clearance,
#                     true_min_clearance_m|true_min_clearance,status); one the
#                     database lacks is noted in attributes.txt and skipped
#   PROG_ATTRS=a,b    progress attributes (default best_cost,iterations)
#   APP_PORT, DEVTOOLS_PORT   fixed ports instead of free ones
#
# It starts Debian's ompl-plannerarena app (installed, or extracted with
# `apt-get download` + `dpkg -x` into ~/.cache/stplan-plannerarena) the way
# /usr/bin/plannerarena does (shiny::runApp on 127.0.0.1), minus that script's
# attempt to install "missing" R packages from CRAN; `pool` (not in Debian 12)
# is the stand-in in pool/ beside this script, installed into the cache. Then
# headless Chromium, driven over the DevTools protocol by arena_shots.py, takes
# the screenshots; both are stopped at exit. Needs Debian's r-base-core,
# r-cran-{shiny,shinyjs,dplyr,dbplyr,tidyr,ggplot2,hmisc,rsqlite,markdown},
# chromium and python3-websocket.
set -euo pipefail

NAME=screenshots.sh
here=$(cd "$(dirname "$0")" && pwd)
if [ $# -ne 2 ]; then
    sed -n '2,24p' "$0" | sed 's/^# \{0,1\}//' >&2
    exit 2
fi
db=$(readlink -f "$1")
out=$2
[ -f "$db" ] || { echo "$NAME: no such file: $1" >&2; exit 2; }
sqlite3 "$db" "select count(*) from experiments" > /dev/null 2>&1 ||
    { echo "$NAME: $1 has no experiments table (not a benchmark database?)" >&2; exit 2; }

# The app: Debian's ompl-plannerarena installed, or its files extracted (not installed) into the cache.
cache=${STPLAN_PLANNERARENA_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/stplan-plannerarena}
app_dir=/usr/share/ompl/plannerarena
if [ ! -f "$app_dir/server.R" ]; then
    app_dir=$cache/root/usr/share/ompl/plannerarena
    if [ ! -f "$app_dir/server.R" ]; then
        mkdir -p "$cache"
        (cd "$cache" && apt-get download ompl-plannerarena > /dev/null && dpkg -x ompl-plannerarena_*.deb root) ||
            { echo "$NAME: cannot fetch Debian's ompl-plannerarena into $cache (apt-get download)" >&2; exit 1; }
    fi
fi
rlib=$cache/rlib
# /usr/bin/python3: Debian's python3-websocket is not seen by a pyenv python3 on PATH
py=/usr/bin/python3
for cmd in Rscript chromium $py sqlite3; do
    command -v $cmd > /dev/null || { echo "$NAME: $cmd not found" >&2; exit 1; }
done
$py -c 'import websocket' 2> /dev/null ||
    { echo "$NAME: python3-websocket is not installed" >&2; exit 1; }
if ! R_LIBS=$rlib Rscript -e 'for (p in c("shiny","shinyjs","dplyr","dbplyr","pool","tidyr","ggplot2","Hmisc","RSQLite","markdown")) if (!requireNamespace(p, quietly = TRUE)) stop(p)' > /dev/null 2>&1; then
    if [ -d "$here/pool" ] && ! R_LIBS=$rlib Rscript -e 'stopifnot(requireNamespace("pool", quietly = TRUE))' > /dev/null 2>&1; then
        mkdir -p "$rlib"
        nice -n 19 R CMD INSTALL -l "$rlib" "$here/pool" > /dev/null
    fi
    R_LIBS=$rlib Rscript -e 'for (p in c("shiny","shinyjs","dplyr","dbplyr","pool","tidyr","ggplot2","Hmisc","RSQLite","markdown")) if (!requireNamespace(p, quietly = TRUE)) stop("R package missing: ", p)' ||
        exit 1
fi

free_port() { $py -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'; }
app_port=${APP_PORT:-$(free_port)}
dt_port=${DEVTOOLS_PORT:-$(free_port)}

mkdir -p "$out"
out=$(readlink -f "$out")
rm -f "$out"/*.png "$out"/attributes.txt
profile=$(mktemp -d /tmp/arena-chromium.XXXXXX)
session_dir=
app_pid=
chrome_pid=

cleanup() {
    # each was started with setsid, so its pid is its process group
    [ -n "$chrome_pid" ] && kill -- -"$chrome_pid" 2> /dev/null || true
    [ -n "$app_pid" ] && kill -- -"$app_pid" 2> /dev/null || true
    sleep 0.5
    [ -n "$chrome_pid" ] && kill -9 -- -"$chrome_pid" 2> /dev/null || true
    [ -n "$app_pid" ] && kill -9 -- -"$app_pid" 2> /dev/null || true
    rm -rf "$profile"
    if [ -n "$session_dir" ]; then rm -rf "$session_dir"; rmdir /tmp/omplweb_sessions 2> /dev/null; fi
    return 0
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# the app reads www/help.md etc. relative to its directory; runApp chdirs there
setsid nice -n 19 env R_LIBS="$rlib" Rscript -e \
    "shiny::runApp('$app_dir', host = '127.0.0.1', port = ${app_port}L, launch.browser = FALSE)" \
    > "$out/app.log" 2>&1 < /dev/null &
app_pid=$!
for _ in $(seq 1 120); do
    curl -sf -o /dev/null "http://127.0.0.1:$app_port/" && break
    kill -0 "$app_pid" 2> /dev/null || { echo "$NAME: the app died:" >&2; cat "$out/app.log" >&2; exit 1; }
    sleep 0.5
done
curl -sf -o /dev/null "http://127.0.0.1:$app_port/" ||
    { echo "$NAME: the app did not answer on port $app_port" >&2; exit 1; }

url="http://127.0.0.1:$app_port/"
load=${LOAD:-upload}
if [ "$load" = url ]; then
    session_dir=/tmp/omplweb_sessions/stplan-shoot-$$
    mkdir -p "$session_dir"
    cp "$db" "$session_dir/db"
    url="$url?user=stplan-shoot-$$&job=db"
fi

setsid nice -n 19 chromium --headless --no-sandbox --disable-gpu \
    --no-first-run --no-default-browser-check --disable-extensions \
    --window-size=1400,1000 --hide-scrollbars \
    --user-data-dir="$profile" --remote-debugging-address=127.0.0.1 \
    --remote-debugging-port="$dt_port" about:blank \
    > "$out/chromium.log" 2>&1 < /dev/null &
chrome_pid=$!

timeout 900 $py "$here/arena_shots.py" --app "$url" --devtools "$dt_port" \
    --db "$db" --out "$out" --load "$load" \
    ${PERF_ATTRS:+--perf-attrs "$PERF_ATTRS"} ${PROG_ATTRS:+--prog-attrs "$PROG_ATTRS"}
if grep -q '^Warning: Error' "$out/app.log"; then
    echo "$NAME: the app logged errors (see $out/app.log):" >&2
    grep -A2 '^Warning: Error' "$out/app.log" | head -20 >&2
fi
ls "$out"/*.png
