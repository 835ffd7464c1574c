#!/usr/bin/env bash
# The benchmarks in one command (see benchmarks/README.md):
#
#   scripts/benchmark.sh [--quick] [--only SECTIONS] [--build DIR] [--out DIR] [MESH_DIR]
#
# Builds what it needs, then runs, in order, the sections
#   kernels   Google Benchmark kernels (benchmarks/kernels_bench.cpp)
#   endtoend  every mesh of MESH_DIR (default ../shared/meshes, else
#             data/meshes) at uniform depths 1-4 and adaptive 64 / max depth 6:
#             tetratree remesh --arith fast|filtered|exact (fast and filtered
#             also with -o OUT.ply: coordinates built and a PLY written; and
#             camel subdivided once at depth 4), baseline (a)
#             tetratree_baseline_epeck and baseline (b) tetratree_baseline_pmp
#             (small meshes only), the bare double kernel tetratree_floor
#             (uniform depths), wall time (ns clock) and peak memory (wait4) by
#             scripts/measure_run.py
#   scaling   fandisk subdivided 1-to-4 up to 3.3M triangles, depths 2, 4, 6
#             (and tetratree_floor on each)
#   parallel  --threads 1 vs 2 on the largest meshes
#   deform    deforming the exact model vs rebuilding it (tetratree_deform_compare,
#             in process): every mesh of MESH_DIR and subdivided meshes from
#             102k to 3.3M triangles at depths 4 and 6, 100-frame animations,
#             and the whole CLI run (tetratree deform) timed on its own
#   update    update vs rebuild in process (tetratree_update_bench) on fandisk
#             subdivided to ~100k, ~800k and ~3.3M triangles at depths 4 and 6,
#             0.1/1/10% of the vertices moved (random, clustered), one vertex
#             dragged 1000 times; and the whole `tetratree update` CLI run
#             timed on its own (1% moved, an edit file)
#   queries   point in solid and rays (benchmarks/queries.cpp, tetratree_query_bench)
#             against CGAL Side_of_triangle_mesh (Epick, Epeck), CGAL AABB_tree
#             and Embree, with an exact brute-force sample, on shared meshes and
#             on camel subdivided to 1.25M triangles -> benchmarks/results/queries.md
# and writes benchmarks/results/{kernels,endtoend,scaling,parallel,deform,update,queries,summary}.md,
# the matching .csv files, scaling.png and raw/runs.csv (one line per run).
#
# Options:
#   --quick            about 2 minutes: three small meshes, one repetition,
#                      scaling up to 207k triangles
#   --only LIST        comma-separated sections (default: all five)
#   --build DIR        build directory (default: $TETRATREE_BUILD_DIR, ./build,
#                      or ../build when it is configured for this source tree)
#   --out DIR          results directory (default benchmarks/results)
#   --reps N           repetitions of the fast/filtered runs, best kept (default 5:
#                      with 3, this host's slow-memory spells once left every
#                      filtered run of a row 1.6x its usual time)
#   --pmp-max N        baseline (b) only on meshes with at most N triangles (6000)
#   --pmp-budget S     baseline (b) per-run budget in seconds (120); a mesh's
#                      deeper settings are skipped once one took more than 60 s
#   --no-exact         skip the exact path (the slowest runs of the end-to-end table)
#   --scaling-mesh F   mesh to subdivide (default MESH_DIR/fandisk.off)
#   --scaling-levels N subdivision levels (default 4; 2 with --quick)
#   --keep-work        keep the temporary directory (logs, stats JSON, meshes)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
cd "$ROOT"

QUICK=0
SECTIONS="kernels,endtoend,scaling,parallel,deform,update,queries"
BUILD="${TETRATREE_BUILD_DIR:-}"
OUT="$ROOT/benchmarks/results"
REPS=""
PMP_MAX=6000
PMP_BUDGET=120
PMP_SKIP_AFTER=60
NO_EXACT=0
SCALING_MESH=""
SCALING_LEVELS=""
MESHDIR=""
KEEP=0
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) QUICK=1 ;;
    --only) SECTIONS="$2"; shift ;;
    --build) BUILD="$2"; shift ;;
    --out) OUT="$2"; shift ;;
    --reps) REPS="$2"; shift ;;
    --pmp-max) PMP_MAX="$2"; shift ;;
    --pmp-budget) PMP_BUDGET="$2"; shift ;;
    --no-exact) NO_EXACT=1 ;;
    --keep-work) KEEP=1 ;;
    --scaling-mesh) SCALING_MESH="$2"; shift ;;
    --scaling-levels) SCALING_LEVELS="$2"; shift ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    -*) echo "benchmark.sh: unknown option $1" >&2; exit 2 ;;
    *) MESHDIR="$1" ;;
  esac
  shift
