#!/usr/bin/python3
"""Benchmark: does the reconstruction reach the segmented solids' topology for every section axis and spacing?

For each solid of `brainforest build` (out/segment/{white,pial}.nii.gz: topological balls, their digital topology
recounted in out/segment/segment.json), each section axis (x, y, z) and each spacing (0.5 ... 1.0 mm), cuts
the contours (`brainforest contours`), reconstructs them as `build` does (`reconstruct --open-cavities
--cut-tunnels --solid-topology 1,0,0`) and prints a table: components, genus and cavities of the surface
counted by VTK (vtkPLYReader; connectivity filter; chi = V - E + F per component, genus = (2 - chi) / 2 for a
closed component; a cavity is a component inside another), next to the reconstruction's own report and
the solid's digital topology, with the wall time of each step.  The surface is written even when a guarantee
fails (--report keeps the counts; the run keeps the reconstruct report), so that the table shows what the
sections gave.

usage: tools/bench/topology_sweep.py [--input OUT] [--brainforest PATH] [--axes xyz] [--spacings 0.5,...]
                                     [--surfaces white,pial] [--work DIR] [--json OUT.json]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def vtk_topology(ply):
    """Components, total genus and cavities of a closed triangle mesh, counted with VTK alone."""
    reader = vtk.vtkPLYReader()
    reader.SetFileName(ply)
    conn = vtk.vtkPolyDataConnectivityFilter()
    conn.SetInputConnection(reader.GetOutputPort())
    conn.SetExtractionModeToAllRegions()
    conn.ColorRegionsOn()
    conn.Update()
    out = conn.GetOutput()
    polys = vtk_to_numpy(out.GetPolys().GetData()).reshape(-1, 4)[:, 1:]
    # The region of a triangle is that of its vertices (the filter labels points).
    regions = vtk_to_numpy(out.GetPointData().GetArray("RegionId"))[polys[:, 0]]
    points = vtk_to_numpy(out.GetPoints().GetData()).astype(np.float64)
    genus, volumes = 0, []
    for r in range(conn.GetNumberOfExtractedRegions()):
        tri = polys[regions == r]
        verts = np.unique(tri)
        edges = np.sort(np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
        e = len(np.unique(edges, axis=0))
        chi = len(verts) - e + len(tri)
        genus += (2 - chi) // 2
        a, b, c = points[tri[:, 0]], points[tri[:, 1]], points[tri[:, 2]]
        volumes.append(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)
    cavities = sum(1 for v in volumes if v < 0)
    return {"components": conn.GetNumberOfExtractedRegions(), "genus": int(genus), "cavities": cavities}


def run(cmd):
    t0 = time.monotonic()
    p = subprocess.run(cmd, capture_output=True, text=True)
    return p, time.monotonic() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--input", default=os.path.join(ROOT, "out"))
    ap.add_argument("--brainforest", default=os.path.join(ROOT, "build/native/native/brainforest"))
    ap.add_argument("--axes", default="xyz")
    ap.add_argument("--spacings", default="0.5,0.6,0.7,0.8,0.9,1.0")
    ap.add_argument("--surfaces", default="white,pial")
    ap.add_argument("--work", default=None)
    ap.add_argument("--json", default=None)
    a = ap.parse_args()
    seg = json.load(open(os.path.join(a.input, "segment", "segment.json")))
    work = a.work or tempfile.mkdtemp(prefix="bf_topology_")
    os.makedirs(work, exist_ok=True)
    rows = []
    print("%-6s %-4s %7s | %-10s | %-10s | %-10s | %8s %8s  %s" % (
        "solid", "axis", "spacing", "digital", "vtk", "report", "cut_s", "recon_s", "first failure"))
    for name in a.surfaces.split(","):
        digital = seg[name]
        d = (digital["components"], digital["genus"], digital["cavities"])
        for axis in a.axes:
            for spacing in [float(s) for s in a.spacings.split(",")]:
                tag = "%s_%s_%.1f" % (name, axis, spacing)
                stack, ply, rep = (os.path.join(work, tag + ext) for ext in (".json", ".ply", ".report.json"))
                p, cut_s = run([a.brainforest, "contours", "--quiet", "--solid",
                                os.path.join(a.input, "segment", name + ".nii.gz"), "--axis", axis,
                                "--spacing", str(spacing), "--name", name, "--out", stack])
                if p.returncode != 0:
                    sys.exit("contours failed: " + p.stderr.strip())
                p, recon_s = run([a.brainforest, "reconstruct", "--quiet", "--contours", stack, "--out", ply,
                                  "--open-cavities", "--cut-tunnels", "--report", rep])
                report = json.load(open(rep)) if os.path.exists(rep) else {}
                g = report.get("guarantees", {})
                r = (g.get("components"), g.get("genus"), g.get("cavities"))
                v = vtk_topology(ply) if os.path.exists(ply) else None
                vt = (v["components"], v["genus"], v["cavities"]) if v else None
                failure = g.get("first_failure", "reconstruct failed: " + p.stderr.strip()[-80:])
                # The solid topology is checked here against the digital one, not passed to reconstruct, so
                # that every surface is written and counted by VTK too.
                if not failure and r != d:
                    failure = "solid-topology"
                rows.append({"solid": name, "axis": axis, "spacing_mm": spacing, "digital": d, "vtk": vt,
                             "report": r, "contours_s": round(cut_s, 1), "reconstruct_s": round(recon_s, 1),
                             "first_failure": failure})
                fmt = lambda t: "-" if t is None else "%s,%s,%s" % t
                print("%-6s %-4s %7.1f | %-10s | %-10s | %-10s | %8.1f %8.1f  %s" % (
                    name, axis, spacing, fmt(d), fmt(vt), fmt(r), cut_s, recon_s, failure or "-"), flush=True)
                for f in (stack, ply):
                    if os.path.exists(f):
                        os.remove(f)
    met = sum(1 for r in rows if r["vtk"] == r["digital"] and not r["first_failure"])
    print("%d of %d surfaces reach the solid's topology (components, genus, cavities)" % (met, len(rows)))
    if a.json:
        json.dump(rows, open(a.json, "w"), indent=1)


if __name__ == "__main__":
    main()
