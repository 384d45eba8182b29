#!/usr/bin/python3
"""Benchmark: smoothing tensor spline of a 200 x 200 grid with d = 3 at S' = 1.

Ours: `brainforest fit-surface --relative-smoothing 1` (whole command, JSON reading
and writing included).  Peer: scipy.interpolate.RectBivariateSpline (FITPACK regrid)
once per coordinate with S/3 each, in-process.  Median of several runs; peak memory
from /usr/bin/time -v.  Usage: splines.py BRAINFOREST_BINARY [RUNS]

To add another implementation (e.g. the WASM build under Node), call
measure_command([...command line...], runs) and add_row(...) like the native row.
"""
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy import interpolate


def measure_command(cmd, runs):
    """Median wall time (s) and peak resident memory (MiB) of a command line."""
    times, peaks = [], []
    for _ in range(runs):
        t0 = time.perf_counter()
        r = subprocess.run(["/usr/bin/time", "-v"] + cmd, capture_output=True, text=True)
        times.append(time.perf_counter() - t0)
        if r.returncode != 0:
            raise RuntimeError(" ".join(cmd) + ": " + r.stderr[-500:])
        m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", r.stderr)
        peaks.append(int(m.group(1)) / 1024.0 if m else float("nan"))
    return statistics.median(times), max(peaks)


def grid_data(n=200):
    u = np.linspace(0, 1, n)
    v = np.linspace(0, 1, n)
    U, V = np.meshgrid(u, v, indexing="ij")
    rng = np.random.default_rng(3)
    x = 30 * U + 0.1 * rng.standard_normal(U.shape)
    y = 30 * V + 0.1 * rng.standard_normal(U.shape)
    z = 3 * np.sin(6 * U) * np.cos(5 * V) + 0.1 * rng.standard_normal(U.shape)
    return u, v, np.stack([x, y, z], axis=-1)


def area(P):
    a = P[1:, :-1] - P[:-1, :-1]
    b = P[:-1, 1:] - P[:-1, :-1]
    return float(np.sum(np.linalg.norm(np.cross(a, b), axis=-1)))


def main():
    if len(sys.argv) < 2:
        sys.stderr.write(__doc__)
        return 2
    binary = sys.argv[1]
    runs = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    u, v, P = grid_data()
    s = 1.0 * area(P)
    scratch = tempfile.mkdtemp(prefix="bf-bench-splines-")
    gpath, opath = os.path.join(scratch, "grid.json"), os.path.join(scratch, "spline.json")
    with open(gpath, "w") as f:
        json.dump({"u": u.tolist(), "v": v.tolist(), "values": P.tolist()}, f)
    ours_t, ours_mem = measure_command([binary, "fit-surface", "--grid", gpath, "--relative-smoothing", "1",
                                        "--out", opath], runs)
    ours = json.load(open(opath))
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fits = [interpolate.RectBivariateSpline(u, v, P[:, :, d], s=s / 3) for d in range(3)]
        times.append(time.perf_counter() - t0)
    scipy_t = statistics.median(times)
    # Peak memory of the same scipy work in a fresh interpreter.
    code = ("import numpy as np,json;from scipy import interpolate as I;d=json.load(open(%r));"
            "P=np.array(d['values']);u=np.array(d['u']);v=np.array(d['v']);"
            "[I.RectBivariateSpline(u,v,P[:,:,k],s=%r) for k in range(3)]") % (gpath, s / 3)
    _t, scipy_mem = measure_command(["/usr/bin/python3", "-c", code], 1)
    print("200 x 200 grid, d = 3, S' = 1 (S = %.6g); median of %d runs" % (s, runs))
    print("%-44s %10s %12s %s" % ("implementation", "time (s)", "peak (MiB)", "knots"))
    print("%-44s %10.3f %12.1f %d x %d" % ("brainforest fit-surface (with JSON I/O)", ours_t, ours_mem,
                                           len(ours["knots_u"]), len(ours["knots_v"])))
    tu, tv = fits[2].get_knots()
    print("%-44s %10.3f %12.1f %d x %d (z)" % ("scipy RectBivariateSpline x 3 coordinates", scipy_t, scipy_mem,
                                              len(tu), len(tv)))
    print("ratio ours / scipy: %.2f (note: ours fits the 3 coordinates jointly on common knots and"
          " includes process start and JSON I/O; scipy's memory includes the interpreter)" % (ours_t / scipy_t))
    return 0


if __name__ == "__main__":
    sys.exit(main())