done
if [ -z "$MESHDIR" ]; then
  if [ -d "$ROOT/../shared/meshes" ]; then MESHDIR="$ROOT/../shared/meshes"; else MESHDIR="$ROOT/data/meshes"; fi
fi
MESHDIR="$(cd "$MESHDIR" && pwd)"
[ -n "$REPS" ] || REPS=$([ $QUICK = 1 ] && echo 1 || echo 5)
[ -n "$SCALING_LEVELS" ] || SCALING_LEVELS=$([ $QUICK = 1 ] && echo 2 || echo 4)
[ -n "$SCALING_MESH" ] || SCALING_MESH="$MESHDIR/fandisk.off"
[ -f "$SCALING_MESH" ] || SCALING_MESH="$(ls -S "$MESHDIR"/*.off | tail -1)"
has() { case ",$SECTIONS," in *",$1,"*) return 0 ;; *) return 1 ;; esac; }

log() { echo "[benchmark $(date +%H:%M:%S)] $*" >&2; }

# --- tools -------------------------------------------------------------------
command -v python3 >/dev/null || { echo "benchmark.sh: python3 is required" >&2; exit 1; }

if [ -z "$BUILD" ]; then
  if [ -f "$ROOT/build/CMakeCache.txt" ]; then BUILD="$ROOT/build"
  elif [ -f "$ROOT/../build/CMakeCache.txt" ] &&
       grep -qx "CMAKE_HOME_DIRECTORY:INTERNAL=$ROOT" "$ROOT/../build/CMakeCache.txt"; then BUILD="$ROOT/../build"
  else BUILD="$ROOT/build"
  fi
fi
if [ ! -f "$BUILD/CMakeCache.txt" ]; then
  log "configuring $BUILD (Release)"
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
BUILD="$(cd "$BUILD" && pwd)"
TARGETS="tetratree tetratree_baseline_epeck tetratree_baseline_pmp tetratree_subdivide tetratree_deform_compare tetratree_floor"
has kernels && TARGETS="$TARGETS tetratree_bench"
has update && TARGETS="$TARGETS tetratree_update_bench"
has queries && TARGETS="$TARGETS tetratree_query_bench"
log "building $TARGETS in $BUILD"
(cd "$BUILD" && cmake . >/dev/null && make -j"$(nproc)" $TARGETS 2>&1 | grep -E "error|warning: |Error" || true)
mkdir -p "$OUT/raw"
WORK="$(mktemp -d "${TMPDIR:-/tmp}/tetratree-bench.XXXXXX")"
if [ $KEEP = 1 ]; then trap 'echo "benchmark.sh: work files kept in $WORK" >&2' EXIT; else trap 'rm -rf "$WORK"' EXIT; fi
mkdir -p "$WORK/stats" "$WORK/log" "$WORK/bin"
# Run private copies of the binaries: a rebuild of the build directory during
# the run (by someone else) must not mix two versions in one set of tables.
for t in $TARGETS; do
  [ -x "$BUILD/$t" ] || { echo "benchmark.sh: $BUILD/$t was not built (for tetratree_bench: Google Benchmark missing?)" >&2; exit 1; }
  cp "$BUILD/$t" "$WORK/bin/"
done
BIN="$WORK/bin"
TT="$BIN/tetratree"
RUNS="$WORK/runs.csv"
echo "section,mesh,setting,tool,arith,threads,rep,status,wall_s,maxrss_kb,cpu_pct,load1,stats" > "$RUNS"

