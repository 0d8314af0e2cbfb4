#!/usr/bin/env python3
"""Checks a run folder's body output: bodies.csv and the bodies.pvd surfaces, read back by
VTK's own XML reader (as ParaView would).

Usage: check_bodies.py RUN_DIR BODY_COUNT
Checks: bodies.csv has the documented header, one row per body per frame with finite values
and unit quaternions, the names of summary.json; every bodies.pvd frame parses, has triangle
cells with cell data 'body' and point data 'velocity', and its surface lies around the centre
that bodies.csv gives for the same frame.
"""
import csv
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

import vtk  # Debian's python3-vtk9

HEADER = "time,name,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz"


def fail(msg):
    print("check_bodies: FAIL: " + msg)
    sys.exit(1)


def main():
    run_dir, count = sys.argv[1], int(sys.argv[2])
    path = os.path.join(run_dir, "bodies.csv")
    with open(path) as f:
        header = f.readline().strip()
        if header != HEADER:
            fail(f"{path}: header {header!r}, expected {HEADER!r}")
        rows = list(csv.reader(f))
    names = [b["name"] for b in json.load(open(os.path.join(run_dir, "summary.json")))["bodies"]]
    if len(names) != count:
        fail(f"summary.json lists {len(names)} bodies, expected {count}")
    if len(rows) % count != 0 or not rows:
        fail(f"{path}: {len(rows)} rows is not a whole number of frames of {count} bodies")
    frames = [rows[i:i + count] for i in range(0, len(rows), count)]
    for frame in frames:
        if [r[1] for r in frame] != names:
            fail(f"{path}: body names {[r[1] for r in frame]} differ from {names}")
        for r in frame:
            values = [float(v) for v in [r[0]] + r[2:]]
            if len(values) != 14 or not all(math.isfinite(v) for v in values):
                fail(f"{path}: bad row {r}")
            q = values[4:8]
            if abs(math.sqrt(sum(v * v for v in q)) - 1.0) > 1e-4:
                fail(f"{path}: quaternion {q} is not a unit quaternion")

    pvd = os.path.join(run_dir, "bodies.pvd")
    datasets = ET.parse(pvd).getroot().find("Collection").findall("DataSet")
    if len(datasets) != len(frames):
        fail(f"{pvd} lists {len(datasets)} frames, bodies.csv has {len(frames)}")
    for d, frame in zip(datasets, frames):
        if abs(float(d.get("timestep")) - float(frame[0][0])) > 1e-6:
            fail(f"{pvd}: frame time {d.get('timestep')} differs from bodies.csv {frame[0][0]}")
        file = os.path.join(run_dir, d.get("file"))
        reader = vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(file)
        reader.Update()
        if reader.GetErrorCode() != 0:
            fail(f"VTK could not read {file}")
        grid = reader.GetOutput()
        cells = grid.GetNumberOfCells()
        body = grid.GetCellData().GetArray("body")
        vel = grid.GetPointData().GetArray("velocity")
        if cells == 0 or body is None or body.GetNumberOfTuples() != cells:
            fail(f"{file}: {cells} cells, cell data 'body' missing or malformed")
        if vel is None or vel.GetNumberOfComponents() != 3:
            fail(f"{file}: point data 'velocity' missing or malformed")
        if any(grid.GetCellType(c) != 5 for c in range(cells)):
            fail(f"{file}: cells are not all triangles")
        # Mean of each body's vertices near its centre of mass (within 1 mm).
        sums = {}
        for c in range(cells):
            k = int(body.GetTuple1(c))
            ids = grid.GetCell(c).GetPointIds()
            for j in range(3):
                p = grid.GetPoint(ids.GetId(j))
                s = sums.setdefault(k, [0.0, 0.0, 0.0, 0])
                s[0] += p[0]; s[1] += p[1]; s[2] += p[2]; s[3] += 1
        for k, r in enumerate(frame):
            s = sums.get(k)
            centre = [float(v) for v in r[2:5]]
            if s is None or any(abs(s[a] / s[3] - centre[a]) > 1e-3 for a in range(3)):
                fail(f"{file}: body {k}'s surface is not around its centre {centre}")
    print(f"check_bodies: OK: {len(frames)} frames of {count} bodies")


main()
