#!/usr/bin/env bash
# Builds the libFuzzer harnesses of fuzz/ (clang, ASan + UBSan, build-clang/)
# and runs each from its seed corpus fuzz/corpus/<target>/ (left unchanged;
# new inputs go to build-clang/fuzz-work/<target>/). Fails on any crash, hang
# (-timeout), leak, sanitizer report or own-output verify failure; the input
# that did it is saved as build-clang/fuzz-artifacts/<target>-crash-*.
# Usage: scripts/fuzz.sh [--time SECONDS | --runs N] [TARGET...]
#   --time S   fuzz each target for S seconds (default 60)
#   --runs N   run each target exactly N inputs with -seed=1 (what CI runs:
#              the result does not depend on luck)
#   TARGET     off obj ply plymodel stl ttx ttb pipeline (default: all)
set -euo pipefail
cd "$(dirname "$0")/.."
limit=(-max_total_time=60)
while [ $# -gt 0 ]; do
  case "$1" in
    --time) limit=(-max_total_time="$2"); shift 2 ;;
    --runs) limit=(-seed=1 -runs="$2"); shift 2 ;;
    -h|--help) sed -n 2,12p "$0"; exit 0 ;;
    *) break ;;
  esac
done
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(off obj ply plymodel stl ttx ttb pipeline)
bins=()
for t in "${targets[@]}"; do bins+=("${t}_fuzz"); done
bash scripts/clang_build.sh "${bins[@]}"
mkdir -p build-clang/fuzz-artifacts
export ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# The harnesses' scratch files (fuzz_support.h) go here, not to /tmp.
rm -rf build-clang/fuzz-scratch && mkdir -p build-clang/fuzz-scratch
export TMPDIR=$PWD/build-clang/fuzz-scratch
for t in "${targets[@]}"; do
  work=build-clang/fuzz-work/$t
  rm -rf "$work" && mkdir -p "$work"
  echo "fuzz: $t ${limit[*]}"
  start=$(date +%s)
  build-clang/${t}_fuzz "${limit[@]}" -timeout=20 -rss_limit_mb=2048 -max_len=4096 -print_final_stats=0 \
    -artifact_prefix=build-clang/fuzz-artifacts/$t- "$work" fuzz/corpus/$t > build-clang/fuzz-$t.log 2>&1 || {
      tail -n 40 build-clang/fuzz-$t.log
      echo "fuzz: $t FAILED (log: build-clang/fuzz-$t.log, input: build-clang/fuzz-artifacts/$t-*)"
      exit 1
    }
  echo "fuzz: $t ok ($(( $(date +%s) - start )) s, $(grep -o 'Done [0-9]* runs' build-clang/fuzz-$t.log | tail -1))"
done