# Machine and source description for the reports.
{
  echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "host: $(uname -srm), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
  echo "memory: $(awk '/MemTotal/ {printf "%.1f GiB", $2/1048576}' /proc/meminfo)"
  echo "load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo "source: $(git -C "$ROOT" rev-parse --short HEAD 2>/dev/null || echo unknown)$(git -C "$ROOT" diff --quiet -- src include CMakeLists.txt 2>/dev/null || echo ' (with uncommitted changes in src/, include/ or CMakeLists.txt)') at build time"
  echo "build: $BUILD ($(grep -m1 CMAKE_BUILD_TYPE: "$BUILD/CMakeCache.txt" | cut -d= -f2))"
  echo "command: scripts/benchmark.sh $([ $QUICK = 1 ] && echo --quick) (sections $SECTIONS, reps $REPS)"
  # What the harness adds to every wall time: starting a process under it.
  h=$(for _ in 1 2 3 4 5; do python3 "$ROOT/scripts/measure_run.py" "$WORK/h.txt" 10 true && cut -d' ' -f1 "$WORK/h.txt"; done | sort -g | head -1)
  echo "harness: \`true\` under scripts/measure_run.py takes $(awk -v h="$h" 'BEGIN {printf "%.1f", h * 1000}') ms wall (best of 5), in every wall time below"
  # Memory: every timed program (tetratree, the baselines, the floor) starts
  # again with malloc on transparent huge pages where the kernel's mode is
  # madvise (src/system/huge_pages.cpp); TETRATREE_HUGE_PAGES=0 turns it off.
  thp=$(sed -n 's/.*\[\(.*\)\].*/\1/p' /sys/kernel/mm/transparent_hugepage/enabled 2>/dev/null || true)
  case "${TETRATREE_HUGE_PAGES:-1},$thp" in
    0,*) echo "memory pages: 4 KiB (TETRATREE_HUGE_PAGES=0; kernel THP mode ${thp:-unknown})" ;;
    *,madvise) echo "memory pages: tetratree, the baselines and the floor run malloc on 2 MiB transparent huge pages (glibc.malloc.hugetlb=1 with top_pad, mmap_threshold and trim_threshold, the heap aligned to 2 MiB; kernel THP mode madvise); the in-process benchmark programs (tetratree_update_bench, tetratree_query_bench, tetratree_bench) as started" ;;
    *,always) echo "memory pages: transparent huge pages for every program (kernel THP mode always)" ;;
    *) echo "memory pages: 4 KiB (kernel THP mode ${thp:-unknown})" ;;
  esac
} > "$WORK/machine.txt"

# measure SECTION MESH SETTING TOOL ARITH THREADS REP TIMEOUT -- COMMAND...
# Runs COMMAND (which gets "--stats FILE" appended, except for TOOL verify,
# whose time is the wall time of the whole command) under scripts/measure_run.py and
# appends one line to runs.csv (with the CPU share of the run and the 1-minute
# load average before it, to spot runs disturbed by other work on the machine).
# Never fails the script.
measure() {
  local section=$1 mesh=$2 setting=$3 tool=$4 arith=$5 threads=$6 rep=$7 limit=$8
  shift 9
  local tag="${section}_${mesh}_${setting}_${tool}_${arith}_t${threads}_r${rep}"
  local stats="$WORK/stats/$tag.json" tf="$WORK/time.txt" status=0
  rm -f "$stats"
  local load1
  load1=$(cut -d' ' -f1 /proc/loadavg)
  local extra=(--stats "$stats")
  [ "$tool" = verify ] && extra=()
  python3 "$ROOT/scripts/measure_run.py" "$tf" "$limit" "$@" "${extra[@]}" > "$WORK/log/$tag.log" 2>&1 || status=$?
  local wall="" mem="" cpu=""
  [ -s "$tf" ] && read -r wall mem cpu < "$tf"
  rm -f "$tf"
  echo "$section,$mesh,$setting,$tool,$arith,$threads,$rep,$status,$wall,$mem,$cpu,$load1,$stats" >> "$RUNS"
  echo "$wall"
}
setting_args() {
  case "$1" in
    adaptive) echo "--adaptive 64 --max-depth 6" ;;
    d*) echo "--depth ${1#d}" ;;
  esac
}
# Faces in an OFF header (the triangle count for the meshes used here).
tri_count() {
  python3 -c 'import sys
t = []
for line in open(sys.argv[1]):
    line = line.split("#")[0].split()
    t += [w for w in line if w != "OFF"]
    if len(t) >= 2: break
print(t[1])' "$1"
}

