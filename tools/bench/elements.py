#!/usr/bin/python3
"""Benchmark: the element stage (`brainforest elements`) on a macro-elements folder of Colin27's size.

Colin27's real macro elements (out/macro_elements/, written by `brainforest build`) are refused by the stage today
(inverted elements: their white and pial patches cross, an upstream problem), so the timed workload is synthetic:
the analytic folder of tests/support/analytic_macro_folder.h (test::SectorMacroFolder: a spherical shell sector,
white radius --rw, pial --rp, theta --theta0..--theta1 along u, phi --phi0..--phi1 along v, --me-u x --me-v macro
elements, bicubic patches of --spans knot spans, a (theta, phi) grid surface of --grid-per-me cells per ME per
direction), written once (not timed) by the test-support generator bf_sector_macro_folder
(tests/support/make_sector_macro_folder.cpp).  The defaults match Colin27's model: 34 x 34 = 1156 MEs (Colin27:
1150) of 21 spans per direction (Colin27's count: 11 x 11 elements per ME at --split 2, ~139k elements), two
surfaces of ~1.04 M vertices each (Colin27's white: 1.19 M).

Then `brainforest elements` runs --runs times (median) under GNU time (/usr/bin/time -v: wall time, CPU time,
peak resident memory), each into a fresh folder; the table gives those, the stage's own steps (model.json's
report.steps_s: read, subdivide, quality, labels, properties, total; the files' writing is outside total_s and shows
as wall - total_s), the shell sampling of the properties step and the output files' sizes.  Goal: the stage
<= 60 s; the whole MRI -> FE model (`brainforest build` + this stage) <= 5 min and <= 4 GiB.  The whole build
cannot reach a model today (the refusal above): the script says so, and prints the last recorded build report
(out/report.json, through the macro-elements stage) beside the measured stage as a projection, not a measurement.

With --colin27 DIR2 (default: out/macro_elements if it exists; --colin27 '' skips it) the stage also runs once on
the real Colin27 macro elements: the time until its refusal and its message.

No peer exists for this stage (no other tool subdivides tricubic macro elements into this model), so there is no
ratio column.  The machine is shared and has 2 noisy cores: medians are reported.  The properties step draws
shell points in the model's bounding box; its closest-point queries are bounded by the shell's reach from the white
(elements/model_properties.h), so the synthetic shell's hollow costs no more than a brain's interior.
"""
import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
GOAL_ELEMENTS_S, GOAL_BUILD_S, GOAL_MIB = 60, 300, 4096
STEPS = ("read", "subdivide", "quality", "labels", "properties", "total_s")
OUTPUTS = ("model.json", "model.geometry.bin", "model.vtu", "model.msh", "model.glb", "white.elements.label.gii",
           "pial.elements.label.gii")


def gnu_time(cmd):
    """(returncode, stdout, stderr, wall s, cpu s, peak MiB) of cmd under /usr/bin/time -v."""
    with tempfile.NamedTemporaryFile("r", suffix=".time") as t:
        t0 = time.perf_counter()
        p = subprocess.run(["/usr/bin/time", "-v", "-o", t.name] + cmd, capture_output=True, text=True)
        wall = time.perf_counter() - t0
        v = t.read()
    field = lambda name: re.search(re.escape(name) + r":\s*(\S+)", v)
    m = field("Elapsed (wall clock) time (h:mm:ss or m:ss)")
    if m:  # GNU time's own clock, h:mm:ss or m:ss
        parts = [float(x) for x in m.group(1).split(":")]
        wall = sum(x * 60 ** k for k, x in enumerate(reversed(parts)))
    cpu = sum(float(field(k).group(1)) for k in ("User time (seconds)", "System time (seconds)") if field(k))
    peak = int(field("Maximum resident set size (kbytes)").group(1)) / 1024.0 if field("Maximum resident set size (kbytes)") else float("nan")
    return p.returncode, p.stdout, p.stderr, wall, cpu, peak


def last_line(text):
    lines = [l for l in text.strip().splitlines() if l.strip()]
    return lines[-1] if lines else "?"


def generate(args, folder):
    if not os.access(args.generator, os.X_OK):
        sys.exit(f"{args.generator}: not built (cmake --build build/native --target bf_sector_macro_folder)")
    cmd = [args.generator, folder]
    for k in ("me_u", "me_v", "spans", "grid_per_me", "rw", "rp", "theta0", "theta1", "phi0", "phi1"):
        if getattr(args, k) is not None:
            cmd += ["--" + k.replace("_", "-"), str(getattr(args, k))]
    t0 = time.perf_counter()
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit("bf_sector_macro_folder failed: " + last_line(p.stderr))
    info = json.loads(last_line(p.stdout))
    info["seconds"] = time.perf_counter() - t0
    return info


