#!/usr/bin/env bash
# Builds OMPL from a release source archive once, into a cache folder outside the clone keyed by the archive's
# checksum, and prints the install prefix on the last line of stdout (to pass as -DCMAKE_PREFIX_PATH). Run again
# with the same archive, it only prints the prefix. Needs Debian's Boost and Eigen (scripts/install_deps.sh).
#   Usage: bash scripts/build_ompl.sh ARCHIVE.tar.xz
#   STPLAN_OMPL_CACHE: the cache folder (default ~/.cache/stplan); the build is in ompl-<sha256 prefix>/.
set -euo pipefail
ARCHIVE=${1:?usage: build_ompl.sh ARCHIVE.tar.xz}
[ -f "$ARCHIVE" ] || { echo "build_ompl.sh: $ARCHIVE: no such file" >&2; exit 2; }

SUM=$(sha256sum "$ARCHIVE" | cut -c1-16)
CACHE=${STPLAN_OMPL_CACHE:-$HOME/.cache/stplan}
ROOT="$CACHE/ompl-$SUM"
PREFIX="$ROOT/install"
if [ -f "$ROOT/complete" ]; then
    echo "$PREFIX"
    exit 0
fi

rm -rf "$ROOT"
mkdir -p "$ROOT/source"
tar -xJf "$ARCHIVE" -C "$ROOT/source" --strip-components=1
# Only the core library: no Python bindings, demos, tests or VAMP (their submodules are not in the archive).
cmake -S "$ROOT/source" -B "$ROOT/build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$PREFIX" \
    -DOMPL_BUILD_PYTHON_BINDINGS=OFF -DOMPL_BUILD_DEMOS=OFF -DOMPL_BUILD_TESTS=OFF -DOMPL_BUILD_VAMP=OFF \
    > "$ROOT/configure.log" 2>&1 || { tail -30 "$ROOT/configure.log" >&2; exit 1; }
cmake --build "$ROOT/build" -j2 > "$ROOT/build.log" 2>&1 || { tail -30 "$ROOT/build.log" >&2; exit 1; }
cmake --install "$ROOT/build" > "$ROOT/install.log" 2>&1 || { tail -30 "$ROOT/install.log" >&2; exit 1; }
rm -rf "$ROOT/build" "$ROOT/source"
touch "$ROOT/complete"
echo "$PREFIX"
