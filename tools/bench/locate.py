#!/usr/bin/python3
"""Benchmark: point location in the finite-element model, 1,000,000 points, native vs WASM, one core.

Model (in this order): --model DIR3/model.json; else the anatomy phantom through the pipeline
(bf_anatomy_phantom -> `brainforest anatomy` -> `macro-elements` -> `elements`, in --work); if a
stage of it fails (or with --shell), an analytic spherical-shell model written here (the sector map
of tests/support/analytic_hex_model.h, x = r(w) (sin th cos ph, sin th sin ph, cos th), nodes sampled
on the lattice, --shell-size MEs of 8 x 8 x 1 elements).
Points: --points random points inside the elements (a random element, uniform, and a random local
(u, v, w) in [0, 1]^3 mapped by the element's tricubic map in numpy), or with --sample box uniform in
the model's bounding box.  Rows, all timed in this one invocation on the same points and pinned to
one core (taskset -c --cpu):
  * native core: tools/bench/locate_bench (parseModel, PointLocator, a plain loop of locate: one
    thread), --runs passes in one process, median;
  * WASM core: tools/bench/locate_wasm.mjs, the same core compiled to WebAssembly (build/wasm/wasm,
    the Node build) called through the JS layer (bf.loadModel, model.locate on one Float64Array of
    all points), --runs passes after a warm-up, median; its ratio to the native core is the goal
    (<= 1.5);
  * whole command: `brainforest locate` (process start, CSV in and out, the model read), --runs
    invocations, median.  core/parallel.h takes its thread count from std::thread::hardware_concurrency
    (no environment variable); under taskset the command still starts that many threads, all on the
    one core, so its wall time is one core's.
Peak MiB: the process's peak resident memory (GNU time; for the cores: the whole process, model and
points included) and for the native core also what the locator and the pass add (VmHWM - VmRSS).
The machine is shared and has 2 noisy cores: compare ratios, not absolute times.

usage: tools/bench/locate.py [--model DIR3/model.json | --shell] [--points N] [--runs N] [--sample elements|box]
                            [--cpu K] [--work DIR] [--brainforest PATH] [--bench PATH] [--phantom PATH]
                            [--node PATH] [--wasm-dir DIR] [--seed S]
"""
import argparse
import json
import os
import shutil
import statistics
import struct
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def run(cmd, what, **kw):
    r = subprocess.run(cmd, capture_output=True, text=True, **kw)
    if r.returncode != 0:
        raise RuntimeError(f"{what} failed ({r.returncode}): {(r.stderr or r.stdout).strip()[-600:]}")
    return r.stdout


def timed(cmd, cpu, what):
    """Wall seconds, user + sys seconds, peak RSS MiB (GNU time) and stdout of one command on one core."""
    with tempfile.NamedTemporaryFile("r", suffix=".time") as t:
        full = ["taskset", "-c", str(cpu), "/usr/bin/time", "-f", "%e %U %S %M", "-o", t.name] + cmd
        t0 = time.perf_counter()
        out = run(full, what)
        wall = time.perf_counter() - t0
        e, u, s, m = t.read().split()[-4:]
        return wall, float(u) + float(s), int(m) / 1024.0, out


# --- models -----------------------------------------------------------------------------------------

def phantom_model(work, brainforest, phantom):
    """model.json of the anatomy phantom through the pipeline, or raises with the failing stage's message."""
    d = lambda *p: os.path.join(work, *p)
    if not os.access(phantom, os.X_OK):
        raise RuntimeError(f"{phantom}: not built (the bf_anatomy_phantom test helper)")
    run([phantom, d("phantom")], "bf_anatomy_phantom")
    run([brainforest, "anatomy", "--quiet", "--pial", d("phantom", "pial.ply"), "--white", d("phantom", "white.ply"),
         "--atlas", d("phantom", "atlas.nii.gz"), "--atlas-table", d("phantom", "atlas.txt"), "--atlas-shift", "0,0,0",
         "--out", d("anatomy")], "brainforest anatomy")
    run([brainforest, "macro-elements", "--quiet", "--anatomy", d("anatomy"), "--out", d("macro_elements")],
        "brainforest macro-elements")
    run([brainforest, "elements", "--quiet", "--macro-elements", d("macro_elements"), "--out", d("model")],
        "brainforest elements")
    return d("model", "model.json")


