#!/usr/bin/python3
"""Benchmark: surfaces of Colin27's right hemisphere from its serial contours.

In one invocation, on the same contour stacks (out/contours/{pial,white}.json of `brainforest build`):
  * ours: `brainforest reconstruct` per surface (Delaunay between sections, every guarantee checked), both
    surfaces at the same time as `brainforest build` runs them (parallelInvoke, one thread each; --sequential
    runs one after the other): per surface wall time, CPU time (user + sys) and peak resident memory (GNU
    time), the reconstruct / check split of its report (check = guarantee counts + self-intersection), and the
    wall time of the whole (the goal: <= 60 s and <= 4 GiB for both);
  * VTK: vtkVoxelContoursToSurfaceFilter (python3-vtk9) on the same contours, in section coordinates
    scaled to the 0.5 mm voxel grid and jittered by 1e-3 voxel (its scan-line quirk, docs data.md),
    then vtkCleanPolyData (it leaves duplicated points at chunk seams): wall time in this process, after
    ours (never overlapping it); its output sits on the filter's own grid origin and is aligned by
    bounding-box centre (approximate);
  * reference: marching cubes (vtkMarchingCubes at 0.5) of the solid the contours were cut from
    (out/segment/{pial,white}.nii.gz), mapped to world mm by the NIfTI sform, i.e. the same 0.5 iso-
    surface of the trilinear mask whose sections the contours are;
  * distances of each surface to the reference, both ways (vtkDistancePolyDataFilter: point to
    surface), p50 / p95 / max in mm (--no-distances skips them and the reference);
  * counts against the thesis (outer 69K vertices / 136K triangles, inner 35K / 77K).
--repeat N runs ours and VTK N times and reports medians (the machine is shared: compare ratios, not
absolute times).  --input is the output directory of `brainforest build`, or any directory holding
{pial,white}.json (and segment/{pial,white}.nii.gz for the reference).

usage: tools/bench/reconstruct.py [--input DIR] [--brainforest PATH] [--work DIR] [--json OUT.json]
                                  [--sequential] [--repeat N] [--no-distances]
"""
import argparse
import json
import os
import statistics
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


