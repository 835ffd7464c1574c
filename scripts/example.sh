#!/usr/bin/env bash
# Installs the library from ./build into build/install, then builds and runs
# examples/basic against that installed copy through find_package(tetratree),
# as another CMake project would; also checks that add_subdirectory()
# configures. Called by scripts/test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$(pwd)"
PREFIX="$ROOT/build/install"
rm -rf "$PREFIX" build/example build/example-subdir
cmake --build build -j"$(nproc)" --target tetratree_core tetratree_study tetratree >/dev/null
cmake --install build --prefix "$PREFIX" >/dev/null
cmake -S examples/basic -B build/example -DCMAKE_PREFIX_PATH="$PREFIX" >/dev/null
cmake --build build/example -j"$(nproc)" >/dev/null
out="$(build/example/model_counts data/meshes/sphere966.off 3)"
echo "$out"
# DESIGN §5: sphere966 at depth 3 is 8576 triangles / 4290 points.
grep -q "model: 8576 triangles / 4290 points in 384 leaves" <<<"$out"
grep -q "verified: all properties hold" <<<"$out"
cmake -S examples/basic -B build/example-subdir -DTETRATREE_SOURCE_DIR="$ROOT" >/dev/null
echo "example: installed package and add_subdirectory both work"