def shell_model(out_dir, me_u=8, me_v=12, eu=8, ev=8, ew=1, rw=40.0, rp=43.0, theta=(0.3, 2.84), phi=(0.0, 5.65)):
    """An analytic shell sector model (tests/support/analytic_hex_model.h) written as model.json + geometry."""
    nu, nv, nw = eu * me_u, ev * me_v, ew
    lu, lv, lw = 3 * nu + 1, 3 * nv + 1, 3 * nw + 1
    a, b, c = np.meshgrid(np.arange(lu) / (lu - 1), np.arange(lv) / (lv - 1), np.arange(lw) / (lw - 1), indexing="ij")
    th = theta[0] + a * (theta[1] - theta[0])
    ph = phi[0] + b * (phi[1] - phi[0])
    r = rw + c * (rp - rw)
    xyz = np.stack([r * np.sin(th) * np.cos(ph), r * np.sin(th) * np.sin(ph), r * np.cos(th)], axis=-1)
    nodes = xyz.transpose(2, 1, 0, 3).reshape(-1, 3)  # index a + lu (b + lv c)
    lattice = lambda A, B, C: A + lu * (B + lv * C)

    def elem_id(I, J, K):
        mu, i, mv, j = I // eu, I % eu, J // ev, J % ev
        return (mu * me_v + mv) * eu * ev * ew + K * eu * ev + j * eu + i + 1

    gyri = [{"id": g, "lobe": 1 if g <= (me_u + 1) // 2 else 2, "name": f"Shell_G{g}"} for g in range(1, me_u + 1)]
    lobes = [{"id": 1, "name": "Lobe_A"}, {"id": 2, "name": "Lobe_B"}]
    mes, cols, conn = [], {k: [] for k in ["macro_element", "index", "u", "v", "w", "neighbours", "faces",
                                              "volume_mm3", "scaled_jacobian", "min_jacobian_mm3"]}, []
    local = np.arange(4)
    for mu in range(me_u):
        for mv in range(me_v):
            me_id = len(mes) + 1
            nb = lambda x, y: None if x < 0 or y < 0 or x >= me_u or y >= me_v else x * me_v + y + 1
            mes.append({"id": me_id, "name": f"{gyri[mu]['name']}.{mv + 1}", "gyrus": mu + 1, "lobe": gyri[mu]["lobe"],
                        "neighbours": [nb(mu, mv - 1), nb(mu + 1, mv), nb(mu, mv + 1), nb(mu - 1, mv)],
                        "elements": [eu, ev, ew], "first_element": len(conn) + 1})
            for k in range(ew):
                for j in range(ev):
                    for i in range(eu):
                        I, J, K = mu * eu + i, mv * ev + j, k
                        across = [(0, 0, -1), (0, 0, 1), (0, -1, 0), (1, 0, 0), (0, 1, 0), (-1, 0, 0)]
                        n6 = []
                        for di, dj, dk in across:
                            x, y, z = I + di, J + dj, K + dk
                            n6.append(0 if min(x, y, z) < 0 or x >= nu or y >= nv or z >= nw else elem_id(x, y, z))
                        cols["macro_element"].append(me_id)
                        cols["index"] += [i, j, k]
                        cols["u"] += [i / eu, (i + 1) / eu]
                        cols["v"] += [j / ev, (j + 1) / ev]
                        cols["w"] += [k / ew, (k + 1) / ew]
                        cols["neighbours"] += n6
                        cols["faces"] += [0 if n else (1 if f == 0 else 2 if f == 1 else 3) for f, n in enumerate(n6)]
                        cols["volume_mm3"].append(0.0)
                        cols["scaled_jacobian"].append(0.9)
                        cols["min_jacobian_mm3"].append(1.0)
                        A, B, C = np.meshgrid(3 * I + local, 3 * J + local, 3 * K + local, indexing="ij")
                        conn.append(lattice(A, B, C).transpose(2, 1, 0).reshape(-1))  # a + 4 b + 16 c
    E = len(conn)
    model = {"format": "brainforest-model", "version": 1, "hemisphere": "right", "geometry": "model.geometry.bin",
             "counts": {"lobes": 2, "gyri": len(gyri), "macro_elements": len(mes), "elements": E, "nodes": len(nodes)},
             "lobes": lobes, "gyri": gyri, "macro_elements": mes, "elements": {"count": E, **cols}}
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, "model.json"), "w") as f:
        json.dump(model, f)
    with open(os.path.join(out_dir, "model.geometry.bin"), "wb") as f:
        f.write(b"BFGEOM1\0" + struct.pack("<II", len(nodes), E))
        f.write(np.ascontiguousarray(nodes, dtype="<f8").tobytes())
        f.write(np.asarray(conn, dtype="<i4").tobytes())
    return os.path.join(out_dir, "model.json")


