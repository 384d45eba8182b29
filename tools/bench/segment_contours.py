#!/usr/bin/python3
"""Benchmark: segment + contours on Colin27's right hemisphere (issue goal: <= 30 s, <= 4 GB on 2 cores).

Runs, RUNS times each, the separate `segment` and `contours` (pial, white) commands and prints a table of
median wall time and peak resident memory (GNU time); the goal applies to their sum (which includes writing
and re-reading the solids as NIfTI).  The machine is shared and noisy: medians of several runs.

usage: tools/bench/segment_contours.py [--runs N] [--brainforest PATH]
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def timed(cmd):
    """Run cmd under GNU time; return (wall seconds, peak RSS MiB)."""
    with tempfile.NamedTemporaryFile("r", suffix=".time") as t:
        r = subprocess.run(["/usr/bin/time", "-f", "%e %M", "-o", t.name] + cmd, stdout=subprocess.DEVNULL,
                           stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            sys.exit(f"failed: {' '.join(cmd)}\n{r.stderr}")
        wall, kb = t.read().split()[-2:]
        return float(wall), int(kb) / 1024.0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--brainforest", default=os.path.join(ROOT, "build/native/native/brainforest"))
    a = ap.parse_args()
    bf = a.brainforest
    if not os.access(bf, os.X_OK):
        sys.exit(f"{bf}: not built (run tools/build.sh)")
    work = tempfile.mkdtemp(prefix="bf-bench-")
    seg = os.path.join(work, "seg")
    rows = {}
    for _ in range(a.runs):
        for name, cmd in [
            ("segment", [bf, "segment", "--quiet", "--out", seg]),
            ("contours pial", [bf, "contours", "--quiet", "--solid", os.path.join(seg, "pial.nii.gz"),
                               "--out", os.path.join(work, "pial.json")]),
            ("contours white", [bf, "contours", "--quiet", "--solid", os.path.join(seg, "white.nii.gz"),
                                "--out", os.path.join(work, "white.json")]),
        ]:
            rows.setdefault(name, []).append(timed(cmd))
    print(f"Colin27 right hemisphere, {a.runs} runs, {os.cpu_count()} cores (median wall time, peak RSS)")
    print(f"{'step':<36} {'time s':>8} {'peak MiB':>9} {'time/goal':>10} {'mem/goal':>9}")
    total_t = total_m = 0
    for name, runs in rows.items():
        t = statistics.median(r[0] for r in runs)
        m = statistics.median(r[1] for r in runs)
        total_t += t
        total_m = max(total_m, m)
        print(f"{name:<36} {t:8.2f} {m:9.0f} {'-':>10} {'-':>9}")
    print(f"{'segment + contours':<36} {total_t:8.2f} {total_m:9.0f} {total_t / 30:10.2f} {total_m / 4096:9.2f}")
    print("goal: segment + contours <= 30 s and <= 4096 MiB (ratios < 1 meet it)")


if __name__ == "__main__":
    main()
