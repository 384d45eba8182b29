#!/usr/bin/python3
"""Benchmark: per-vertex curvature of triangle meshes, ours against peers, in one run on the same meshes.

Rows (error against analytic truth on irregular meshes, and time):
  * ours: bf::principalCurvatures (Hamann's osculating paraboloid, normal refinement), tools/bench/curvature_bench;
    order 2 is the default fit, orders 3 and 4 add the cubic (and quartic) terms (CurvatureOptions::fitOrder) and
    are run with the neighbourhood grown to the fit's minimum (9 / 14 neighbours, the vertex not counted), as CGAL's
    below: the same points as CGAL degree 4 (15 with the vertex) at every vertex;
  * ours approximate (CurvatureOptions::fit kApproximate): order 2 with a constant term, the vertex one data point
    (as CGAL's jet), neighbourhood grown to 5 neighbours (6 points, CGAL degree 2's minimum);
  * ours auto (kAuto): per mesh, interpolating order 4 or approximating order 2 by a focused information criterion on
    H (principal_curvatures.cpp), grown to 14 neighbours as order 4; the row says what it chose and the noise it
    estimated.  It is the "ours" the goal is judged by (the last column of the third table).  Measured: clean, it
    is order 4 (1.7-4x more accurate than CGAL degree 4); noisy, it is CGAL degree 2's estimator on the same 15
    points (the same least squares in the same plane-fit frame: equal per vertex to rounding), both at the
    Cramér-Rao bound of those points (the fourth table), and 5-10x more accurate than every peer at its own
    minimum neighbourhood at 1 ring;
  * CGAL: Monge_via_jet_fitting, degree 2 and 4 (Monge degree 2), same k-ring neighbourhood grown to the
    fit's minimum (6 / 15 points), tools/bench/cgal_jet_curvature.cpp built here against Debian's libcgal-dev;
    degree 2 also on 15 points ("on 15 points"), the neighbourhood of ours auto, for the equal comparison at 1 ring;
  * VTK: vtkCurvatures (mean and Gaussian only, 1-ring by construction), timed in this interpreter;
  * Workbench: `wb_command -surface-curvature` (mean and Gaussian only), timed as a process (includes GIFTI I/O).
Ours and CGAL are timed in-process without file I/O and with the adjacency built once outside the timing.
A second table gives ours alone in M vertices/s, one thread, median of max(5, RUNS) runs, at 1 and 2 rings (the
goal: >= 1 M vertices/s on one core at 1 ring on the ~100K-270K vertex meshes), by wall time and by the thread's
CPU time (the time it had a core; on a loaded machine the wall time also counts the wait for one).
Meshes: jittered, Delaunay-flipped sphere (R 10 mm) and torus (10/3 mm) from tests/native/feature_meshes.h, the
10K sphere and 17K torus again with Gaussian noise along the normal of 1 % and 5 % of the mean edge length ("noise
1%h": the truth is that of the noise-free point; higher orders fit the noise too), and,
if mricron-data is installed, a brain surface (flying edges on Colin27 ch2better at 2x downsampling): no truth
there, so its rows show time and the correlation of H with ours.  Times are medians of RUNS; the machine is
shared: compare ratios.  Errors: |dk| / max(|k1*|, |k2*|) in percent (H, K likewise, K over the scale squared),
p50 / p95, in scientific notation so that close results stay apart; direction error of t1 in degrees where the
truth is not umbilic.  A third table names, per mesh and neighbourhood, the most accurate row by each p95 (VTK and
Workbench are 1-ring methods and compete at 1 ring), with the runner-up, ours auto against the best peer (H and K
p95, peer / ours: > 1 means ours is the more accurate) and how many times ours is faster than CGAL at the same
degree.  A fourth table, on the noisy meshes, sets ours auto and CGAL degree 2 on 15 points against the Cramér-Rao
bound of H for that neighbourhood (tests/native/curvature_bound.h via `curvature_bench bound`): the least mean
squared error any unbiased estimator can have from those points' heights, its p95 and each method's measured p95
and mean squared error over it (1 = efficient: no method at equal neighbourhood can do better).  Signs: all peers are brought to
ours (outward normal, convex positive) by their documented or measured convention (VTK and Workbench give +1/R on
an outward sphere already; CGAL's jet normal is oriented and its sign flipped in the peer program).

--mesh PATH (repeatable) adds an external surface (OBJ, or PLY as written by BrainForest: float x y z, triangle
lists), e.g. a reconstructed pial surface; no truth there either, so its rows show time and the correlation of H
and K with ours at the same rings (Pearson, and rank: sliver triangles give a few huge values that swamp Pearson).
--no-synthetic leaves out the analytic meshes.

usage: tools/bench/curvature.py [--runs N] [--build-dir DIR] [--no-brain] [--no-synthetic] [--mesh PATH ...]
"""
import argparse
import base64
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import zlib

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def build(tool_dir, build_dir):
    """Compiles the two driver programs (skipped when up to date)."""
    os.makedirs(tool_dir, exist_ok=True)
    ours, cgal = os.path.join(tool_dir, "curvature_bench"), os.path.join(tool_dir, "cgal_jet_curvature")
    core = os.path.join(build_dir, "shared", "libbf_core.a")
    native = os.path.join(build_dir, "native", "libbf_native.a")
    if not os.path.exists(core) or not os.path.exists(native):
        sys.exit(f"build the core first: cmake --build {build_dir} --target bf_native")
    src = os.path.join(ROOT, "tools", "bench")
    flags = ["-O3", "-DNDEBUG", "-std=c++17", "-I/usr/include/eigen3"]

    def stale(out, deps):
        return not os.path.exists(out) or any(os.path.getmtime(d) > os.path.getmtime(out) for d in deps)

    if stale(ours, [os.path.join(src, "curvature_bench.cpp"), core, native]):
        subprocess.run(["g++"] + flags + ["-I" + os.path.join(ROOT, p) for p in ("shared", "native", "tests/native")] +
                       [os.path.join(src, "curvature_bench.cpp"), native, core, "-lgiftiio", "-lniftiio", "-lznz",
                        "-lz", "-pthread", "-o", ours], check=True)
    if stale(cgal, [os.path.join(src, "cgal_jet_curvature.cpp")]):
        subprocess.run(["g++"] + flags + [os.path.join(src, "cgal_jet_curvature.cpp"), "-o", cgal], check=True)
    return ours, cgal