def read_geometry(model_json):
    with open(os.path.join(os.path.dirname(model_json), "model.geometry.bin"), "rb") as f:
        raw = f.read()
    n, e = struct.unpack_from("<II", raw, 8)
    nodes = np.frombuffer(raw, "<f8", 3 * n, 16).reshape(n, 3)
    conn = np.frombuffer(raw, "<i4", 64 * e, 16 + 24 * n).reshape(e, 64)
    return nodes, conn


def lagrange(t):
    """Cubic Lagrange basis on 0, 1/3, 2/3, 1 at t (n) -> (n, 4)."""
    t = t[:, None]
    k = np.array([0, 1, 2, 3]) / 3.0
    out = np.ones((t.shape[0], 4))
    for m in range(4):
        for q in range(4):
            if q != m:
                out[:, m] *= (t[:, 0] - k[q]) / (k[m] - k[q])
    return out


def sample_points(model_json, n, how, seed):
    nodes, conn = read_geometry(model_json)
    rng = np.random.default_rng(seed)
    if how == "box":
        lo, hi = nodes.min(axis=0), nodes.max(axis=0)
        return lo + (hi - lo) * rng.random((n, 3))
    out = np.empty((n, 3))
    chunk = 100000
    for s in range(0, n, chunk):
        m = min(chunk, n - s)
        e = rng.integers(0, conn.shape[0], m)
        p = rng.random((m, 3))
        ba, bb, bc = lagrange(p[:, 0]), lagrange(p[:, 1]), lagrange(p[:, 2])
        w = np.einsum("na,nb,nc->ncba", ba, bb, bc).reshape(m, 64)  # node a + 4 b + 16 c
        out[s:s + m] = np.einsum("nk,nkx->nx", w, nodes[conn[e]])
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--model", help="DIR3/model.json (model.geometry.bin beside it)")
    ap.add_argument("--shell", action="store_true", help="use the analytic shell model, not the phantom")
    ap.add_argument("--shell-size", default="8x12", help="shell MEs in u x v (8 x 8 x 1 elements each)")
    ap.add_argument("--points", type=int, default=1000000)
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--sample", choices=["elements", "box"], default="elements")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--cpu", type=int, default=0, help="the core every row is pinned to (taskset -c)")
    ap.add_argument("--work", help="scratch folder (default: a temporary one, removed)")
    ap.add_argument("--brainforest", default=os.path.join(ROOT, "build/native/native/brainforest"))
    ap.add_argument("--bench", default=os.path.join(ROOT, "build/native/tools/bench/locate_bench"))
    ap.add_argument("--phantom", default=os.path.join(ROOT, "build/native/tests/bf_anatomy_phantom"))
    ap.add_argument("--node", default="node")
    ap.add_argument("--wasm-dir", default=os.path.join(ROOT, "build/wasm/wasm"))
    a = ap.parse_args()
    for path, what in [(a.bench, "cmake --build build/native --target locate_bench"),
                       (a.brainforest, "tools/build.sh native")]:
        if not os.access(path, os.X_OK):
            sys.exit(f"{path}: not built ({what})")
    if not os.path.exists(os.path.join(a.wasm_dir, "brainforest_core_node.wasm")):
        sys.exit(f"{a.wasm_dir}: the WASM core is not built (tools/build.sh wasm)")
    work = a.work or tempfile.mkdtemp(prefix="bf-bench-locate-")
    os.makedirs(work, exist_ok=True)
    try:
        source = ""
        model = a.model
        if not model and not a.shell:
            try:
                model = phantom_model(work, a.brainforest, a.phantom)
                source = "anatomy phantom (bf_anatomy_phantom -> anatomy -> macro-elements -> elements)"
            except RuntimeError as e:
                print(f"phantom model unavailable, using the analytic shell: {e}", file=sys.stderr)
        if not model:
            mu, mv = (int(x) for x in a.shell_size.split("x"))
            model = shell_model(os.path.join(work, "shell"), me_u=mu, me_v=mv)
            source = f"analytic shell, {mu} x {mv} MEs of 8 x 8 x 1 elements, r 40..43 mm"
        source = source or model
        t0 = time.perf_counter()
        pts = sample_points(model, a.points, a.sample, a.seed)
        gen_s = time.perf_counter() - t0
        f64 = os.path.join(work, "points.f64")
        pts.astype("<f8").tofile(f64)
        csv = os.path.join(work, "points.csv")
        with open(csv, "w") as f:
            f.write("x,y,z\n")
            np.savetxt(f, pts, fmt="%.17g", delimiter=",")

        nat_ans, wasm_ans = os.path.join(work, "native.bin"), os.path.join(work, "wasm.bin")
        nat_wall, _, nat_rss, out = timed([a.bench, model, f64, "--runs", str(a.runs), "--out", nat_ans], a.cpu,
                                          "locate_bench")
        nat = json.loads(out)
        wasm_wall, _, wasm_rss, out = timed([a.node, os.path.join(ROOT, "tools/bench/locate_wasm.mjs"), model, f64,
                                             "--runs", str(a.runs), "--out", wasm_ans, "--wasm-dir", a.wasm_dir],
                                            a.cpu, "locate_wasm.mjs")
        wasm = json.loads(out)
        cli_runs = []
        for _ in range(a.runs):
            wall, cpu_s, rss, out = timed([a.brainforest, "locate", "--model", model, "--points", csv, "--out",
                                           os.path.join(work, "located.csv")], a.cpu, "brainforest locate")
            cli_runs.append((wall, cpu_s, rss, json.loads(out)))
        cli_t = statistics.median(r[0] for r in cli_runs)
        cli_cpu = statistics.median(r[1] for r in cli_runs)
        cli_rss = max(r[2] for r in cli_runs)
        cli_inside = cli_runs[-1][3]["inside"]

        # The two cores' answers, point by point.
        n = a.points
        ne, we = (np.fromfile(p, "<i4", n) for p in (nat_ans, wasm_ans))
        nl = np.fromfile(nat_ans, "<f8", 3 * n, offset=4 * n)
        wl = np.fromfile(wasm_ans, "<f8", 3 * n, offset=4 * n)
        same = int(np.sum(ne == we))
        both = (ne == we) & (ne != 0)
        dl = float(np.max(np.abs(nl.reshape(-1, 3)[both] - wl.reshape(-1, 3)[both]))) if both.any() else 0.0

        ratio = wasm["median_s"] / nat["median_s"]
        print(f"model: {source}: {nat['elements']} elements; {n} points "
              f"({'inside random elements' if a.sample == 'elements' else 'uniform in the bounding box'}, "
              f"seed {a.seed}); median of {a.runs}; every row pinned to core {a.cpu} of {os.cpu_count()}")
        print(f"{'implementation':<50} {'points':>8} {'located':>8} {'time s':>8} {'peak MiB':>9} {'/ native':>9}")
        share = lambda k: f"{100.0 * k / n:7.3f}%"
        print(f"{'native core: locate_bench (1 thread, in-process)':<50} {n:8d} {share(nat['inside'])} "
              f"{nat['median_s']:8.3f} {nat_rss:9.1f} {1.0:9.2f}")
        print(f"{'WASM core: locate_wasm.mjs (Node, in-process)':<50} {n:8d} {share(wasm['inside'])} "
              f"{wasm['median_s']:8.3f} {wasm_rss:9.1f} {ratio:9.2f}")
        print(f"{'brainforest locate (process, CSV in/out, 1 core)':<50} {n:8d} {share(cli_inside)} "
              f"{cli_t:8.3f} {cli_rss:9.1f} {cli_t / nat['median_s']:9.2f}")
        print(f"WASM / native core: {ratio:.2f} (goal <= 1.5); brainforest locate: {cli_t:.2f} s wall, "
              f"{cli_cpu:.2f} s CPU for {n} points (goal <= 5 s on one core)")
        print(f"setup: native parse {nat['load_s']:.3f} s + locator {nat['build_s']:.3f} s; WASM loadModel "
              f"(parse + locator) {wasm['load_s']:.3f} s, first call (1000 points, cold) {1e3 * wasm['first_s']:.1f} ms, "
              f"heap {wasm['heap_mib']:.0f} MiB; native locator + pass add {nat['peak_extra_mib'] or float('nan'):.1f} MiB")
        print(f"agreement: {same} of {n} points in the same element native / WASM; local (u, v, w) differ by "
              f"{dl:.2e} at most; points generated in {gen_s:.1f} s")
        return 0
    finally:
        if not a.work:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