# --- kernels -----------------------------------------------------------------
if has kernels; then
  log "kernels (Google Benchmark)"
  MIN_TIME=$([ $QUICK = 1 ] && echo 0.05 || echo 0.5)
  "$BIN/tetratree_bench" --benchmark_min_time=$MIN_TIME --benchmark_out="$OUT/kernels.json" \
    --benchmark_out_format=json > "$OUT/kernels.txt" 2>&1 || log "tetratree_bench failed (see $OUT/kernels.txt)"
fi

# --- end to end --------------------------------------------------------------
if has endtoend; then
  MESHES=$(ls -Sr "$MESHDIR"/*.off)
  [ $QUICK = 1 ] && MESHES=$(echo "$MESHES" | head -3)
  SETTINGS="d1 d2 d3 d4 adaptive"
  for m in $MESHES; do
    name=$(basename "$m" .off)
    ntri=$(tri_count "$m")
    pmp_skip=0
    for s in $SETTINGS; do
      args=$(setting_args "$s")
      log "endtoend $name $s"
      for r in $(seq 1 "$REPS"); do
        for a in fast filtered; do
          measure endtoend "$name" "$s" tetratree "$a" 1 "$r" 600 -- "$TT" remesh "$m" $args --arith "$a" >/dev/null
          # As a user runs it: output coordinates built and a binary PLY written.
          measure endtoend "$name" "$s" tetratree_out "$a" 1 "$r" 600 -- "$TT" remesh "$m" $args --arith "$a" \
            -o "$WORK/out.ply" >/dev/null
          rm -f "$WORK/out.ply"
        done
      done
      # verify beside remesh: once, on the filtered output's exact model.
      measure endtoend "$name" "$s" tetratree_ttx filtered 1 1 600 -- "$TT" remesh "$m" $args --arith filtered \
        --exact-out "$WORK/out.ttx" >/dev/null
      measure endtoend "$name" "$s" verify filtered 1 1 900 -- "$TT" verify "$WORK/out.ttx" --input "$m" >/dev/null
      [ $NO_EXACT = 1 ] || measure endtoend "$name" "$s" tetratree exact 1 1 900 -- "$TT" remesh "$m" $args --arith exact >/dev/null
      # The bare double kernel (issue 14's floor), uniform trees only.
      [ "$s" = adaptive ] || measure endtoend "$name" "$s" floor fast 1 1 600 -- "$BIN/tetratree_floor" "$m" $args --reps "$REPS" >/dev/null
      measure endtoend "$name" "$s" baseline_a exact 1 1 900 -- "$BIN/tetratree_baseline_epeck" "$m" $args >/dev/null
      if [ "${ntri:-0}" -le "$PMP_MAX" ] && [ $pmp_skip = 0 ]; then
        w=$(measure endtoend "$name" "$s" baseline_b exact 1 1 $((PMP_BUDGET + 120)) -- \
              "$BIN/tetratree_baseline_pmp" "$m" $args --budget "$PMP_BUDGET")
        # Adaptive runs are not a "next depth": keep them even after a slow d4.
        [ "$s" != adaptive ] && awk -v w="$w" -v l="$PMP_SKIP_AFTER" 'BEGIN {exit !(w > l)}' && pmp_skip=1
      fi
    done
  done
fi

# The issue-14 target mesh: camel subdivided once (about 78,000 triangles),
# depth 4, with and without a PLY written.
if has endtoend && [ -f "$MESHDIR/camel.off" ]; then
  f="$WORK/camel_x1.off"
  log "endtoend camel_x1 d4 (camel subdivided once)"
  "$BIN/tetratree_subdivide" "$MESHDIR/camel.off" "$f" 1 >/dev/null
  for r in $(seq 1 "$REPS"); do
    for a in fast filtered; do
      measure endtoend camel_x1 d4 tetratree "$a" 1 "$r" 600 -- "$TT" remesh "$f" --depth 4 --arith "$a" >/dev/null
      measure endtoend camel_x1 d4 tetratree_out "$a" 1 "$r" 600 -- "$TT" remesh "$f" --depth 4 --arith "$a" \
        -o "$WORK/out.ply" >/dev/null
      rm -f "$WORK/out.ply"
    done
  done
  measure endtoend camel_x1 d4 floor fast 1 1 600 -- "$BIN/tetratree_floor" "$f" --depth 4 --reps "$REPS" >/dev/null
fi

# --- scaling -----------------------------------------------------------------
SCALED=()
if has scaling || has parallel || has update; then
  base=$(basename "$SCALING_MESH" .off)
  SCALED+=("$SCALING_MESH")
  for l in $(seq 1 "$SCALING_LEVELS"); do
    f="$WORK/${base}_x$l.off"
    log "subdividing $base x$l"
    "$BIN/tetratree_subdivide" "$SCALING_MESH" "$f" "$l" >/dev/null
    SCALED+=("$f")
  done
fi
if has scaling; then
  for f in "${SCALED[@]}"; do
    name=$(basename "$f" .off)
    for d in 2 4 6; do
      log "scaling $name d$d"
      for a in fast filtered; do
        measure scaling "$name" "d$d" tetratree "$a" 1 1 900 -- "$TT" remesh "$f" --depth "$d" --arith "$a" >/dev/null
      done
      measure scaling "$name" "d$d" floor fast 1 1 900 -- "$BIN/tetratree_floor" "$f" --depth "$d" --reps 1 >/dev/null
    done
  done
  # The largest once with output coordinates and a PLY written (-o).
  f="${SCALED[-1]}"
  name=$(basename "$f" .off)
  log "scaling $name d6 with -o"
  measure scaling "$name" d6 tetratree_out filtered 1 1 900 -- "$TT" remesh "$f" --depth 6 --arith filtered -o "$WORK/out.ply" >/dev/null
  rm -f "$WORK/out.ply"
fi

# --- parallel ----------------------------------------------------------------
if has parallel; then
  PAR=("${SCALED[@]: -2}")
  [ -f "$MESHDIR/man.off" ] && [ $QUICK = 0 ] && PAR+=("$MESHDIR/man.off")
  for f in "${PAR[@]}"; do
    name=$(basename "$f" .off)
    SETS="d4 d6"
    [ "$name" = man ] && SETS="d4 d6 adaptive"
    for s in $SETS; do
      args=$(setting_args "$s")
      log "parallel $name $s"
      for r in $(seq 1 "$REPS"); do
        for t in 1 2; do
          measure parallel "$name" "$s" tetratree filtered "$t" "$r" 900 -- "$TT" remesh "$f" $args --arith filtered --threads "$t" >/dev/null
        done
      done
    done
  done
fi

# --- deform ------------------------------------------------------------------
# In process (model in memory): rebuild (the rotation applied to the input in
# double, then tree + remesh) vs deform (the tree rotated, correctly rounded
# double points), the exact points, and 100-frame animations. Then the whole
# CLI run (read .ttx, deform, write .ply and .ttx) timed on its own.
if has deform; then
  DEF="$OUT/deform.md"
  DEF_MESHES=$(ls -Sr "$MESHDIR"/*.off)
  [ $QUICK = 1 ] && DEF_MESHES=$(echo "$DEF_MESHES" | head -3)
  DEF_BIG=()
  if [ $QUICK = 0 ]; then
    for spec in knot1:2 fandisk:2 fandisk:3 camel:3 fandisk:4; do
      m="${spec%%:*}"; l="${spec##*:}"
      [ -f "$MESHDIR/$m.off" ] || continue
      f="$WORK/${m}_x$l.off"
      log "deform: subdividing $m x$l"
      "$BIN/tetratree_subdivide" "$MESHDIR/$m.off" "$f" "$l" >/dev/null
      DEF_BIG+=("$f")
    done
  fi
  {
    echo "# Deforming the exact model vs rebuilding it"
    echo
    sed 's/^/    /' "$WORK/machine.txt"
    echo
    echo "In process, the model in memory (tetratree_deform_compare). rebuild = a rotation by 30 degrees about"
    echo "(1,2,3) through the apex applied to the input vertices *in double*, then build_tree + remesh"
    echo "(filtered, double output). deform = the same rotation applied to the tree (exact) and the"
    echo "correctly rounded double points of the deformed model. prepare = the per-model work done once"
    echo "(every vertex's leaf coordinates, exact and double-double). ratio = rebuild / deform."
    echo "Frames: 100 frames of a rotation / a twist (apply + double points), frames per second."
    for d in 4 6; do
      echo
      echo "## depth $d"
      echo
      log "deform: depth $d"
      "$BIN/tetratree_deform_compare" --depth "$d" --frames 100 $DEF_MESHES "${DEF_BIG[@]}" 2>&1 || true
    done
    echo
    echo "## The whole CLI run"
    echo
    echo "| mesh | depth | remesh --exact-out (s) | deform --twist, -o .ply + --exact-out .ttx (s) | deform, -o .ply only (s) |"
    echo "|---|---|---|---|---|"
    for m in $(echo "$DEF_MESHES" | tail -2) "${DEF_BIG[@]:0:2}"; do
      name=$(basename "$m" .off)
      for d in 4 6; do
        t0=$(date +%s.%N)
        "$TT" remesh "$m" --depth "$d" --exact-out "$WORK/m.ttx" >/dev/null
        t1=$(date +%s.%N)
        "$TT" deform "$WORK/m.ttx" --input "$m" --twist z,45 -o "$WORK/d.ply" --exact-out "$WORK/d.ttx" >/dev/null
        t2=$(date +%s.%N)
        "$TT" deform "$WORK/m.ttx" --input "$m" --twist z,45 -o "$WORK/d.ply" >/dev/null
        t3=$(date +%s.%N)
        printf '| %s | %s | %.3f | %.3f | %.3f |\n' "$name" "$d" "$(echo "$t1 - $t0" | bc)" "$(echo "$t2 - $t1" | bc)" "$(echo "$t3 - $t2" | bc)"
        rm -f "$WORK/m.ttx" "$WORK/d.ttx" "$WORK/d.ply"
      done
    done
  } > "$DEF"
  log "deform: wrote $DEF"
fi

# --- update ------------------------------------------------------------------
if has update; then
  # The scaling meshes of at least 50k triangles (fandisk x1 52k, x2 207k,
  # x3 829k, x4 3.3M); --quick only the smallest.
  UPD=()
  for f in "${SCALED[@]}"; do
    n=$(tri_count "$f")
    [ "$n" -ge 50000 ] && UPD+=("$f")
  done
  [ $QUICK = 1 ] && UPD=("${UPD[@]:0:1}")
  DRAGS=$([ $QUICK = 1 ] && echo 200 || echo 1000)
  {
    echo "# Updates: update vs rebuild in process"
    echo
    echo "Each row: the same edit applied by an \`UpdateSession\` (the library's update loop, model in memory),"
    echo "by the one-shot \`update_in_place\` and by a rebuild (remesh of the edited mesh in the model's tree);"
    echo "best of $REPS. Exact model (exact coordinates). Engine = the remesher on the touched triangles;"
    echo "splice = matching, filling places, exact coordinates of new vertices (O(edit)); renumber = O(model)"
    echo "passes when numbers shift; model() s = the deferred hash of the edited mesh, once (O(mesh))."
    echo
    cat "$WORK/machine.txt"
    echo
  } > "$OUT/update.md"
  echo "" > "$OUT/update.csv"
  first=1
  for f in "${UPD[@]}"; do
    name=$(basename "$f" .off)
    log "update $name"
    "$BIN/tetratree_update_bench" "$f" --depths 4,6 --reps "$REPS" --drags "$DRAGS" --csv "$WORK/update_$name.csv" \
      | tee -a "$WORK/log/update_$name.log" | grep -v "^|---\|^| triangles" >> "$WORK/update_rows.md" || true
    if [ $first = 1 ]; then head -1 "$WORK/update_$name.csv" > "$OUT/update.csv"; first=0; fi
    tail -n +2 "$WORK/update_$name.csv" >> "$OUT/update.csv"
  done
  {
    echo "| triangles | depth | edit | moved | re-split | rebuild s | update s | speed-up | engine | splice | renumber | model() s | one-shot s | same |"
    echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    grep "^|" "$WORK/update_rows.md"
    echo
    grep "drag:\|session:" "$WORK/update_rows.md" | sed 's/^ */- /'
  } >> "$OUT/update.md"
  # The whole CLI run on its own: model file in, 1% of the vertices moved, files out.
  f="${UPD[0]}"
  name=$(basename "$f" .off)
  "$TT" remesh "$f" --depth 4 --exact-out "$WORK/upd.ttx" >/dev/null
  python3 - "$f" "$WORK/upd.edits" <<'PY'
