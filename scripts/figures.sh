#!/usr/bin/env bash
# The pictures of the README's "Pictures" section, for the shipped sphere:
# the paper's Figure 5 at depth 3 (input with its shared triangles in green,
# beside the model coloured by leaf) and Figure 9 (growth with the depth, and
# the case distribution per depth), into docs/figures/. Needs ./build/tetratree
# (scripts/setup.sh) and gnuplot. The outputs are committed; rerunning gives
# the same bytes.
set -euo pipefail
cd "$(dirname "$0")/.."
out=docs/figures
mkdir -p "$out"
t=./build/tetratree
mesh=data/meshes/sphere966.off
$t render "$mesh" --depth 3 --before-after --edges --size 480x420 --view 30,20 -o "$out/sphere_d3_before_after.png"
$t render "$mesh" --depth 1 --before-after --edges --size 480x420 --view 30,20 -o "$out/sphere_d1_before_after.png"
$t render "$mesh" --depth 3 --color case --edges --size 480x420 --view 30,20 -o "$out/sphere_d3_case.png"
$t table "$mesh" data/meshes/mesh_with_border.off --depths 1-6 --format csv -o "$out/growth_table.csv" --plot "$out/growth.png"
ls -l "$out"
