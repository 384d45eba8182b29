#!/usr/bin/python3
"""Benchmark: smoothing tensor spline of a 200 x 200 grid with d = 3 at S' = 1 (S = A_R).

Rows of the table, all timed in this one invocation on the same data:
  * core fit: tools/bench/spline_fit_bench (bf::fitGridSurface, the 3 coordinates jointly on common
    knots, FITPACK parsur's parametric form) repeated RUNS times in one process: no process start, no JSON;
  * WASM core fit: tools/bench/spline_fit_wasm.mjs, the same fitGridSurface compiled to WebAssembly
    (build/wasm/wasm, the Node build) and called through the JS layer RUNS times inside one Node process
    (module loaded once, grid read once, after 20 untimed warm-up fits while V8 swaps its baseline WASM
    code for optimised code; the first, cold fit is printed below the table); reported with its ratio to the native core fit (goal <= 1.5);
  * scipy: scipy.interpolate.RectBivariateSpline (FITPACK regrid) once per coordinate with S/3 each,
    in this interpreter;
  * whole command: `brainforest fit-surface --relative-smoothing 1` (process start, JSON in and out).
Times are medians of RUNS; memory is the peak resident memory the fits add to the loaded data (the
kernel's high-water mark reset through /proc/self/clear_refs, for both ours and scipy), and for the
whole command the process's peak (GNU time).  The machine is shared: compare ratios, not absolute times.

usage: tools/bench/splines.py [--runs N] [--bench PATH] [--brainforest PATH] [--grid N] [--node PATH]
                             [--wasm-dir DIR]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy import interpolate

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def status_kib(key):
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(key):
                return int(line.split()[1])
    return 0


def reset_peak():
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
        return True
    except OSError:
        return False


def timed_command(cmd):
    """Wall seconds and peak RSS (MiB, GNU time) of one command line."""
    with tempfile.NamedTemporaryFile("r", suffix=".time") as t:
        t0 = time.perf_counter()
        r = subprocess.run(["/usr/bin/time", "-f", "%M", "-o", t.name] + cmd, capture_output=True, text=True)
        wall = time.perf_counter() - t0
        if r.returncode != 0:
            sys.exit("failed: " + " ".join(cmd) + "\n" + r.stderr[-500:])
        return wall, int(t.read().split()[-1]) / 1024.0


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


def scipy_fits(u, v, P, s, runs):
    """Median time of the three per-coordinate regrid fits, their peak extra memory (MiB), the fits."""
    coords = [np.ascontiguousarray(P[:, :, d]) for d in range(3)]
    base = status_kib("VmRSS:")
    ok = reset_peak()
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fits = [interpolate.RectBivariateSpline(u, v, c, s=s / 3) for c in coords]
        times.append(time.perf_counter() - t0)
    extra = (status_kib("VmHWM:") - base) / 1024.0 if ok else float("nan")
    return statistics.median(times), extra, fits


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=11)
    ap.add_argument("--grid", type=int, default=200, help="grid lines per direction")
    ap.add_argument("--bench", default=os.path.join(ROOT, "build/native/tools/bench/spline_fit_bench"))
    ap.add_argument("--brainforest", default=os.path.join(ROOT, "build/native/native/brainforest"),
                    help="also time the whole command (skipped when not built)")
    ap.add_argument("--node", default="node", help="Node.js for the WASM row")
    ap.add_argument("--wasm-dir", default=os.path.join(ROOT, "build/wasm/wasm"),
                    help="the WASM core (brainforest_core_node.js/.wasm); the row is skipped when not built")
    a = ap.parse_args()
    if not os.access(a.bench, os.X_OK):
        sys.exit(f"{a.bench}: not built (cmake --build BUILD --target spline_fit_bench)")
    u, v, P = grid_data(a.grid)
    s = area(P)  # S' = 1
    scratch = tempfile.mkdtemp(prefix="bf-bench-splines-")
    gpath, opath = os.path.join(scratch, "grid.json"), os.path.join(scratch, "spline.json")
    with open(gpath, "w") as f:
        json.dump({"u": u.tolist(), "v": v.tolist(), "values": P.tolist()}, f)

    r = subprocess.run([a.bench, gpath, "--relative-smoothing", "1", "--runs", str(a.runs)], capture_output=True,
                       text=True)
    if r.returncode != 0:
        sys.exit("failed: " + a.bench + "\n" + r.stderr)
    core = json.loads(r.stdout)
    wasm = None
    if os.path.exists(os.path.join(a.wasm_dir, "brainforest_core_node.wasm")):
        r = subprocess.run([a.node, os.path.join(ROOT, "tools/bench/spline_fit_wasm.mjs"), gpath,
                            "--relative-smoothing", "1", "--runs", str(a.runs), "--wasm-dir", a.wasm_dir],
                           capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit("failed: spline_fit_wasm.mjs\n" + r.stderr[-2000:])
        wasm = json.loads(r.stdout)
    scipy_t, scipy_mem, fits = scipy_fits(u, v, P, s, a.runs)
    cli = None
    if os.access(a.brainforest, os.X_OK):
        runs = [timed_command([a.brainforest, "fit-surface", "--grid", gpath, "--relative-smoothing", "1",
                               "--out", opath]) for _ in range(max(1, a.runs // 2))]
        cli = (statistics.median(t for t, _ in runs), max(m for _, m in runs), json.load(open(opath)))

    mem = core["fit_peak_extra_mib"]
    print(f"{a.grid} x {a.grid} grid, d = 3, S' = 1 (S = {s:.6g}); median of {a.runs} runs, {os.cpu_count()} cores")
    print(f"{'implementation':<46} {'time ms':>9} {'peak MiB':>9} {'/ scipy':>8}  knots (u x v), F")
    print(f"{'brainforest core fit (joint, in-process)':<46} {1e3 * core['median_s']:9.2f} "
          f"{(f'{mem:.2f}' if mem is not None else '-'):>9} {core['median_s'] / scipy_t:8.2f}  "
          f"{int(core['knots_u'])} x {int(core['knots_v'])}, {core['residual']:.6g}")
    if wasm:
        print(f"{'brainforest WASM core fit (Node, in-process)':<46} {1e3 * wasm['median_s']:9.2f} {'-':>9} "
              f"{wasm['median_s'] / scipy_t:8.2f}  {int(wasm['knots_u'])} x {int(wasm['knots_v'])}, "
              f"{wasm['residual']:.6g}")
    knots = " ".join(f"{len(f.get_knots()[0])}x{len(f.get_knots()[1])}" for f in fits)
    fsum = sum(f.get_residual() for f in fits)
    print(f"{'scipy RectBivariateSpline x 3 coordinates':<46} {1e3 * scipy_t:9.2f} {scipy_mem:9.2f} {1.0:8.2f}  "
          f"{knots}, {fsum:.6g}")
    if cli:
        t, m, out = cli
        print(f"{'brainforest fit-surface (process + JSON I/O)':<46} {1e3 * t:9.2f} {m:9.1f} {t / scipy_t:8.2f}  "
              f"{len(out['knots_u'])} x {len(out['knots_v'])}, {out['residual']:.6g}")
    if wasm:
        print(f"WASM / native core fit: {wasm['median_s'] / core['median_s']:.2f} (goal <= 1.5); "
              f"first (cold) WASM fit {1e3 * wasm['first_s']:.1f} ms; WASM heap {wasm['heap_mib']:.0f} MiB after the fits")
    print("peak MiB: memory the fits add to the loaded data (whole command: the process's peak RSS).")
    print("ours fits the 3 coordinates jointly (one F summed over them); scipy fits each with S/3.")
    return 0


if __name__ == "__main__":
    sys.exit(main())
