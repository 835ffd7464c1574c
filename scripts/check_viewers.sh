#!/usr/bin/env bash
# Reads tetratree's viewer outputs back with the viewers' own readers: the
# .vtp with VTK's vtkXMLPolyDataReader (python3-vtk9), the PLY face colours
# with VTK's vtkPLYReader and with MeshLab (meshlabserver under xvfb-run).
# Installs those Debian packages first if missing (about 95 s here: they are
# not in setup.sh, which every user runs). Needs ./build/tetratree
# (scripts/setup.sh). Called by .ci/run.
set -euo pipefail
cd "$(dirname "$0")/.."
PACKAGES="python3-vtk9 meshlab xvfb xauth"
. scripts/packages.sh
# shellcheck disable=SC2086
install_missing check_viewers $PACKAGES
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
mesh=data/meshes/sphere966.off
./build/tetratree remesh "$mesh" --depth 3 -o "$dir/m.vtp"
./build/tetratree remesh "$mesh" --depth 3 -o "$dir/m.ply" --face-colors leaf
./build/tetratree remesh "$mesh" --depth 3 -o "$dir/m_ascii.ply" --face-colors leaf --ascii
# MeshLab loads the PLY and saves it again with face colours (-m fc).
xvfb-run -a meshlabserver -i "$dir/m.ply" -o "$dir/m_meshlab.ply" -m fc > "$dir/meshlab.log" 2>&1 ||
  { cat "$dir/meshlab.log"; echo "check_viewers: FAIL: meshlabserver"; exit 1; }
grep -E "loaded has" "$dir/meshlab.log" | sed 's/^/meshlab: /'
/usr/bin/python3 scripts/check_viewers.py "$dir"