def run_stage(brainforest, folder, out):
    shutil.rmtree(out, ignore_errors=True)
    rc, stdout, stderr, wall, cpu, peak = gnu_time(
        [brainforest, "elements", "--quiet", "--macro-elements", folder, "--out", out])
    if rc != 0:
        sys.exit("brainforest elements failed on the synthetic folder: " + last_line(stderr))
    report = json.load(open(os.path.join(out, "model.json")))["report"]
    return {"wall_s": wall, "cpu_s": cpu, "peak_mib": peak, "steps_s": report["steps_s"], "report": report}


def shell_draws(model_json, report):
    """The properties step's rejection-sampling draws, from its shell volume estimate (box volume x accepted / draws)."""
    m = json.load(open(model_json))
    lo = [min(l["bbox"][0][k] for l in m["lobes"]) for k in range(3)]
    hi = [max(l["bbox"][1][k] for l in m["lobes"]) for k in range(3)]
    box = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2])
    s = report["properties"]
    vol, pts = s["similar"]["shell_volume_mm3"], s["disjoint"]["shell_points"]
    return box * pts / vol if vol > 0 else float("nan"), pts


def colin27_refusal(brainforest, folder, work):
    out = os.path.join(work, "colin27_model")
    rc, stdout, stderr, wall, cpu, peak = gnu_time(
        [brainforest, "elements", "--quiet", "--macro-elements", folder, "--out", out])
    shutil.rmtree(out, ignore_errors=True)
    return {"folder": folder, "returncode": rc, "wall_s": wall, "cpu_s": cpu, "peak_mib": peak,
            "message": last_line(stderr) if rc != 0 else "accepted (no refusal)"}


def mib(path):
    return os.path.getsize(path) / 2 ** 20 if os.path.exists(path) else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--work", default=None, help="scratch folder (default: a new temporary one, removed at the end)")
    ap.add_argument("--folder", default=None, help="an existing macro-elements folder to time instead of generating one")
    default_colin = os.path.join(ROOT, "out", "macro_elements")
    ap.add_argument("--colin27", default=default_colin if os.path.isdir(default_colin) else "",
                    help="Colin27's macro-elements folder for the refusal run ('' skips it)")
    ap.add_argument("--brainforest", default=os.path.join(ROOT, "build/native/native/brainforest"))
    ap.add_argument("--generator", default=os.path.join(ROOT, "build/native/tests/bf_sector_macro_folder"))
    ap.add_argument("--build-report", default=os.path.join(ROOT, "out", "report.json"))
    ap.add_argument("--me-u", type=int, default=34)
    ap.add_argument("--me-v", type=int, default=34)
    ap.add_argument("--spans", type=int, default=21)
    ap.add_argument("--grid-per-me", type=int, default=30)
    for k, d in (("rw", None), ("rp", None), ("theta0", 0.3), ("theta1", 2.8), ("phi0", -2.8), ("phi1", 2.8)):
        ap.add_argument("--" + k, type=float, default=d)
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    if not os.access(args.brainforest, os.X_OK):
        sys.exit(f"{args.brainforest}: not built")
    work = args.work or tempfile.mkdtemp(prefix="bench-elements-")
    os.makedirs(work, exist_ok=True)
    try:
        return bench(args, work)
    finally:
        if not args.work:
            shutil.rmtree(work, ignore_errors=True)


