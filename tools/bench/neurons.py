#!/usr/bin/python3
"""Benchmark: `brainforest neurons assign` and `neurons place` on an analytic shell model (issue 18's goals).

Model: --model DIR3/model.json, else the analytic spherical-shell model of tools/bench/locate.py (white 40 mm,
pial 43 mm, 8 x 12 macro elements of 8 x 8 x 1 elements: 6,144 elements, about 27,000 mm^3).
Rows, each one invocation of the whole command (process start, SWC in, drawer tree out, index.json), timed
with GNU time (wall, CPU = user + sys, peak resident memory), on the machine's cores:
  * assign --somata N (default 1,000,000) single-point cells: somata at random points inside the elements
    (locate.py's sampler), in one SWC file in um; goal <= 5 s;
  * place --cells N (default 100,000) copies of a 48-point template (a soma, a 600 um apical trunk with an
    oblique branch, four basal dendrites, an axon) at the density that gives N cells over the model; goal <= 30 s;
  * place of Debian's pyramid.nrn (2,116 points, through tools/nrn_to_swc.py) at --pyramid-cells (default
    5,000) cells, when python3-neuron is there.
The input writing (numpy) is not timed.  The machine is shared and has 2 noisy cores.

usage: tools/bench/neurons.py [--model DIR3/model.json] [--somata N] [--cells N] [--pyramid-cells N]
                             [--work DIR] [--brainforest PATH] [--seed S]
"""
import argparse
import importlib.util
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
_spec = importlib.util.spec_from_file_location("locate_bench", os.path.join(ROOT, "tools", "bench", "locate.py"))
locate = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(locate)


def timed(cmd, what):
    """Wall seconds, CPU seconds (user + sys: what the run costs when other jobs share the cores), peak RSS MiB
    (GNU time) and stdout of one command."""
    with tempfile.NamedTemporaryFile("r", suffix=".time") as t:
        full = ["/usr/bin/time", "-f", "%e %U %S %M", "-o", t.name] + cmd
        t0 = time.perf_counter()
        out = locate.run(full, what)
        wall = time.perf_counter() - t0
        _, u, s, m = t.read().split()[-4:]
        return (wall, float(u) + float(s)), int(m) / 1024.0, out


def write_somata(path, points_mm):
    """Single-point cells (a soma each) in um, one SWC file."""
    n = points_mm.shape[0]
    um = points_mm * 1000.0
    with open(path, "w") as f:
        f.write("# benchmark somata, um\n")
        chunk = 200000
        for s in range(0, n, chunk):
            block = um[s:s + chunk]
            ids = np.arange(s + 1, s + 1 + block.shape[0])
            f.write("".join(f"{i} 1 {x!r} {y!r} {z!r} 5.0 -1\n" for i, (x, y, z) in zip(ids, block.tolist())))


