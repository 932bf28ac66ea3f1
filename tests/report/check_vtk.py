#!/usr/bin/env python3
"""Reads dssdem's VTK snapshot with VTK's own XML reader (Debian's python3-vtk9) and compares it
with what the C++ side wrote into expected.json: counts, every ball's values, every contact's
forces, the walls' geometry and the .pvd series. Exits non-zero with a list of mismatches.

usage: check_vtk.py VTK_FIXTURE_WRITER WORK_DIR
"""
import json
import math
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

from vtkmodules.vtkCommonCore import vtkIdList
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

problems = []


def check(condition, message):
    if not condition:
        problems.append(message)
    return condition


def close(a, b, tol=1e-12):
    """Relative closeness; the files hold the C++ doubles bit for bit, so only rounding of the
    JSON text (17 digits) separates them."""
    return abs(a - b) <= tol * max(1.0, abs(a), abs(b))


def read(path):
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    check(reader.GetErrorCode() == 0, f"{path}: VTK reader error code {reader.GetErrorCode()}")
    return reader.GetOutput()


def array(data, name, where):
    """The named array as a list of tuples (or of numbers for one component), and its VTK type."""
    a = data.GetArray(name)
    if not check(a is not None, f"{where}: no array {name}"):
        return None
    n, c = a.GetNumberOfTuples(), a.GetNumberOfComponents()
    values = [a.GetTuple(k) if c > 1 else a.GetTuple1(k) for k in range(n)]
    return Array(values, a.GetDataTypeAsString(), c)


class Array(list):
    def __init__(self, values, vtk_type, components):
        super().__init__(values)
        self.vtk_type = vtk_type
        self.components = components


def points_of(data):
    p = data.GetPoints()
    return [p.GetPoint(k) for k in range(data.GetNumberOfPoints())]


