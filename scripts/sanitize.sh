#!/usr/bin/env bash
# The fast unit tests built with AddressSanitizer + UndefinedBehaviorSanitizer
# (clang, build-clang/, shared with scripts/fuzz.sh); any sanitizer report
# fails the test. Left out (too slow under sanitizers; the plain build of
# scripts/test.sh runs them): the `slow` label and, in EXCLUDE, the tests that
# take over 10 s in the plain build (the study, every generic case pair, the
# depth-1..3 reference figures, the adaptive and ulp-scale limit cases) or run
# over every shared mesh.
# Usage: scripts/sanitize.sh [extra ctest arguments]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/clang_build.sh tetratree tetratree_tests
EXCLUDE='Slow|OnEveryTestMesh|EveryMesh|AllMeshes|Oracle|^Study\.|GenericPairs|ReferenceFigures|AdaptiveTrees|LimitCases\.(ulps_off|vertices_on|closed_octahedron|triangles_through_apex|far_from_origin)'
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-clang --output-on-failure -j"$(nproc)" --timeout 600 -L unit -E "$EXCLUDE" "$@"
