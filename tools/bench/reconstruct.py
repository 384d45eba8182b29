#!/usr/bin/python3
"""Benchmark: surfaces of Colin27's right hemisphere from its serial contours.

In one invocation, on the same contour stacks (out/contours/{pial,white}.json of `brainforest build`):
  * ours: `brainforest reconstruct` per surface (Delaunay between sections, every guarantee checked):
    wall time and peak resident memory (GNU time), vertex/triangle counts, genus, guarantees;
  * VTK: vtkVoxelContoursToSurfaceFilter (python3-vtk9) on the same contours, in section coordinates
    scaled to the 0.5 mm voxel grid and jittered by 1e-3 voxel (its scan-line quirk, docs data.md),
    then vtkCleanPolyData (it leaves duplicated points at chunk seams): wall time in this process; its
    output sits on the filter's own grid origin and is aligned by bounding-box centre (approximate);
  * reference: marching cubes (vtkMarchingCubes at 0.5) of the solid the contours were cut from
    (out/segment/{pial,white}.nii.gz), mapped to world mm by the NIfTI sform, i.e. the same 0.5 iso-
    surface of the trilinear mask whose sections the contours are;
  * distances of each surface to the reference, both ways (vtkDistancePolyDataFilter: point to
    surface), p50 / p95 / max in mm;
  * counts against the thesis (outer 69K vertices / 136K triangles, inner 35K / 77K).
The machine is shared: compare ratios, not absolute times.

usage: tools/bench/reconstruct.py [--input DIR] [--brainforest PATH] [--work DIR] [--json OUT.json]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import nibabel
import numpy as np
import vtk
from vtk.util import numpy_support

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
THESIS = {"pial": (69000, 136000), "white": (35000, 77000)}


def timed_command(cmd):
    with tempfile.NamedTemporaryFile("r", suffix=".time") as t:
        t0 = time.perf_counter()
        r = subprocess.run(["/usr/bin/time", "-f", "%M", "-o", t.name] + cmd, capture_output=True, text=True)
        wall = time.perf_counter() - t0
        peak = int(t.read().split()[-1]) / 1024.0
        return r, wall, peak


def read_ply(path):
    reader = vtk.vtkPLYReader()
    reader.SetFileName(path)
    reader.Update()
    return reader.GetOutput()


def reference_surface(nifti):
    img = nibabel.load(nifti)
    data = np.asarray(img.dataobj, dtype=np.float32)
    image = vtk.vtkImageData()
    image.SetDimensions(*data.shape)
    image.GetPointData().SetScalars(numpy_support.numpy_to_vtk(data.ravel(order="F"), deep=True))
    mc = vtk.vtkMarchingCubes()
    mc.SetInputData(image)
    mc.SetValue(0, 0.5)
    mc.ComputeNormalsOff()
    transform = vtk.vtkTransform()
    transform.SetMatrix(img.affine.ravel().tolist())
    tf = vtk.vtkTransformPolyDataFilter()
    tf.SetInputConnection(mc.GetOutputPort())
    tf.SetTransform(transform)
    tf.Update()
    return tf.GetOutput()


def vtk_contours_surface(stack_path, voxel=0.5):
    """vtkVoxelContoursToSurfaceFilter on the stack; returns (polydata in world mm, seconds)."""
    stack = json.load(open(stack_path))
    frame = stack["frame"]
    origin, u, v, n = (np.array(frame[k], dtype=float) for k in ("origin", "u", "v", "normal"))
    sections = stack["sections"]
    offsets = np.array([s["offset"] for s in sections])
    spacing = float(np.median(np.diff(offsets)))
    points, lines = vtk.vtkPoints(), vtk.vtkCellArray()
    rng = np.random.default_rng(1)
    for k, s in enumerate(sections):
        for c in s["contours"]:
            c = np.asarray(c, dtype=float) / voxel + rng.uniform(-1e-3, 1e-3, (len(c), 2))
            ids = []
            for p in c:
                ids.append(points.InsertNextPoint(p[0], p[1], float(k)))
            lines.InsertNextCell(len(ids))
            for i in ids:
                lines.InsertCellPoint(i)
    poly = vtk.vtkPolyData()
    poly.SetPoints(points)
    poly.SetPolys(lines)  # closed polygons: given as lines, the filter returns nothing
    t0 = time.perf_counter()
    f = vtk.vtkVoxelContoursToSurfaceFilter()
    f.SetInputData(poly)
    f.SetSpacing(voxel, voxel, spacing)
    clean = vtk.vtkCleanPolyData()
    clean.SetInputConnection(f.GetOutputPort())
    clean.Update()
    seconds = time.perf_counter() - t0
    out = clean.GetOutput()
    # The output is scaled by the spacing but shifted to the filter's own grid
    # origin: align the centre of its bounding box with the centre of the
    # input contours' box in (u, v, k * spacing) (the shift is the same on
    # both sides of the box, the end caps included), then map to world mm.
    pts = numpy_support.vtk_to_numpy(out.GetPoints().GetData()).astype(float)
    uv = np.concatenate([np.asarray(c, dtype=float) for s in sections for c in s["contours"]])
    ks = [k for k, s in enumerate(sections) if s["contours"]]
    lo = np.array([uv[:, 0].min(), uv[:, 1].min(), ks[0] * spacing])
    hi = np.array([uv[:, 0].max(), uv[:, 1].max(), ks[-1] * spacing])
    pts += 0.5 * (lo + hi) - 0.5 * (pts.min(axis=0) + pts.max(axis=0))
    world = origin + np.outer(pts[:, 2] + offsets[0], n) + np.outer(pts[:, 0], u) + np.outer(pts[:, 1], v)
    out.GetPoints().SetData(numpy_support.numpy_to_vtk(world, deep=True))
    return out, seconds


def distances(a, b):
    """Unsigned distances from the points of a to the surface b."""
    f = vtk.vtkDistancePolyDataFilter()
    f.SetInputData(0, a)
    f.SetInputData(1, b)
    f.SignedDistanceOff()
    f.ComputeSecondDistanceOff()
    f.Update()
    return np.abs(numpy_support.vtk_to_numpy(f.GetOutput().GetPointData().GetArray("Distance")))


def stats(a, b):
    d = np.concatenate([distances(a, b), distances(b, a)])
    return {"p50_mm": float(np.percentile(d, 50)), "p95_mm": float(np.percentile(d, 95)), "max_mm": float(d.max())}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--input", default=os.path.join(ROOT, "out"), help="output directory of `brainforest build`")
    ap.add_argument("--brainforest", default=os.path.join(ROOT, "build/native/native/brainforest"))
    ap.add_argument("--work", default=None)
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    work = args.work or tempfile.mkdtemp(prefix="bench-reconstruct-")
    os.makedirs(work, exist_ok=True)
    rows, total_time, peak = {}, 0.0, 0.0
    for name in ("pial", "white"):
        stack = os.path.join(args.input, "contours", name + ".json")
        ply, report = os.path.join(work, name + ".ply"), os.path.join(work, name + ".json")
        r, wall, mem = timed_command([args.brainforest, "reconstruct", "--quiet", "--contours", stack, "--out", ply,
                                      "--report", report])
        total_time += wall
        peak = max(peak, mem)
        rep = json.load(open(report)) if os.path.exists(report) else {}
        row = {"ours": {"ok": r.returncode == 0, "message": r.stderr.strip().splitlines()[-1] if r.returncode else "",
                        "time_s": wall, "peak_mib": mem, "vertices": rep.get("vertices"),
                        "triangles": rep.get("triangles"), "genus": rep.get("genus"),
                        "components": rep.get("components"),
                        "guarantees": rep.get("guarantees", {}).get("first_failure")}}
        ref = reference_surface(os.path.join(args.input, "segment", name + ".nii.gz"))
        vtk_surf, vtk_s = vtk_contours_surface(stack)
        row["vtk"] = {"time_s": vtk_s, "vertices": vtk_surf.GetNumberOfPoints(), "triangles": vtk_surf.GetNumberOfCells()}
        row["vtk"].update(stats(vtk_surf, ref))
        if r.returncode == 0:
            ours = read_ply(ply)
            row["ours"].update(stats(ours, ref))
        row["time_ratio_ours_over_vtk"] = wall / vtk_s if vtk_s > 0 else None
        row["thesis"] = {"vertices": THESIS[name][0], "triangles": THESIS[name][1]}
        row["reference"] = {"vertices": ref.GetNumberOfPoints(), "triangles": ref.GetNumberOfCells()}
        rows[name] = row
    result = {"surfaces": rows, "total_time_s": total_time, "peak_mib": peak,
              "goals": {"time_s": 60, "peak_mib": 4096, "p95_mm": 0.5}}
    text = json.dumps(result, indent=2)
    print(text)
    if args.json:
        with open(args.json, "w") as f:
            f.write(text + "\n")
    print("\n| surface | ours V / T | thesis V / T | ours time s | peak MiB | VTK time s | ratio | ours p50/p95/max | "
          "VTK p50/p95/max | genus |", file=sys.stderr)
    for name, row in rows.items():
        o, v = row["ours"], row["vtk"]
        fmt = lambda x: "%.2f/%.2f/%.2f" % (x["p50_mm"], x["p95_mm"], x["max_mm"]) if "p50_mm" in x else "-"
        print("| %s | %s / %s | %d / %d | %.1f | %.0f | %.2f | %.1f | %s | %s | %s |" % (
            name, o["vertices"], o["triangles"], row["thesis"]["vertices"], row["thesis"]["triangles"], o["time_s"],
            o["peak_mib"], v["time_s"], row["time_ratio_ours_over_vtk"], fmt(o), fmt(v),
            o["genus"] if o["ok"] else "failed: " + str(o["guarantees"])), file=sys.stderr)


if __name__ == "__main__":
    main()