def start_timed(cmd, time_path):
    """Starts cmd under GNU time; returns the process."""
    return subprocess.Popen(["/usr/bin/time", "-f", "%e %U %S %M", "-o", time_path] + cmd,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def finish_timed(proc, time_path):
    """Waits for proc; returns (returncode, stderr, wall s, cpu s, peak MiB)."""
    _, err = proc.communicate()
    wall, user, system, peak_kib = open(time_path).read().split()[-4:]
    return proc.returncode, err, float(wall), float(user) + float(system), int(peak_kib) / 1024.0


def run_ours(brainforest, stacks, work, sequential):
    """Both surfaces as `brainforest build` runs them (at once) or one after the other; returns
    ({name: row}, wall s of the whole)."""
    cmds = {}
    for name, stack in stacks.items():
        ply, report = os.path.join(work, name + ".ply"), os.path.join(work, name + ".json")
        for path in (ply, report):
            if os.path.exists(path):
                os.remove(path)
        # --open-cavities --cut-tunnels as build runs it (its segmented solids are balls).
        cmds[name] = ([brainforest, "reconstruct", "--quiet", "--open-cavities", "--cut-tunnels", "--contours", stack,
                       "--out", ply,
                       "--report", report],
                      os.path.join(work, name + ".time"), ply, report)
    rows = {}
    t0 = time.perf_counter()
    if sequential:
        for name, (cmd, tpath, _, _) in cmds.items():
            rows[name] = finish_timed(start_timed(cmd, tpath), tpath)
    else:
        procs = {name: start_timed(cmd, tpath) for name, (cmd, tpath, _, _) in cmds.items()}
        for name, proc in procs.items():
            rows[name] = finish_timed(proc, cmds[name][1])
    total = time.perf_counter() - t0
    out = {}
    for name, (rc, err, wall, cpu, peak) in rows.items():
        ply, report = cmds[name][2], cmds[name][3]
        rep = json.load(open(report)) if os.path.exists(report) else {}
        out[name] = {"ok": rc == 0, "message": err.strip().splitlines()[-1] if rc and err.strip() else "",
                     "time_s": wall, "cpu_s": cpu, "peak_mib": peak,
                     "reconstruct_s": rep.get("reconstruct_s"), "check_s": rep.get("check_s"),
                     "self_intersection_s": rep.get("self_intersection_s"),
                     "vertices": rep.get("vertices"), "triangles": rep.get("triangles"), "genus": rep.get("genus"),
                     "components": rep.get("components"), "prism_slabs": rep.get("prism_slabs"),
                     "cavities": rep.get("cavities"), "sulcal_channels": rep.get("sulcal_channels"),
                     "guarantees": rep.get("guarantees", {}).get("first_failure"), "ply": ply}
    return out, total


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


def median_run(runs, key):
    values = [r[key] for r in runs if r.get(key) is not None]
    return statistics.median(values) if values else None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--input", default=os.path.join(ROOT, "out"), help="output directory of `brainforest build`")
    ap.add_argument("--brainforest", default=os.path.join(ROOT, "build/native/native/brainforest"))
    ap.add_argument("--work", default=None)
    ap.add_argument("--json", default=None)
    ap.add_argument("--sequential", action="store_true", help="one surface after the other (default: both at once)")
    ap.add_argument("--repeat", type=int, default=1, help="runs of ours and of VTK; medians are reported")
    ap.add_argument("--no-distances", action="store_true", help="skip the reference and the distances")
    args = ap.parse_args()
    work = args.work or tempfile.mkdtemp(prefix="bench-reconstruct-")
    os.makedirs(work, exist_ok=True)
    names = ("pial", "white")
    stacks = {}
    for name in names:
        nested = os.path.join(args.input, "contours", name + ".json")
        stacks[name] = nested if os.path.exists(nested) else os.path.join(args.input, name + ".json")

    ours_runs, totals = [], []
    for _ in range(args.repeat):
        run, total = run_ours(args.brainforest, stacks, work, args.sequential)
        ours_runs.append(run)
        totals.append(total)
    vtk_runs = []
    for _ in range(args.repeat):
        vtk_runs.append({name: vtk_contours_surface(stacks[name]) for name in names})

    rows = {}
    for name in names:
        runs = [r[name] for r in ours_runs]
        o = dict(runs[-1])
        for key in ("time_s", "cpu_s", "peak_mib", "reconstruct_s", "check_s", "self_intersection_s"):
            o[key] = median_run(runs, key)
        o["runs"] = [{k: r[k] for k in ("time_s", "cpu_s", "peak_mib", "reconstruct_s", "check_s")} for r in runs]
        vtk_surf = vtk_runs[-1][name][0]
        vtk_s = statistics.median(v[name][1] for v in vtk_runs)
        row = {"ours": o, "vtk": {"time_s": vtk_s, "runs_s": [v[name][1] for v in vtk_runs],
                                  "vertices": vtk_surf.GetNumberOfPoints(), "triangles": vtk_surf.GetNumberOfCells()}}
        if not args.no_distances:
            ref = reference_surface(os.path.join(args.input, "segment", name + ".nii.gz"))
            row["vtk"].update(stats(vtk_surf, ref))
            if o["ok"]:
                o.update(stats(read_ply(o["ply"]), ref))
            row["reference"] = {"vertices": ref.GetNumberOfPoints(), "triangles": ref.GetNumberOfCells()}
        row["time_ratio_ours_over_vtk"] = o["time_s"] / vtk_s if vtk_s > 0 else None
        row["thesis"] = {"vertices": THESIS[name][0], "triangles": THESIS[name][1]}
        rows[name] = row
    total = statistics.median(totals)
    vtk_total = sum(rows[n]["vtk"]["time_s"] for n in names)
    # At once the two processes hold their memory together (as the two threads of `build` do).
    peaks = [rows[n]["ours"]["peak_mib"] for n in names]
    peak = max(peaks) if args.sequential else sum(peaks)
    cpu = sum(rows[n]["ours"]["cpu_s"] for n in names)
    result = {"surfaces": rows, "mode": "sequential" if args.sequential else "parallel (as brainforest build)",
              "repeat": args.repeat, "total_time_s": total, "total_runs_s": totals, "total_cpu_s": cpu,
              "peak_mib": peak, "vtk_total_time_s": vtk_total,
              "total_ratio_ours_over_vtk": total / vtk_total if vtk_total > 0 else None,
              "cpu_ratio_ours_over_vtk": cpu / vtk_total if vtk_total > 0 else None,
              "goals": {"time_s": 60, "peak_mib": 4096, "p95_mm": 0.5},
              "goals_met": {"time": total <= 60, "memory": peak <= 4096}}
    text = json.dumps(result, indent=2)
    print(text)
    if args.json:
        with open(args.json, "w") as f:
            f.write(text + "\n")
    fmt = lambda x: "%.2f/%.2f/%.2f" % (x["p50_mm"], x["p95_mm"], x["max_mm"]) if "p50_mm" in x else "-"
    num = lambda x, f="%.1f": f % x if x is not None else "-"
    print("\n%s, median of %d; wall and CPU (user + sys) in s, peak resident MiB" % (result["mode"], args.repeat),
          file=sys.stderr)
    print("| surface | ours V / T | thesis V / T | wall | CPU | reconstruct | check (self-int.) | peak | "
          "VTK s | ratio | ours p50/p95/max | VTK p50/p95/max | components / cavities / genus |", file=sys.stderr)
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|", file=sys.stderr)
    for name, row in rows.items():
        o, v = row["ours"], row["vtk"]
        print("| %s | %s / %s | %d / %d | %s | %s | %s | %s (%s) | %s | %.1f | %.2f | %s | %s | %s |" % (
            name, o["vertices"], o["triangles"], row["thesis"]["vertices"], row["thesis"]["triangles"],
            num(o["time_s"]), num(o["cpu_s"]), num(o["reconstruct_s"]), num(o["check_s"]),
            num(o["self_intersection_s"]), num(o["peak_mib"], "%.0f"), v["time_s"], row["time_ratio_ours_over_vtk"],
            fmt(o), fmt(v), f'{o["components"]} / {o["cavities"]} / {o["genus"]}' if o["ok"] else "failed: " + str(o["guarantees"] or o["message"])),
            file=sys.stderr)
    print("| both | | | %.1f | %.1f | | | %.0f | %.1f | %.2f (CPU: %.2f) | | | |" % (
        total, cpu, peak, vtk_total, result["total_ratio_ours_over_vtk"], result["cpu_ratio_ours_over_vtk"]),
        file=sys.stderr)
    print("goal: both <= 60 s wall, <= 4096 MiB: %s" % (
        "met" if all(result["goals_met"].values()) else "not met"), file=sys.stderr)


if __name__ == "__main__":
    main()