import random, sys
pts = []
with open(sys.argv[1]) as fh:
    tok = [w for line in fh for w in line.split("#")[0].split()]
nv = int(tok[1]); i = 4
for k in range(nv):
    pts.append(tuple(float(x) for x in tok[i:i+3])); i += 3
random.seed(1)
with open(sys.argv[2], "w") as out:
    for v in random.sample(range(nv), max(1, nv // 100)):
        x, y, z = pts[v]
        out.write("v %d %.17g %.17g %.17g\n" % (v, x + 1e-4, y - 1e-4, z + 2e-4))
PY
  for r in $(seq 1 "$REPS"); do
    w=$(measure update "$name" d4 tetratree_update filtered 1 "$r" 900 -- "$TT" update "$WORK/upd.ttx" --input "$f" --edits "$WORK/upd.edits" --exact-out "$WORK/upd2.ttx" -o "$WORK/upd2.ply")
    echo "- CLI \`tetratree update\` on $name (depth 4, 1% moved, .ttx in, .ttx and .ply out), run $r: $w s wall" >> "$OUT/update.md"
    w=$(measure update "$name" d4 tetratree_remesh filtered 1 "$r" 900 -- "$TT" remesh "$f" --tree "$WORK/upd.ttx" --exact-out "$WORK/upd3.ttx" -o "$WORK/upd3.ply")
    echo "- CLI \`tetratree remesh --tree\` (a rebuild, same mesh and outputs), run $r: $w s wall" >> "$OUT/update.md"
  done
  rm -f "$WORK"/upd*.ttx "$WORK"/upd*.ply
fi

# --- queries -----------------------------------------------------------------
# Settings: uniform depths and adaptive N triangles per leaf (max depth 8); the
# report marks the fastest per mesh.
if has queries; then
  QMESHES=(sphere966 elephant knot1 fandisk camel)
  QPOINTS=1000000; QRAYS=10000; QSAMPLE=60; QSETS="d2,d3,d4,d5,d6,a16,a64"
  [ $QUICK = 1 ] && { QMESHES=(sphere966 elephant); QPOINTS=100000; QRAYS=2000; QSAMPLE=20; QSETS="d2,d5,a64"; }
  mkdir -p "$OUT/raw/queries"
  for name in "${QMESHES[@]}"; do
    f="$MESHDIR/$name.off"
    [ -f "$f" ] || continue
    log "queries $name"
    "$BIN/tetratree_query_bench" "$f" --points "$QPOINTS" --rays "$QRAYS" --sample "$QSAMPLE" --settings "$QSETS" \
      > "$OUT/raw/queries/$name.txt" 2> "$WORK/log/queries_$name.log" || log "queries $name failed"
  done
  if [ $QUICK = 0 ] && [ -f "$MESHDIR/camel.off" ]; then
    log "queries: camel subdivided 3 times (1.25M triangles)"
    "$BIN/tetratree_subdivide" "$MESHDIR/camel.off" "$WORK/camel_1m.off" 3 > /dev/null
    "$BIN/tetratree_query_bench" "$WORK/camel_1m.off" --points "$QPOINTS" --rays "$QRAYS" --sample 3 --epeck 20000 \
      --settings d6,d7,a16 > "$OUT/raw/queries/camel_1m.txt" 2> "$WORK/log/queries_camel_1m.log" || log "queries camel_1m failed"
  fi
  python3 "$ROOT/benchmarks/query_report.py" "$OUT/raw/queries" "$WORK/machine.txt" > "$OUT/queries.md"
fi

echo "load average at end: $(cut -d' ' -f1-3 /proc/loadavg)" >> "$WORK/machine.txt"
cp "$WORK/machine.txt" "$OUT/raw/machine.txt"
log "writing reports to $OUT"
REPORT_SECTIONS=$(echo "$SECTIONS" | tr ',' '\n' | grep -v '^queries$' | paste -sd, -)
[ -z "$REPORT_SECTIONS" ] || python3 "$ROOT/benchmarks/benchmark_report.py" --runs "$RUNS" --out "$OUT" \
  --machine "$WORK/machine.txt" --sections "$REPORT_SECTIONS"
if has scaling && [ -f "$OUT/scaling.dat" ]; then
  gnuplot -e "datafile='$OUT/scaling.dat'; outfile='$OUT/scaling.png'" "$ROOT/scripts/benchmark_plot.gp" ||
    log "gnuplot failed"
fi
log "done: $OUT"
