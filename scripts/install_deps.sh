#!/usr/bin/env bash
# Installs stplan's build and run dependencies from Debian 12's packages.
# Safe to run again: apt-get skips what is already installed.
set -euo pipefail

PACKAGES=(
    build-essential cmake
    libompl-dev ompl-demos
    libeigen3-dev libboost-all-dev
    libcgal-dev libgmp-dev libmpfr-dev
    libceres-dev
    libyaml-cpp-dev
    libgtest-dev libgmock-dev libbenchmark-dev
    python3-matplotlib python3-pil sqlite3
    python3-dev pybind11-dev python3-pybind11 python3-numpy
    parallel
)

missing=()
for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
    echo "install_deps: all ${#PACKAGES[@]} packages already installed"
    exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install_deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
