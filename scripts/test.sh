#!/usr/bin/env bash
# The whole test suite (README quick start, second command): builds if needed
# and runs every CTest test, the slow depth-4 reference checks included.
set -euo pipefail
cd "$(dirname "$0")/.."
[ -d build ] || bash scripts/setup.sh
# The CLI and the tests; scripts/benchmark.sh builds the benchmark targets itself.
cmake --build build -j"$(nproc)" --target tetratree tetratree_tests
ctest --test-dir build --output-on-failure -j"$(nproc)" "$@"
# The library as another CMake project uses it (examples/basic).
bash scripts/example.sh