def read_obj(path):
    v, f = [], []
    with open(path) as fh:
        for line in fh:
            if line.startswith("v "):
                v.append([float(x) for x in line.split()[1:4]])
            elif line.startswith("f "):
                f.append([int(x) - 1 for x in line.split()[1:4]])
    return np.array(v), np.array(f, dtype=np.int64)


def errors(est, truth):
    """est: (n, 5) k1 k2 d1 (or None for d1), truth: (n, 5).  Percent / degrees, p50 and p95."""
    scale = np.maximum(np.abs(truth[:, 0]), np.abs(truth[:, 1]))
    out = {}
    for name, e, t, p in (("k1", est[:, 0], truth[:, 0], 1), ("k2", est[:, 1], truth[:, 1], 1),
                          ("H", 0.5 * (est[:, 0] + est[:, 1]), 0.5 * (truth[:, 0] + truth[:, 1]), 1),
                          ("K", est[:, 0] * est[:, 1], truth[:, 0] * truth[:, 1], 2)):
        if np.all(np.isnan(e)):
            out[name] = None
            continue
        rel = 100 * np.abs(e - t) / scale ** p
        out[name] = (np.percentile(rel, 50), np.percentile(rel, 95))
    aniso = np.abs(truth[:, 0] - truth[:, 1]) > 0.1 * scale
    if est.shape[1] == 5 and not np.all(np.isnan(est[:, 2])) and aniso.any():
        d = est[aniso, 2:5]
        d = d / np.linalg.norm(d, axis=1, keepdims=True)
        ang = np.degrees(np.arccos(np.clip(np.abs(np.sum(d * truth[aniso, 2:5], axis=1)), 0, 1)))
        out["dir"] = (np.percentile(ang, 50), np.percentile(ang, 95))
    else:
        out["dir"] = None
    return out


