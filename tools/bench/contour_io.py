#!/usr/bin/python3
"""Benchmark: reading + validating contour stacks, native vs WebAssembly (same C++ reader).

Times `brainforest inspect` (native) and the WASM core's parseContours under Node on
(a) a synthetic stack of 256 sections x 5 contours x 1000 points (three holes, one island) and
(b) out/contours/pial.json when `brainforest build` has been run.  Median of RUNS runs each,
peak memory from GNU time; prints a table with the WASM/native ratio.

usage: tools/bench/contour_io.py [--runs N]
"""
import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BF = os.path.join(ROOT, "build/native/native/brainforest")

NODE_TIMER = r"""
import { loadBrainForest } from '%s';
import fs from 'node:fs';
const bf = await loadBrainForest();
const text = fs.readFileSync(process.argv[2], 'utf8');
const t0 = performance.now();
const r = bf.parseContours(text);
console.log(JSON.stringify({seconds: (performance.now() - t0) / 1000, points: r.summary.points}));
"""


def synthetic_stack(path):
    def ring(cx, cy, r, wiggle, n, cw):
        s = -1 if cw else 1
        return [[cx + r * (1 + wiggle * math.sin(23 * s * 2 * math.pi * i / n)) * math.cos(s * 2 * math.pi * i / n),
                 cy + r * (1 + wiggle * math.sin(23 * s * 2 * math.pi * i / n)) * math.sin(s * 2 * math.pi * i / n)]
                for i in range(n)]
    sections = [{"offset": 0.7 * k, "contours": [ring(0, 0, 60, 0.05, 1000, False), ring(-25, 0, 10, 0.1, 1000, True),
                                                 ring(25, 0, 10, 0.1, 1000, True), ring(0, 30, 8, 0.1, 1000, True),
                                                 ring(150, 0, 20, 0.1, 1000, False)]} for k in range(256)]
    doc = {"format": "brainforest-contours", "version": 1, "units": "mm", "name": "bench",
           "frame": {"origin": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0], "normal": [0, 0, 1]}, "sections": sections}
    with open(path, "w") as f:
        json.dump(doc, f)


def gnu_time(cmd):
    with tempfile.NamedTemporaryFile("r") as t:
        r = subprocess.run(["/usr/bin/time", "-f", "%e %M", "-o", t.name] + cmd, capture_output=True, text=True)
        if r.returncode != 0:
            sys.exit(f"failed: {' '.join(cmd)}\n{r.stderr}")
        wall, kb = t.read().split()[-2:]
        return float(wall), int(kb) / 1024.0, r.stdout


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=3)
    a = ap.parse_args()
    work = tempfile.mkdtemp(prefix="bf-bench-io-")
    files = [("synthetic 256x5x1000", os.path.join(work, "synthetic.json"))]
    synthetic_stack(files[0][1])
    pial = os.path.join(ROOT, "out/contours/pial.json")
    if os.path.exists(pial):
        files.append(("Colin27 pial (out/)", pial))
    timer = os.path.join(work, "time_wasm.mjs")
    with open(timer, "w") as f:
        f.write(NODE_TIMER % os.path.join(ROOT, "wasm/brainforest_node.mjs"))
    env = dict(os.environ, NODE_PATH="/usr/share/nodejs")
    print(f"{'stack':<24} {'MB':>6} {'native s':>9} {'native MiB':>11} {'wasm s':>8} {'wasm MiB':>9} {'wasm/native':>12}")
    for label, path in files:
        native, nmem, wasm, wmem = [], [], [], []
        for _ in range(a.runs):
            wall, mem, _ = gnu_time([BF, "inspect", path])
            native.append(wall)
            nmem.append(mem)
            wall, mem, out = gnu_time(["node", timer, path])
            wasm.append(json.loads(out)["seconds"])
            wmem.append(mem)
        n, w = statistics.median(native), statistics.median(wasm)
        print(f"{label:<24} {os.path.getsize(path) / 1e6:6.1f} {n:9.3f} {statistics.median(nmem):11.0f} "
              f"{w:8.3f} {statistics.median(wmem):9.0f} {w / n:12.2f}")
    print("native = whole `brainforest inspect` process; wasm = parseContours call inside Node (module loaded)")


if __name__ == "__main__":
    main()