def write_template(path):
    rows = [(1, 1, 0.0, 0.0, 0.0, 10.0, -1)]

    def add(t, x, y, z, r, parent):
        rows.append((len(rows) + 1, t, x, y, z, r, parent))
        return len(rows)

    prev = 1
    for k in range(1, 31):
        prev = add(4, 3 * math.sin(0.7 * k), 20.0 * k, 3 * math.cos(0.5 * k), 2.0, prev)
    ob = 11
    for k in range(1, 6):
        ob = add(4, 20.0 * k, 200 + 10.0 * k, 0.0, 1.0, ob)
    for b in range(4):
        q = 1
        for k in range(1, 3):
            q = add(3, 25.0 * k * math.cos(b * math.pi / 2), -3.0 * k, 25.0 * k * math.sin(b * math.pi / 2), 1.0, q)
    a = 1
    for k in range(1, 5):
        a = add(2, 0.0, -40.0 * k, 0.0, 0.5, a)
    with open(path, "w") as f:
        f.write("# benchmark template cell, um\n")
        for r in rows:
            f.write(" ".join(str(v) for v in r) + "\n")
    return len(rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--model")
    ap.add_argument("--somata", type=int, default=1000000)
    ap.add_argument("--cells", type=int, default=100000)
    ap.add_argument("--pyramid-cells", type=int, default=5000)
    ap.add_argument("--work")
    ap.add_argument("--brainforest", default=os.path.join(ROOT, "build", "native", "native", "brainforest"))
    ap.add_argument("--seed", type=int, default=1)
    a = ap.parse_args()
    work = a.work or tempfile.mkdtemp(prefix="bf_bench_neurons_")
    os.makedirs(work, exist_ok=True)
    try:
        model = a.model or locate.shell_model(os.path.join(work, "model"))
        with open(model) as f:
            m = json.load(f)
        elements = m["elements"]["count"]
        nodes, conn = locate.read_geometry(model)
        # Volume of the analytic shell, or of the elements' node boxes as a rough stand-in for another model.
        if a.model:
            volume = None
        else:
            volume = (43.0 ** 3 - 40.0 ** 3) / 3 * (math.cos(0.3) - math.cos(2.84)) * 5.65
        rows = []

        somata = locate.sample_points(model, a.somata, "elements", a.seed)
        swc = os.path.join(work, "somata.swc")
        write_somata(swc, somata)
        t, mem, out = timed([a.brainforest, "neurons", "assign", "--model", model, "--swc", swc, "--out",
                             os.path.join(work, "assigned")], "neurons assign")
        s = json.loads(out)
        rows.append((f"assign {a.somata:,} somata (1 file, um)", s["cells"], s["points"], s["drawers"], t, mem, 5.0))

        template = os.path.join(work, "template.swc")
        npts = write_template(template)
        if volume is None:
            out = locate.run([a.brainforest, "neurons", "place", "--model", model, "--cell", template, "--per-element", "1",
                              "--out", os.path.join(work, "probe")], "neurons place (volume probe)")
            volume = json.loads(out)["volume_mm3"]
        density = a.cells / volume
        t, mem, out = timed([a.brainforest, "neurons", "place", "--model", model, "--cell", template, "--density",
                             repr(density), "--seed", str(a.seed), "--out", os.path.join(work, "placed")], "neurons place")
        s = json.loads(out)
        rows.append((f"place {a.cells:,} cells of {npts} points", s["cells"], s["points"], s["drawers"], t, mem, 30.0))

        pyramid = os.path.join(work, "pyramid.swc")
        conv = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "tools", "nrn_to_swc.py"), "--apical", "dendrite_1",
                               "/usr/share/nrn/demo/pyramid.nrn", pyramid], capture_output=True, text=True)
        if conv.returncode == 0 and a.pyramid_cells > 0:
            t, mem, out = timed([a.brainforest, "neurons", "place", "--model", model, "--cell", pyramid, "--density",
                                 repr(a.pyramid_cells / volume), "--seed", str(a.seed), "--out",
                                 os.path.join(work, "pyramids")], "neurons place (pyramid)")
            s = json.loads(out)
            rows.append((f"place {a.pyramid_cells:,} pyramid.nrn cells", s["cells"], s["points"], s["drawers"], t, mem, None))
        else:
            print(f"pyramid row skipped: {(conv.stderr or conv.stdout).strip()[-200:]}", file=sys.stderr)

        load = os.getloadavg()[0]
        print(f"model: {model}: {elements} elements, {volume:.0f} mm^3; {os.cpu_count()} cores, load average {load:.1f}")
        print(f"{'run':<40} {'cells':>10} {'points':>11} {'drawers':>8} {'wall s':>7} {'cpu s':>7} {'peak MiB':>9} "
              f"{'goal s':>7}")
        for name, cells, points, drawers, (wall, cpu), mem, goal in rows:
            g = f"{goal:7.0f}" if goal else f"{'':>7}"
            ok = "" if goal is None else ("  ok" if wall <= goal else "  OVER")
            print(f"{name:<40} {int(cells):>10,} {int(points):>11,} {int(drawers):>8,} {wall:7.2f} {cpu:7.2f} {mem:9.0f} "
                  f"{g}{ok}")
    finally:
        if not a.work:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