def vtk_curvatures(obj, runs):
    import vtk
    r = vtk.vtkOBJReader()
    r.SetFileName(obj)
    r.Update()
    poly = r.GetOutput()
    res, times = {}, []
    for kind in ("mean", "gauss"):
        for _ in range(runs):
            c = vtk.vtkCurvatures()
            c.SetInputData(poly)
            (c.SetCurvatureTypeToMean if kind == "mean" else c.SetCurvatureTypeToGaussian)()
            t0 = time.perf_counter()
            c.Update()
            dt = time.perf_counter() - t0
            if kind == "mean":
                times.append(dt)
        arr = c.GetOutput().GetPointData().GetScalars()
        res[kind] = np.array([arr.GetValue(i) for i in range(arr.GetNumberOfTuples())])
    return res, statistics.median(times)


def write_gifti_surface(path, v, f):
    with open(path, "w") as o:
        o.write('<?xml version="1.0" encoding="UTF-8"?>\n<GIFTI Version="1.0" NumberOfDataArrays="2">\n')
        for intent, dtype, data in (("NIFTI_INTENT_POINTSET", "NIFTI_TYPE_FLOAT32", v), ("NIFTI_INTENT_TRIANGLE", "NIFTI_TYPE_INT32", f)):
            o.write(f'<DataArray Intent="{intent}" DataType="{dtype}" ArrayIndexingOrder="RowMajorOrder" Dimensionality="2" '
                    f'Dim0="{len(data)}" Dim1="3" Encoding="ASCII" Endian="LittleEndian" ExternalFileName="" ExternalFileOffset="">\n<Data>')
            np.savetxt(o, data, fmt="%.9g" if dtype.endswith("FLOAT32") else "%d")
            o.write("</Data>\n</DataArray>\n")
        o.write("</GIFTI>\n")


def read_gifti_metric(path):
    text = open(path).read()
    m = re.search(r'Encoding="(\w+)".*?<Data>(.*?)</Data>', text, re.S)
    enc, data = m.group(1), m.group(2).strip()
    if enc == "ASCII":
        return np.array(data.split(), dtype=float)
    raw = base64.b64decode(data)
    if enc == "GZipBase64Binary":
        raw = zlib.decompress(raw)
    return np.frombuffer(raw, dtype=np.float32).astype(float)


def wb_curvatures(obj, runs, tmp):
    if not shutil.which("wb_command"):
        return None, None
    v, f = read_obj(obj)
    surf = os.path.join(tmp, "wb.surf.gii")
    write_gifti_surface(surf, v, f)
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        subprocess.run(["wb_command", "-surface-curvature", surf, "-mean", os.path.join(tmp, "m.func.gii"), "-gauss",
                        os.path.join(tmp, "g.func.gii")], check=True, capture_output=True)
        times.append(time.perf_counter() - t0)
    return {"mean": read_gifti_metric(os.path.join(tmp, "m.func.gii")),
            "gauss": read_gifti_metric(os.path.join(tmp, "g.func.gii"))}, statistics.median(times)


def hk_to_est(mean, gauss):
    """k1, k2 from H and K (NaN directions) so that the same error function applies."""
    disc = np.sqrt(np.maximum(mean ** 2 - gauss, 0))
    est = np.full((len(mean), 5), np.nan)
    est[:, 0], est[:, 1] = mean + disc, mean - disc
    return est


def brain_mesh(path):
    src = "/usr/share/mricron/templates/ch2better.nii.gz"
    if not os.path.exists(src):
        return False
    import vtk
    r = vtk.vtkNIFTIImageReader()
    r.SetFileName(src)
    shrink = vtk.vtkImageShrink3D()
    shrink.SetInputConnection(r.GetOutputPort())
    shrink.SetShrinkFactors(2, 2, 2)
    shrink.AveragingOn()
    fe = vtk.vtkFlyingEdges3D()
    fe.SetInputConnection(shrink.GetOutputPort())
    fe.SetValue(0, 60.0)  # between CSF (0) and grey matter (~86): the pial side
    conn = vtk.vtkPolyDataConnectivityFilter()
    conn.SetInputConnection(fe.GetOutputPort())
    conn.SetExtractionModeToLargestRegion()
    clean = vtk.vtkCleanPolyData()
    clean.SetInputConnection(conn.GetOutputPort())
    clean.Update()
    poly = clean.GetOutput()
    pts = poly.GetPoints()
    with open(path, "w") as o:
        for i in range(poly.GetNumberOfPoints()):
            o.write("v %.9g %.9g %.9g\n" % pts.GetPoint(i))
        cells = poly.GetPolys()
        cells.InitTraversal()
        ids = vtk.vtkIdList()
        while cells.GetNextCell(ids):
            o.write("f %d %d %d\n" % (ids.GetId(0) + 1, ids.GetId(1) + 1, ids.GetId(2) + 1))
    return True


