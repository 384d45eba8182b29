#!/usr/bin/python3
"""Benchmark: big input files (issue 19), the old reader against the new one.

Generates contour stacks of about --sizes MB by repeating the sections of a real stack (out/contours/white.json
of `brainforest build`, or a synthetic one when it is missing) at new section offsets, and times `brainforest
inspect` on each with the OLD binary (default: the main checkout's build) and the NEW one (this tree's build):
wall time and peak RSS (GNU time).  Then the JSON size limit of the readers that still build a
document tree: `inspect` of anatomy.json (or a generated one) under `--max-json-mb 1`, which must fail at once
with one line.  Prints a table.

usage: tools/bench/big_files.py [--old BIN] [--new BIN] [--sizes 10,100,300] [--keep DIR]
"""
import argparse
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
NEW = os.path.join(ROOT, "build/native/native/brainforest")
OLD = "/work/main/build/native/native/brainforest"
SOURCE = os.path.join(ROOT, "out/contours/white.json")
SOURCE_OLD = os.path.join(os.path.dirname(OLD), "../../../out/contours/white.json")


def synthetic_source():
    def ring(cx, r, n):
        return [[cx + r * math.cos(2 * math.pi * i / n), r * math.sin(2 * math.pi * i / n)] for i in range(n)]
    return {"format": "brainforest-contours", "version": 1, "units": "mm", "name": "synthetic",
            "frame": {"origin": [0, 0, 0], "u": [1, 0, 0], "v": [0, 1, 0], "normal": [0, 0, 1]},
            "sections": [{"offset": 0.7 * k, "contours": [ring(0, 40, 2000), ring(100, 20, 1000)]} for k in range(100)]}


def write_stack(source, path, target_bytes):
    """Repeat the sections of `source` (new offsets, links shifted) until the file holds about target_bytes."""
    sections = source["sections"]
    first, last = sections[0]["offset"], sections[-1]["offset"]
    period = last - first + 0.7
    bodies = [json.dumps(s["contours"], separators=(",", ":")) for s in sections]
    copy_bytes = sum(len(b) + 40 for b in bodies)
    copies = max(1, round(target_bytes / copy_bytes))
    head = {k: source[k] for k in ("format", "version", "units", "name", "frame")}
    with open(path, "w") as f:
        f.write(json.dumps(head)[:-1] + ',\n"sections": [\n')
        for c in range(copies):
            for k, (s, body) in enumerate(zip(sections, bodies)):
                sep = "" if c == 0 and k == 0 else ",\n"
                f.write(f'{sep}{{"offset": {s["offset"] + c * period!r}, "contours": {body}}}')
        f.write("\n],\n\"links\": [")
        n = len(sections)
        links = [[l[0] + c * n, l[1], l[2]] for c in range(copies) for l in source.get("links", [])]
        f.write(",".join(f"[{a},{b},{d}]" for a, b, d in links))
        f.write("]}\n")
    return copies


def measure(cmd):
    """(seconds, peak RSS MB, exit code, stderr's last line) of one run, from GNU time (a child's own ru_maxrss
    read by this Python process could start from the Python process's size at the fork)."""
    with tempfile.NamedTemporaryFile("r") as t:
        r = subprocess.run(["/usr/bin/time", "-f", "%e %M", "-o", t.name] + cmd, stdout=subprocess.DEVNULL,
                           stderr=subprocess.PIPE, text=True)
        seconds, kb = t.read().split()[-2:]
    lines = r.stderr.strip().splitlines()
    return float(seconds), int(kb) / 1024.0, r.returncode, lines[-1] if lines else ""


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--old", default=OLD)
    ap.add_argument("--new", default=NEW)
    ap.add_argument("--sizes", default="10,100,300", help="contour stack sizes in MB")
    ap.add_argument("--keep", help="write the generated files here and keep them")
    a = ap.parse_args()
    for b in (a.old, a.new):
        if not os.access(b, os.X_OK):
            sys.exit(f"big_files.py: no program {b} (tools/build.sh native)")
    found = [p for p in (SOURCE, SOURCE_OLD) if os.path.exists(p)]
    source = json.load(open(found[0])) if found else synthetic_source()
    work = a.keep or tempfile.mkdtemp(prefix="bf_big_files.")
    os.makedirs(work, exist_ok=True)
    rows = []
    try:
        for mb in (float(s) for s in a.sizes.split(",")):
            path = os.path.join(work, f"stack_{mb:g}mb.json")
            write_stack(source, path, mb * 1e6)
            size = os.path.getsize(path) / 1e6
            for label, binary in (("old", a.old), ("new", a.new)):
                s, rss, rc, err = measure([binary, "inspect", path])
                rows.append((f"contour stack {mb:g} MB", label, size, s, rss, "ok" if rc == 0 else err))
        # A truncated stack: one line, non-zero exit, no crash.
        path = os.path.join(work, f"stack_{mb:g}mb.json")
        cut = os.path.join(work, "truncated.json")
        with open(path, "rb") as f, open(cut, "wb") as g:
            g.write(f.read(os.path.getsize(path) // 2))
        for label, binary in (("old", a.old), ("new", a.new)):
            s, rss, rc, err = measure([binary, "inspect", cut])
            rows.append(("truncated stack", label, os.path.getsize(cut) / 1e6, s, rss, f"exit {rc}: {err[-60:]}"))
        # The JSON size limit of the document-tree readers.
        # out/ of this tree, else of the old binary's checkout (BIN is CHECKOUT/build/native/native/brainforest).
        anatomy = os.path.join(ROOT, "out/anatomy/anatomy.json")
        if not os.path.exists(anatomy):
            anatomy = os.path.join(os.path.dirname(os.path.abspath(a.old)), "../../../out/anatomy/anatomy.json")
        anatomy = os.path.normpath(anatomy)
        if os.path.exists(anatomy):
            s, rss, rc, err = measure([a.old, "inspect", anatomy])
            rows.append(("anatomy.json", "old", os.path.getsize(anatomy) / 1e6, s, rss, "ok" if rc == 0 else err))
            s, rss, rc, err = measure([a.new, "inspect", anatomy])
            rows.append(("anatomy.json", "new", os.path.getsize(anatomy) / 1e6, s, rss, "ok" if rc == 0 else err))
            s, rss, rc, err = measure([a.new, "inspect", anatomy, "--max-json-mb", "1"])
            rows.append(("anatomy.json, limit 1 MB", "new", os.path.getsize(anatomy) / 1e6, s, rss,
                         f"exit {rc}: {err[-100:]}"))
    finally:
        if not a.keep:
            shutil.rmtree(work, ignore_errors=True)
    print(f"{'file':<26} {'reader':<6} {'size MB':>8} {'time s':>8} {'peak RSS MB':>12}  result")
    for name, label, size, s, rss, result in rows:
        print(f"{name:<26} {label:<6} {size:>8.1f} {s:>8.2f} {rss:>12.0f}  {result}")


if __name__ == "__main__":
    main()
