#!/usr/bin/env bash
# One setup step for a fresh Debian 12 machine (run as root): installs the
# Debian packages tetratree needs, configures and builds it in ./build.
# Used by the README's quick start and by .ci/run.
set -euo pipefail
cd "$(dirname "$0")/.."
PACKAGES="build-essential cmake libcgal-dev libboost-dev libgmp-dev libmpfr-dev libgtest-dev libbenchmark-dev nlohmann-json3-dev libcli11-dev gnuplot-nox libpng-dev clang libclang-rt-14-dev libembree-dev"
. scripts/packages.sh
# shellcheck disable=SC2086
install_missing setup $PACKAGES
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
# The CLI and the tests; scripts/benchmark.sh builds the benchmark targets itself.
cmake --build build -j"$(nproc)" --target tetratree tetratree_tests
