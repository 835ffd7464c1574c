#!/usr/bin/env bash
# The one clang build of scripts/sanitize.sh and scripts/fuzz.sh: build-clang/,
# everything with AddressSanitizer + UndefinedBehaviorSanitizer (any report is
# fatal) and libFuzzer coverage (TETRATREE_FUZZ=ON), -O1 -g.
# Usage: scripts/clang_build.sh TARGET...
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -f build-clang/CMakeCache.txt ]; then
  mkdir -p build-clang
  CC=clang CXX=clang++ cmake -S . -B build-clang -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="-O1 -g" \
    -DTETRATREE_FUZZ=ON -DTETRATREE_BUILD_BENCHMARKS=OFF -DTETRATREE_INSTALL=OFF > build-clang/configure.log
fi
cmake --build build-clang -j"$(nproc)" --target "$@"