PLY_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2", "int16": "i2",
             "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
             "float": "f4", "float32": "f4", "double": "f8", "float64": "f8"}


def read_ply(path):
    """Vertices (x y z) and triangles of an ASCII or binary PLY whose faces are all triangles."""
    with open(path, "rb") as fh:
        if fh.readline().strip() != b"ply":
            sys.exit(f"{path}: not a PLY file")
        fmt_, elems = None, []
        while True:
            words = fh.readline().decode("ascii").split()
            if not words or words[0] in ("comment", "obj_info"):
                continue
            if words[0] == "format":
                fmt_ = words[1]
            elif words[0] == "element":
                elems.append([words[1], int(words[2]), []])
            elif words[0] == "property":
                elems[-1][2].append(words[1:])
            elif words[0] == "end_header":
                break
        data = fh.read()
    if fmt_ == "ascii":
        tokens, pos, out = data.split(), 0, {}
        for name, count, props in elems:
            if name == "face":
                rows = []
                for _ in range(count):
                    k = int(tokens[pos])
                    rows.append([int(t) for t in tokens[pos + 1:pos + 1 + k]])
                    pos += 1 + k
                out[name] = rows
            else:
                width = len(props)
                out[name] = np.array(tokens[pos:pos + count * width], dtype=float).reshape(count, width)
                pos += count * width
        names = [p[-1] for p in dict((e[0], e[2]) for e in elems)["vertex"]]
        v = out["vertex"][:, [names.index(c) for c in "xyz"]]
        f = np.array([r for r in out["face"] if len(r) == 3], dtype=np.int64)
        return v, f
    end = "<" if fmt_ == "binary_little_endian" else ">"
    offset, v, f = 0, None, None
    for name, count, props in elems:
        if any(p[0] == "list" for p in props):
            if name != "face" or len(props) != 1:
                sys.exit(f"{path}: unsupported list element {name}")
            ct, it = PLY_TYPES[props[0][1]], PLY_TYPES[props[0][2]]
            dt = np.dtype([("n", end + ct), ("i", end + it, (3,))])
            rec = np.frombuffer(data, dtype=dt, count=count, offset=offset)
            if np.any(rec["n"] != 3):
                sys.exit(f"{path}: only triangle faces are supported")
            f = rec["i"].astype(np.int64)
        else:
            dt = np.dtype([(p[-1], end + PLY_TYPES[p[0]]) for p in props])
            rec = np.frombuffer(data, dtype=dt, count=count, offset=offset)
            if name == "vertex":
                v = np.stack([rec[c].astype(float) for c in "xyz"], axis=1)
        offset += dt.itemsize * count
    return v, f


def write_obj(path, v, f):
    with open(path, "w") as o:
        np.savetxt(o, v, fmt="v %.9g %.9g %.9g")
        np.savetxt(o, f + 1, fmt="f %d %d %d")


def fmt(pair):
    return "        -        " if pair is None else f"{pair[0]:.2e} / {pair[1]:.2e}"


# Neighbours the fits of order 3 and 4 need (shared/features/principal_curvatures.h kMinNeighboursOrder3/4); the
# bench grows neighbourhoods to them for ours as cgal_jet_curvature.cpp does for CGAL.
MIN_NEIGHBOURS = {2: 5, 3: 9, 4: 14}


def winners(name, rows):
    """Markdown rows: per neighbourhood, the most accurate method by each p95 criterion, and the runner-up."""
    out = []
    for rings in sorted({r[1] for r in rows}):
        group = [r for r in rows if r[1] == rings]
        cells = []
        for key, label in (("H", "H"), ("K", "K"), ("k1", "k1"), ("k2", "k2"), ("dir", "dir")):
            scored = sorted((r[4][key][1], r[0]) for r in group if r[4].get(key) is not None)
            if not scored:
                cells.append("-")
            elif len(scored) == 1:
                cells.append(f"{scored[0][1]} {scored[0][0]:.2e}")
            else:
                cells.append(f"**{scored[0][1]}** {scored[0][0]:.2e} (next: {scored[1][1]} {scored[1][0]:.2e})")
        out.append(f"| {name} | {rings} | " + " | ".join(cells) + " |")
    return out


