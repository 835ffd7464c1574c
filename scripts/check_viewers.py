#!/usr/bin/python3
"""Reads tetratree's viewer files back with the viewers' own readers.

Usage: check_viewers.py DIR, where DIR holds (from scripts/check_viewers.sh):
  m.vtp          remesh -o m.vtp
  m.ply          remesh -o m.ply --face-colors leaf (binary)
  m_ascii.ply    the same PLY in ASCII (the reference values, parsed here)
  m_meshlab.ply  m.ply loaded and saved again by meshlabserver (optional)
Checks: VTK's vtkXMLPolyDataReader sees the points, the triangles, the cell
arrays node, root, source, case equal to the PLY's face properties and the
point arrays support_kind, support_a, support_b; VTK's vtkPLYReader and
MeshLab see the face colours of the PLY, face by face. Exit 1 on a mismatch.
"""
import sys

from vtkmodules.vtkIOPLY import vtkPLYReader
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader


def parse_ascii_ply(path):
    with open(path) as f:
        lines = f.read().split("\n")
    i, nv, nf, props = 0, 0, 0, []
    while lines[i] != "end_header":
        t = lines[i].split()
        if t[:2] == ["element", "vertex"]:
            nv = int(t[2])
        if t[:2] == ["element", "face"]:
            nf = int(t[2])
        if t[0] == "property" and nf:
            props.append(t[-1])
        i += 1
    faces = []
    for line in lines[i + 1 + nv : i + 1 + nv + nf]:
        v = [int(x) for x in line.split()]
        f = dict(zip(props[1:], v[4:]))
        f["tri"] = v[1:4]
        faces.append(f)
    return nv, faces


def root_of(key):
    depth = (key.bit_length() - 6) // 2 + 1
    return (key >> (2 * (depth - 1))) - 32


def fail(msg):
    print("check_viewers: FAIL: " + msg)
    sys.exit(1)


def main(d):
    nv, faces = parse_ascii_ply(d + "/m_ascii.ply")
    # VTK XML PolyData.
    r = vtkXMLPolyDataReader()
    r.SetFileName(d + "/m.vtp")
    r.Update()
    o = r.GetOutput()
    if o.GetNumberOfPoints() != nv or o.GetNumberOfCells() != len(faces):
        fail("vtp: %d points / %d cells, expected %d / %d" % (o.GetNumberOfPoints(), o.GetNumberOfCells(), nv, len(faces)))
    cd, pd = o.GetCellData(), o.GetPointData()
    for name in ("node", "root", "source", "case"):
        if cd.GetArray(name) is None:
            fail("vtp: no cell array " + name)
    for name in ("support_kind", "support_a", "support_b"):
        if pd.GetArray(name) is None:
            fail("vtp: no point array " + name)
    for t, f in enumerate(faces):
        cell = o.GetCell(t)
        ids = [cell.GetPointId(k) for k in range(cell.GetNumberOfPoints())]
        if ids != f["tri"]:
            fail("vtp: cell %d has points %s, PLY %s" % (t, ids, f["tri"]))
        for name, want in (("node", f["node"]), ("root", root_of(f["node"])), ("source", f["source"]), ("case", f["case"])):
            got = int(cd.GetArray(name).GetTuple1(t))
            if got != want:
                fail("vtp: cell %d %s = %d, expected %d" % (t, name, got, want))
    kinds = [int(pd.GetArray("support_kind").GetTuple1(i)) for i in range(nv)]
    print("vtp (vtkXMLPolyDataReader): %d points, %d triangles, cell data %s, point data %s; %d input, %d edge, %d face vertices"
          % (nv, len(faces), [cd.GetArrayName(i) for i in range(cd.GetNumberOfArrays())],
             [pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())], kinds.count(0), kinds.count(1), kinds.count(2)))

    # Face colours of the PLY as VTK and MeshLab see them.
    def colours(path, who):
        p = vtkPLYReader()
        p.SetFileName(path)
        p.Update()
        q = p.GetOutput()
        a = q.GetCellData().GetArray("RGB") or q.GetCellData().GetArray("RGBA")
        if a is None or q.GetNumberOfCells() != len(faces):
            fail("%s: no per-face colours or %d faces (expected %d)" % (who, q.GetNumberOfCells(), len(faces)))
        for t, f in enumerate(faces):
            got = [int(x) for x in a.GetTuple(t)[:3]]
            if got != [f["red"], f["green"], f["blue"]]:
                fail("%s: face %d colour %s, expected %s" % (who, t, got, [f["red"], f["green"], f["blue"]]))
        print("%s: %d faces, every face colour as written" % (who, len(faces)))

    colours(d + "/m.ply", "ply (vtkPLYReader)")
    import os
    if os.path.exists(d + "/m_meshlab.ply"):
        colours(d + "/m_meshlab.ply", "ply (meshlabserver load + save, read by vtkPLYReader)")
    print("check_viewers: OK")


if __name__ == "__main__":
    main(sys.argv[1])