def bench(args, work):
    if args.folder:
        folder, gen = args.folder, None
    else:
        folder = os.path.join(work, "sector_macro_elements")
        shutil.rmtree(folder, ignore_errors=True)
        gen = generate(args, folder)
    input_mib = sum(mib(os.path.join(folder, f)) for f in os.listdir(folder))
    out = os.path.join(work, "model")
    runs = [run_stage(args.brainforest, folder, out) for _ in range(args.runs)]
    med = lambda key: statistics.median(r[key] for r in runs)
    steps = {k: statistics.median(r["steps_s"][k] for r in runs) for k in STEPS if k in runs[0]["steps_s"]}
    write_s = statistics.median(r["wall_s"] - r["steps_s"]["total_s"] for r in runs)
    report = runs[-1]["report"]
    draws, accepted = shell_draws(os.path.join(out, "model.json"), report)
    sizes = {f: mib(os.path.join(out, f)) for f in OUTPUTS}
    colin = colin27_refusal(args.brainforest, args.colin27, work) if args.colin27 else None
    build = None
    if os.path.exists(args.build_report):
        b = json.load(open(args.build_report))
        build = {"path": args.build_report, "total_s": b.get("total_s"),
                 "through": [k for k in b if isinstance(b[k], dict)]}
    wall, peak = med("wall_s"), med("peak_mib")
    met = {"elements_time": wall <= GOAL_ELEMENTS_S, "elements_memory": peak <= GOAL_MIB}
    q, c = report["quality"], report["counts"]
    result = {"runs": args.runs, "folder": folder, "generated": gen, "input_mib": input_mib, "wall_s": wall,
              "cpu_s": med("cpu_s"), "peak_mib": peak, "write_s": write_s, "steps_s": steps,
              "all_runs": [{k: r[k] for k in ("wall_s", "cpu_s", "peak_mib")} for r in runs],
              "shell_sampling": {"draws": draws, "accepted": accepted}, "output_mib": sizes,
              "counts": c, "quality": q, "colin27": colin, "build_report": build,
              "goals": {"elements_s": GOAL_ELEMENTS_S, "build_s": GOAL_BUILD_S, "peak_mib": GOAL_MIB},
              "goals_met": met, "whole_build_measured": False}
    if args.json:
        with open(args.json, "w") as f:
            f.write(json.dumps(result, indent=2) + "\n")

    if gen:
        print(f"synthetic macro elements ({folder}): {gen['me_u']} x {gen['me_v']} = {gen['macro_elements']} MEs of "
              f"{gen['spans']} spans, {gen['surface_vertices']:,} vertices per surface, {input_mib:.0f} MiB "
              f"(generated in {gen['seconds']:.1f} s, not timed)")
    else:
        print(f"macro elements {folder}: {input_mib:.0f} MiB")
    print(f"model: {c['elements']:,.0f} elements, {c['nodes']:,.0f} nodes; {q['inverted']} inverted, scaled Jacobian "
          f"min {q['scaled_jacobian']['min']:.4f}, min Jacobian {q['min_jacobian_mm3']:.3g} mm^3")
    print(f"\nbrainforest elements, {args.runs} runs (medians; no peer exists for this stage)")
    print(f"{'':<40} {'value':>10} {'goal':>8}")
    print(f"{'wall time s':<40} {wall:10.1f} {GOAL_ELEMENTS_S:8}")
    print(f"{'cpu time s (user + sys)':<40} {med('cpu_s'):10.1f} {'':>8}")
    print(f"{'peak memory MiB':<40} {peak:10.0f} {GOAL_MIB:8}")
    for k, v in steps.items():
        print(f"  step {k:<34} {v:10.2f}")
    print(f"  {'writing + process (wall - total_s)':<39} {write_s:10.2f}")
    print(f"  (properties: shell sampling ~{draws:,.0f} draws in the bounding box for {accepted:,} shell points)")
    print(f"  runs: " + ", ".join(f"{r['wall_s']:.1f} s / {r['peak_mib']:.0f} MiB" for r in runs))
    print(f"\n{'output file':<40} {'MiB':>10}")
    for f, s in sizes.items():
        print(f"{f:<40} {s:10.1f}")
    print(f"{'total':<40} {sum(sizes.values()):10.1f}")
    print(f"\ngoal: elements <= {GOAL_ELEMENTS_S} s: {'met' if met['elements_time'] else 'NOT met'} ({wall:.1f} s); "
          f"peak <= {GOAL_MIB} MiB: {'met' if met['elements_memory'] else 'NOT met'} ({peak:.0f} MiB)")
    print(f"goal: whole MRI -> FE model <= {GOAL_BUILD_S} s and <= {GOAL_MIB} MiB: NOT MEASURED - it cannot run today "
          f"(the elements stage refuses Colin27's macro elements)")
    if build and build["total_s"] is not None:
        print(f"  last recorded build report {build['path']} (stages: {', '.join(build['through'])}): "
              f"{build['total_s']:.0f} s; + this stage's median {wall:.0f} s = {build['total_s'] + wall:.0f} s "
              f"(a projection from a different run, not a measurement)")
    if colin:
        print(f"\nColin27 ({colin['folder']}): {'refused' if colin['returncode'] else 'accepted'} after "
              f"{colin['wall_s']:.1f} s (peak {colin['peak_mib']:.0f} MiB): {colin['message']}")
    return 0 if met["elements_time"] and met["elements_memory"] else 1


if __name__ == "__main__":
    sys.exit(main())