def versus(rows, rings):
    """Ours auto against the most accurate peer (not ours) at these rings, by H and K p95: peer / ours."""
    group = [r for r in rows if r[1] == rings]
    auto = [r for r in group if r[0] == "ours auto"]
    if not auto:
        return "-"
    cells = []
    for key in ("H", "K"):
        peers = sorted((r[4][key][1], r[0]) for r in group if not r[0].startswith("ours") and r[4].get(key))
        if peers:
            mine = auto[0][4][key][1]
            cells.append(f"{key} {mine:.2e} vs {peers[0][1]} {peers[0][0]:.2e}: {peers[0][0] / mine:.2f}x")
    return "; ".join(cells)


def mixture_p95(sd):
    """q with mean_i P(|N(0, sd_i^2)| <= q) = 0.95, by bisection."""
    erf = np.vectorize(math.erf)
    lo, hi = 0.0, 10.0 * float(np.max(sd))
    for _ in range(60):
        q = 0.5 * (lo + hi)
        lo, hi = (q, hi) if np.mean(erf(q / (sd * math.sqrt(2.0)))) < 0.95 else (lo, q)
    return 0.5 * (lo + hi)


def bound_rows(ours, name, spec, rows, truth, tmp):
    """Markdown rows: ours auto and CGAL degree 2 on 15 points against the Cramér-Rao bound of H at each rings."""
    kind, n, noise = spec
    scale = np.maximum(np.abs(truth[:, 0]), np.abs(truth[:, 1]))
    h_true = 0.5 * (truth[:, 0] + truth[:, 1])
    out = []
    for rings in sorted({r[1] for r in rows if r[0].startswith("ours auto")}):
        path = os.path.join(tmp, "bound.bin")
        r = json.loads(subprocess.run([ours, "bound", kind, str(n), str(noise), str(rings), str(MIN_NEIGHBOURS[4]), path],
                                      check=True, capture_output=True, text=True).stdout)
        sd = np.fromfile(path)
        bound = mixture_p95(sd / scale)
        cells = []
        for prefix in ("ours auto", "CGAL jet degree 2 on 15 points"):
            est = next(e for label, rr, e, _ in rows if rr == rings and label.startswith(prefix))
            err = 0.5 * (est[:, 0] + est[:, 1]) - h_true
            p95 = np.percentile(np.abs(err) / scale, 95)
            cells.append((p95, np.mean(err ** 2) / np.mean(sd ** 2), np.max(np.abs(err) / sd)))
        (po, mo, zo), (pc, mc, zc) = cells
        out.append(f"| {name} | {rings} | {r['sigma']:.2e} | {100 * bound:.3e} | {100 * po:.3e} ({po / bound:.3f}) | "
                   f"{100 * pc:.3e} ({pc / bound:.3f}) | {mo:.3f}, {mc:.3f} | {zo:.1f}, {zc:.1f} |")
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--build-dir", default=os.path.join(ROOT, "build", "h-features"))
    ap.add_argument("--no-brain", action="store_true")
    ap.add_argument("--no-synthetic", action="store_true", help="leave out the analytic sphere and torus meshes")
    ap.add_argument("--mesh", action="append", default=[], metavar="PATH",
                    help="an external surface (.obj or .ply) timed and compared against ours (no truth)")
    args = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="bf_curvature_bench_")
    ours, cgal = build(os.path.join(args.build_dir, "bench"), args.build_dir)
    meshes, specs = [], {}
    synthetic = (("sphere", 41, 0), ("torus", 72, 0), ("sphere", 130, 0), ("sphere", 41, 0.01), ("sphere", 41, 0.05),
                 ("torus", 72, 0.01), ("torus", 72, 0.05))
    for kind, n, noise in () if args.no_synthetic else synthetic:
        obj, truth = os.path.join(tmp, f"{kind}{n}_{noise}.obj"), os.path.join(tmp, f"{kind}{n}_{noise}.truth")
        subprocess.run([ours, "generate", kind, str(n), obj, truth, str(noise)], check=True, capture_output=True)
        label = f"{kind} {len(np.fromfile(truth)) // 5}" + (f" noise {100 * noise:g}%h" if noise else "")
        meshes.append((label, obj, np.fromfile(truth).reshape(-1, 5)))
        specs[label] = (kind, n, noise)
    if not args.no_brain:
        obj = os.path.join(tmp, "brain.obj")
        if brain_mesh(obj):
            meshes.append((f"brain {len(read_obj(obj)[0])}", obj, None))
    for i, path in enumerate(args.mesh):
        v, f = read_ply(path) if path.lower().endswith(".ply") else read_obj(path)
        obj = os.path.join(tmp, f"mesh{i}.obj")
        write_obj(obj, v, f)
        meshes.append((f"{os.path.splitext(os.path.basename(path))[0]} {len(v)}", obj, None))

    throughput, summary, efficiency = [], [], []
    print("| mesh | method | rings | k1 p50/p95 % | k2 p50/p95 % | H p50/p95 % | K p50/p95 % | dir p50/p95 deg | time s | vertices/s |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name, obj, truth in meshes:
        n = len(read_obj(obj)[0]) if truth is None else len(truth)
        ours_h, ours_k = {}, {}
        rows = []
        for rings in (1, 2):
            for order in (2, 3, 4):
                out = os.path.join(tmp, "ours.bin")
                r = json.loads(subprocess.run([ours, "run", obj, str(rings), str(max(5, args.runs) if order == 2 else
                                               max(1, args.runs // 2)), out, str(order), str(MIN_NEIGHBOURS[order])],
                                              check=True, capture_output=True, text=True).stdout)
                est = np.fromfile(out).reshape(-1, 5)
                if order == 2:
                    throughput.append((name, n, rings, r))
                    ours_h[rings] = 0.5 * (est[:, 0] + est[:, 1])
                    ours_k[rings] = est[:, 0] * est[:, 1]
                    rows.append(("ours order 2 (Hamann + refinement)", rings, est, r["median_s"]))
                else:
                    fell = f", {r['lower_order']} fell back" if r["lower_order"] else ""
                    rows.append((f"ours order {order}{fell}", rings, est, r["median_s"]))
            for fit, least in (("approximate", MIN_NEIGHBOURS[2]), ("auto", MIN_NEIGHBOURS[4])):
                out = os.path.join(tmp, "ours.bin")
                r = json.loads(subprocess.run([ours, "run", obj, str(rings), str(max(1, args.runs // 2)), out, "2",
                                               str(least), fit], check=True, capture_output=True, text=True).stdout)
                est = np.fromfile(out).reshape(-1, 5)
                if fit == "approximate":
                    rows.append(("ours approximate (order 2, the vertex a data point)", rings, est, r["median_s"]))
                else:
                    chose = "order 4 interpolating" if r["chosen"] == "interpolate" else "order 2 approximating"
                    rows.append((f"ours auto ({chose}, noise {r['noise_sigma']:.1e} mm)", rings, est, r["median_s"]))
            for degree, points in ((2, None), (2, 15), (4, None)):
                out = os.path.join(tmp, "cgal.bin")
                r = json.loads(subprocess.run([cgal, obj, str(rings), str(degree), str(max(1, args.runs // 2)), out] +
                                              ([str(points)] if points else []),
                                              check=True, capture_output=True, text=True).stdout)
                label = f"CGAL jet degree {degree}" + (f" on {points} points" if points else "")
                rows.append((label, rings, np.fromfile(out).reshape(-1, 5), r["median_s"]))
        vt, vtime = vtk_curvatures(obj, max(1, args.runs // 2))
        rows.append(("VTK vtkCurvatures", 1, hk_to_est(vt["mean"], vt["gauss"]), vtime))
        wb, wtime = wb_curvatures(obj, max(1, args.runs // 2), tmp)
        if wb is not None:
            rows.append(("wb_command (process, GIFTI I/O)", 1, hk_to_est(wb["mean"], wb["gauss"]), wtime))
        scored = []
        for method, rings, est, seconds in rows:
            if truth is not None:
                e = errors(est, truth)
                cols = [fmt(e["k1"]), fmt(e["k2"]), fmt(e["H"]), fmt(e["K"]), fmt(e["dir"])]
                scored.append((method.split(" (")[0].split(",")[0], rings, est, seconds, e))
            else:
                h, k = 0.5 * (est[:, 0] + est[:, 1]), est[:, 0] * est[:, 1]
                ok = np.isfinite(h) & np.isfinite(ours_h[rings])
                corr = np.corrcoef(h[ok], ours_h[rings][ok])[0, 1]
                if name.startswith("brain "):
                    cols = ["-", "-", f"r(H, ours) = {corr:.3f}", "-", "-"]
                else:  # external meshes: K too, Pearson and rank (Spearman: robust to slivers' outliers)
                    okk = np.isfinite(k) & np.isfinite(ours_k[rings])
                    rk = np.corrcoef(k[okk], ours_k[rings][okk])[0, 1]
                    rank = lambda x: np.argsort(np.argsort(x))
                    sh = np.corrcoef(rank(h[ok]), rank(ours_h[rings][ok]))[0, 1]
                    sk = np.corrcoef(rank(k[okk]), rank(ours_k[rings][okk]))[0, 1]
                    cols = ["-", "-", f"r(H, ours) = {corr:.3f}, rank {sh:.3f}",
                            f"r(K, ours) = {rk:.3f}, rank {sk:.3f}", "-"]
            print(f"| {name} | {method} | {rings} | " + " | ".join(cols) + f" | {seconds:.4f} | {n / seconds:,.0f} |")
        if name in specs and specs[name][2] > 0:
            efficiency += bound_rows(ours, name, specs[name], rows, truth, tmp)
        if scored:
            times = {(r[0], r[1]): r[3] for r in scored}
            lines = winners(name, scored)
            for i, rings in enumerate(sorted({r[1] for r in scored})):
                speed = [f"{times[(f'CGAL jet degree {d}', rings)] / times[(f'ours order {d}', rings)]:.0f}x at degree {d}"
                         for d in (2, 4) if (f"ours order {d}", rings) in times and (f"CGAL jet degree {d}", rings) in times]
                summary.append(lines[i] + " " + versus(scored, rings) + " | " + ", ".join(speed) + " |")
        sys.stdout.flush()
    if summary:
        print()
        print("Most accurate at each neighbourhood, by p95 error (bold; in brackets the runner-up), and ours' speed-up")
        print("over CGAL at the same degree and rings:")
        print()
        print("| mesh | rings | H p95 % | K p95 % | k1 p95 % | k2 p95 % | dir p95 deg | ours auto vs best peer, p95 H; K | ours vs CGAL time |")
        print("|---|---|---|---|---|---|---|---|---|")
        for line in summary:
            print(line)
    if efficiency:
        print()
        print("Cramér-Rao bound of H on the noisy meshes (tests/native/curvature_bound.h): the least error any unbiased")
        print("estimator can have from the heights of the same points, here the neighbourhood of ours auto and of CGAL degree 2")
        print("on 15 points (k rings grown to 14 neighbours); p95 of the vertices' N(0, sd^2) mixture relative to the truth's")
        print("scale, measured p95 over it, mean squared error over the bound's, and the largest error in bound standard")
        print("deviations (a Gaussian sample of this size reaches about 4):")
        print()
        print("| mesh | rings | noise sigma mm | bound H p95 % | ours auto H p95 % (/ bound) | CGAL degree 2 on 15 points H p95 % (/ bound) | H MSE / bound: ours, CGAL | largest error, sd: ours, CGAL |")
        print("|---|---|---|---|---|---|---|---|")
        for line in efficiency:
            print(line)
    print()
    print(f"ours, bf::principalCurvatures on one thread (median of {max(5, args.runs)} runs; goal >= 1 M vertices/s at 1 ring):")
    print()
    print("| mesh | vertices | rings | wall median s | wall min s | CPU median s | M vertices/s (wall) | M vertices/s (CPU) |")
    print("|---|---|---|---|---|---|---|---|")
    for name, n, rings, r in throughput:
        print(f"| {name} | {n} | {rings} | {r['median_s']:.4f} | {r['min_s']:.4f} | {r['cpu_median_s']:.4f} | "
              f"{n / r['median_s'] / 1e6:.2f} | {n / r['cpu_median_s'] / 1e6:.2f} |")
    shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
