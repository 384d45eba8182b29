#!/usr/bin/python3
"""Benchmark: the macro-element stage on Colin27's right hemisphere, and its patch fits against FITPACK.

Runs `brainforest macro-elements` on the anatomy folder of `brainforest build` (out/anatomy/), --repeat times,
under GNU time: wall time and peak resident memory per run (the goal: <= 90 s and <= 4 GiB on this 2-core
machine) and the stage's own steps (steps_s).  The last run also writes every element's first white fitting grid
(--grids); in the same invocation scipy's FITPACK (scipy.interpolate.RectBivariateSpline, regrid) fits the same
grids, each coordinate with S/3 (ours fits the three coordinates jointly with one S, parsur's way), and the table
compares the summed fit times (ours: the stage's report.first_fits.seconds, the sum over elements of each fit's
time) and residuals.  The machine is shared and noisy: medians are reported.

usage: tools/bench/macro_elements.py [--input OUT] [--brainforest PATH] [--repeat N] [--work DIR] [--json OUT.json]
"""
import argparse
import glob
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


def run_once(brainforest, anatomy, out, grids=None):
    time_path = out + ".time"
    cmd = ["/usr/bin/time", "-f", "%e %U %S %M", "-o", time_path, brainforest, "macro-elements", "--quiet",
           "--anatomy", anatomy, "--out", out]
    if grids:
        cmd += ["--grids", grids]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("macro-elements failed: " + (p.stderr.strip().splitlines() or ["?"])[-1])
    wall, user, system, peak_kib = open(time_path).read().split()[-4:]
    summary = json.loads(p.stdout.strip().splitlines()[-1])
    return {"wall_s": float(wall), "cpu_s": float(user) + float(system), "peak_mib": int(peak_kib) / 1024.0,
            "steps_s": summary["report"]["steps_s"], "summary": summary}


def scipy_fits(grid_dir):
    """Fits every grid with RectBivariateSpline per coordinate (S/3 each): total seconds, summed residual."""
    grids = []
    for path in sorted(glob.glob(os.path.join(grid_dir, "*.grid.json"))):
        g = json.load(open(path))
        grids.append((np.array(g["u"]), np.array(g["v"]), np.array(g["values"]), g["smoothing"]))
    t0 = time.perf_counter()
    residual, unconverged = 0.0, 0
    for u, v, P, s in grids:
        for c in range(3):
            try:
                f = interpolate.RectBivariateSpline(u, v, P[:, :, c], kx=3, ky=3, s=s / 3)
                residual += f.get_residual()
            except ValueError:
                # FITPACK's ier = 3 (its p search hit maxit = 20): scipy raises; the time spent counts.
                unconverged += 1
    return time.perf_counter() - t0, residual, len(grids), unconverged


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--input", default=os.path.join(ROOT, "out"), help="output directory of `brainforest build`")
    ap.add_argument("--brainforest", default=os.path.join(ROOT, "build/native/native/brainforest"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--work", default=None)
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    work = args.work or tempfile.mkdtemp(prefix="bench-macro-")
    os.makedirs(work, exist_ok=True)
    anatomy = os.path.join(args.input, "anatomy")
    grids = os.path.join(work, "grids")
    runs = [run_once(args.brainforest, anatomy, os.path.join(work, "run%d" % i),
                     grids if i == args.repeat - 1 else None) for i in range(args.repeat)]
    med = lambda key: statistics.median(r[key] for r in runs)
    steps = {k: statistics.median(r["steps_s"][k] for r in runs) for k in runs[0]["steps_s"]}
    ours_fit = statistics.median(r["summary"]["report"]["first_fits"]["seconds"] for r in runs)
    scipy_times = []
    for _ in range(3):
        t, scipy_residual, count, unconverged = scipy_fits(grids)
        scipy_times.append(t)
    scipy_t = statistics.median(scipy_times)
    summary = runs[-1]["summary"]
    layout, report = summary["layout"], summary["report"]
    result = {"repeat": args.repeat, "wall_s": med("wall_s"), "cpu_s": med("cpu_s"), "peak_mib": med("peak_mib"),
              "runs": [{k: r[k] for k in ("wall_s", "cpu_s", "peak_mib")} for r in runs], "steps_s": steps,
              "fits": {"elements": count, "ours_s": ours_fit, "scipy_s": scipy_t, "ratio": ours_fit / scipy_t,
                       "scipy_residual": scipy_residual, "scipy_unconverged_fits": unconverged},
              "goals": {"wall_s": 90, "peak_mib": 4096},
              "goals_met": {"time": med("wall_s") <= 90, "memory": med("peak_mib") <= 4096},
              "layout": layout, "report": report}
    if args.json:
        with open(args.json, "w") as f:
            f.write(json.dumps(result, indent=2) + "\n")
    print(f"macro-elements on {anatomy}: {layout['macro_elements']} elements, {args.repeat} runs (medians)")
    print(f"{'':<40} {'value':>10} {'goal':>8}")
    print(f"{'wall time s':<40} {med('wall_s'):10.1f} {90:8}")
    print(f"{'cpu time s':<40} {med('cpu_s'):10.1f} {'':>8}")
    print(f"{'peak memory MiB':<40} {med('peak_mib'):10.0f} {4096:8}")
    for k, v in steps.items():
        print(f"  step {k:<34} {v:10.2f}")
    print(f"\n{'patch fits (same grids)':<40} {'time s':>10} {'/ scipy':>8}")
    print(f"{'brainforest fitGridSurface (parsur-like)':<40} {ours_fit:10.2f} {ours_fit / scipy_t:8.2f}")
    print(f"{'scipy RectBivariateSpline x 3 coords':<40} {scipy_t:10.2f} {1.0:8.2f}")
    print(f"({count} grids; scipy's summed residual {scipy_residual:.4g} mm^2; {unconverged} of {3 * count} "
          f"coordinate fits stopped by FITPACK's maxit, ier = 3)")
    fit = report["fit"]
    print(f"\nfit p95 white {fit['white']['p95_mm']:.3f} mm (max {fit['white']['max_mm']:.3f}), "
          f"pial {fit['pial']['p95_mm']:.3f} mm (max {fit['pial']['max_mm']:.3f})")
    return 0 if result["goals_met"]["time"] and result["goals_met"]["memory"] else 1


if __name__ == "__main__":
    sys.exit(main())
