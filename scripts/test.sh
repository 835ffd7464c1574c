#!/usr/bin/env bash
# The whole test suite (README quick start, second command): builds if needed
# and runs every CTest test, the slow depth-4 reference checks included.
set -euo pipefail
cd "$(dirname "$0")/.."
[ -d build ] || bash scripts/setup.sh
cmake --build build -j"$(nproc)"
ctest --test-dir build --output-on-failure -j"$(nproc)" "$@"