def main():
    writer, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    subprocess.run([writer, work], check=True)
    with open(os.path.join(work, "expected.json")) as f:
        expected = json.load(f)

    # --- balls
    balls = read(os.path.join(work, "snap_balls.vtp"))
    n = len(expected["balls"])
    check(n > 0, "the fixture has no balls")
    check(balls.GetNumberOfPoints() == n, f"balls: {balls.GetNumberOfPoints()} points, expected {n}")
    check(balls.GetNumberOfVerts() == n, f"balls: {balls.GetNumberOfVerts()} vertices, expected {n}")
    pd = balls.GetPointData()
    ids = array(pd, "id", "balls")
    radius = array(pd, "radius_m", "balls")
    velocity = array(pd, "velocity_m_s", "balls")
    force = array(pd, "force_N", "balls")
    coordination = array(pd, "coordination", "balls")
    wall_contacts = array(pd, "wall_contacts", "balls")
    points = points_of(balls)
    if ids is not None:
        check(ids.vtk_type in ("long long", "long", "idtype"), f"balls: id is {ids.vtk_type}, expected Int64")
        row_of = {int(i): k for k, i in enumerate(ids)}
        check(len(row_of) == n, "balls: ids are not unique")
        for b in expected["balls"]:
            k = row_of.get(b["id"])
            if not check(k is not None, f"balls: id {b['id']} missing"):
                continue
            for axis in range(3):
                check(close(points[k][axis], b["x"][axis]), f"ball {b['id']}: position[{axis}]")
                check(close(velocity[k][axis], b["v"][axis]), f"ball {b['id']}: velocity[{axis}]")
                check(close(force[k][axis], b["f"][axis]), f"ball {b['id']}: force[{axis}]")
            check(close(radius[k], b["r"]), f"ball {b['id']}: radius")
            check(int(coordination[k]) == b["coordination"],
                  f"ball {b['id']}: coordination {coordination[k]}, expected {b['coordination']}")
            check(int(wall_contacts[k]) == b["wall_contacts"], f"ball {b['id']}: wall_contacts")
    fd = balls.GetFieldData()
    t = fd.GetArray("TIME")
    if check(t is not None, "balls: no TIME field"):
        check(close(t.GetValue(0), expected["time_s"]), "balls: TIME")
    g = fd.GetArray("gamma_pct")
    if check(g is not None, "balls: no gamma_pct field"):
        check(close(g.GetValue(0), expected["gamma_pct"]), "balls: gamma_pct")
    check(sum(b["wall_contacts"] for b in expected["balls"]) > 0, "the fixture has no wall contacts")

    # --- contacts: one line per touching pair, between the two balls' points
    contacts = read(os.path.join(work, "snap_contacts.vtp"))
    m = len(expected["contacts"])
    check(m > 0, "the fixture has no contacts")
    check(contacts.GetNumberOfLines() == m, f"contacts: {contacts.GetNumberOfLines()} lines, expected {m}")
    cids = array(contacts.GetPointData(), "id", "contacts")
    fn = array(contacts.GetCellData(), "normal_force_N", "contacts")
    fs = array(contacts.GetCellData(), "shear_force_N", "contacts")
    if cids is not None and fn is not None and fs is not None:
        check(len(fs) == m and fs.components == 3,
              f"contacts: shear_force_N holds {len(fs)} x {fs.components}, expected {m} x 3")
        by_pair = {}
        lines = contacts.GetLines()
        lines.InitTraversal()
        cell = vtkIdList()
        k = 0
        while lines.GetNextCell(cell):
            a, b = int(cids[cell.GetId(0)]), int(cids[cell.GetId(1)])
            by_pair[(a, b)] = k
            k += 1
        for c in expected["contacts"]:
            k = by_pair.get((c["id1"], c["id2"]))
            if not check(k is not None, f"contact {c['id1']}-{c['id2']} missing"):
                continue
            check(close(fn[k], c["fn"]), f"contact {c['id1']}-{c['id2']}: normal force {fn[k]} vs {c['fn']}")
            for axis in range(3):
                check(close(fs[k][axis], c["fs"][axis]), f"contact {c['id1']}-{c['id2']}: shear[{axis}]")
        check(any(abs(v) > 0 for row in fs for v in row), "contacts: every shear force is zero")

    # --- walls: planes as one quad in their plane, the cylinder as triangles on its surface
    walls = read(os.path.join(work, "snap_walls.vtp"))
    index = array(walls.GetCellData(), "wall_index", "walls")
    wall_force = array(walls.GetCellData(), "wall_force_N", "walls")
    pts = points_of(walls)
    n_plane = sum(1 for w in expected["walls"] if w["type"] == "plane")
    n_cyl = sum(1 for w in expected["walls"] if w["type"] == "cylinder")
    check(walls.GetNumberOfPolys() == n_plane + 144 * n_cyl,
          f"walls: {walls.GetNumberOfPolys()} polygons, expected {n_plane} quads + {144 * n_cyl} triangles")
    if index is not None and wall_force is not None:
        for c in range(walls.GetNumberOfCells()):
            w = expected["walls"][int(index[c])]
            for axis in range(3):
                check(close(wall_force[c][axis], w["force"][axis]), f"wall cell {c}: force[{axis}]")
            ids_ = walls.GetCell(c).GetPointIds()
            for q in range(ids_.GetNumberOfIds()):
                p = pts[ids_.GetId(q)]
                if w["type"] == "plane":
                    d = sum((p[a] - w["point"][a]) * w["normal"][a] for a in range(3))
                    check(abs(d) < 1e-12, f"wall {w['name']}: a quad corner is {d} m off its plane")
                else:
                    rel = [p[a] - w["center"][a] for a in range(3)]
                    along = sum(rel[a] * w["axis"][a] for a in range(3))
                    rho = math.sqrt(sum((rel[a] - along * w["axis"][a]) ** 2 for a in range(3)))
                    check(abs(rho - w["radius"]) < 1e-12, f"wall {w['name']}: a vertex at {rho} m from the axis")

    # --- the .pvd: three parts at one time, files that exist and load
    tree = ET.parse(os.path.join(work, "series.pvd"))
    sets = tree.getroot().findall("./Collection/DataSet")
    check(len(sets) == 3, f"series.pvd: {len(sets)} DataSet entries, expected 3")
    check(sorted(int(s.get("part")) for s in sets) == [0, 1, 2], "series.pvd: parts are not 0, 1, 2")
    for s in sets:
        check(close(float(s.get("timestep")), expected["time_s"]), "series.pvd: timestep")
        check(os.path.exists(os.path.join(work, s.get("file"))), f"series.pvd: {s.get('file')} missing")

    if problems:
        print(f"{len(problems)} problem(s):")
        for p in problems[:50]:
            print("  " + p)
        return 1
    print(f"VTK round trip: {n} balls, {m} contacts, {walls.GetNumberOfPolys()} wall polygons match")
    return 0


if __name__ == "__main__":
    sys.exit(main())
