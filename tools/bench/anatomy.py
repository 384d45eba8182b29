#!/usr/bin/python3
"""Benchmark: the anatomy stage on Colin27's right hemisphere.

Runs `brainforest anatomy` on the surfaces of `brainforest build` (out/surfaces/{pial,white}.ply) with the default
AAL atlas and the default data's atlas shift (+0.5, -0.5, 0) mm, --repeat times, under GNU time: wall time and peak
resident memory per run (the goal: <= 60 s and <= 4 GiB on this 2-core machine), and the share of each step of
the stage's own report (steps_s).  The machine is shared and noisy: medians are reported.

usage: tools/bench/anatomy.py [--input OUT] [--brainforest PATH] [--repeat N] [--work DIR] [--json OUT.json]
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ATLAS = "/usr/share/mricron/templates/aal.nii.gz"
TABLE = "/usr/share/mricron/templates/aal.nii.txt"


def run_once(brainforest, surfaces, out):
    time_path = out + ".time"
    cmd = ["/usr/bin/time", "-f", "%e %U %S %M", "-o", time_path, brainforest, "anatomy", "--quiet",
           "--pial", os.path.join(surfaces, "pial.ply"), "--white", os.path.join(surfaces, "white.ply"),
           "--atlas", ATLAS, "--atlas-table", TABLE, "--atlas-shift", "0.5,-0.5,0", "--out", out]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("anatomy failed: " + (p.stderr.strip().splitlines() or ["?"])[-1])
    wall, user, system, peak_kib = open(time_path).read().split()[-4:]
    summary = json.loads(p.stdout.strip().splitlines()[-1])
    return {"wall_s": float(wall), "cpu_s": float(user) + float(system), "peak_mib": int(peak_kib) / 1024.0,
            "steps_s": summary["steps_s"], "summary": summary}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--input", default=os.path.join(ROOT, "out"), help="output directory of `brainforest build`")
    ap.add_argument("--brainforest", default=os.path.join(ROOT, "build/native/native/brainforest"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--work", default=None)
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    work = args.work or tempfile.mkdtemp(prefix="bench-anatomy-")
    surfaces = os.path.join(args.input, "surfaces")
    runs = [run_once(args.brainforest, surfaces, os.path.join(work, "run%d" % i)) for i in range(args.repeat)]
    med = lambda key: statistics.median(r[key] for r in runs)
    steps = {k: statistics.median(r["steps_s"][k] for r in runs) for k in runs[0]["steps_s"]}
    total = steps.get("total_s", med("wall_s"))
    result = {"repeat": args.repeat, "wall_s": med("wall_s"), "cpu_s": med("cpu_s"), "peak_mib": med("peak_mib"),
              "runs": [{k: r[k] for k in ("wall_s", "cpu_s", "peak_mib")} for r in runs], "steps_s": steps,
              "goals": {"wall_s": 60, "peak_mib": 4096},
              "goals_met": {"time": med("wall_s") <= 60, "memory": med("peak_mib") <= 4096},
              "summary": runs[-1]["summary"]}
    text = json.dumps(result, indent=2)
    if args.json:
        with open(args.json, "w") as f:
            f.write(text + "\n")
    print("anatomy stage on %s, median of %d runs" % (surfaces, args.repeat))
    print("| wall s | CPU s | peak MiB | goal (60 s, 4096 MiB) |")
    print("|---|---|---|---|")
    print("| %.1f | %.1f | %.0f | %s |" % (result["wall_s"], result["cpu_s"], result["peak_mib"],
                                          "met" if all(result["goals_met"].values()) else "not met"))
    print("\n| step | s (median) | share of the wall time |")
    print("|---|---|---|")
    wall = result["wall_s"]
    accounted = total + steps.get("read_s", 0) + steps.get("write_s", 0)
    for k, v in steps.items():
        if k != "total_s":
            print("| %s | %.2f | %.1f %% |" % (k[:-2], v, 100.0 * v / wall if wall else 0))
    print("| other (start, exit) | %.2f | %.1f %% |" % (wall - accounted, 100.0 * (wall - accounted) / wall if wall else 0))


if __name__ == "__main__":
    main()
