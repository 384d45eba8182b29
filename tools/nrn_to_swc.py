#!/usr/bin/python3
"""Convert a NEURON cell (hoc with pt3dadd 3-D points, e.g. Debian's /usr/share/nrn/demo/pyramid.nrn) to SWC.

NEURON itself loads the cell (python3-neuron: `from neuron import h`, h.load_file), so the 3-D points, the
section tree and the section lengths are NEURON's own.  The SWC (docs/formats.md "SWC cells and drawer trees"):

  * every 3-D point of every section becomes one SWC point (the point count is the sum of n3d over the
    sections), radius diam3d / 2, in NEURON's units (um);
  * within a section the points are chained in order; the first point of a child section has as its parent
    the parent section's 3-D point nearest (in arc length) to the connection location parentseg().x;
  * the root is the soma's 3-D point nearest to its middle (arc length L / 2), where NEURON connects the
    primary neurites (`soma connect dendrite_1[0](0), 0.5`), and the soma's points hang from it in two chains
    towards its two ends: the soma's length is unchanged;
  * types by section name: soma 1, axon 2, apic/apical 4, dend/basal 3; a section of any other name takes its
    tree's type: --apical TREE names a primary tree (e.g. dendrite_1, the tree of pyramid.nrn that rises 1 mm
    along +y) as apical, every other tree is basal (3).

Section joins: a child's first 3-D point usually repeats the parent's point at the connection (ntscable's
output does so); the SWC keeps it as a zero-length segment, so point counts match NEURON's exactly.  A
primary neurite whose first point is away from the soma's middle (NEURON leaves the gap out of every
section's L) adds a *soma join* segment, from a type-1 parent to a non-soma child: the SWC's total cable
length is NEURON's sum of L plus these joins (printed, and checked by tests/native/test_nrn_to_swc.cpp).

usage: tools/nrn_to_swc.py [--apical TREE] [--json SUMMARY.json] CELL.hoc OUT.swc
"""
import argparse
import json
import math
import os
import sys


def section_type(name, tree, apical_tree):
    base = name.split("[")[0].split(".")[-1].lower()
    if base == "soma":
        return 1
    if base.startswith("axon"):
        return 2
    if base.startswith("apic") or (apical_tree and tree == apical_tree):
        return 4
    return 3  # dend*, basal*, and any other name


def arc_lengths(sec):
    s = [0.0]
    for i in range(1, int(sec.n3d())):
        s.append(s[-1] + math.dist((sec.x3d(i - 1), sec.y3d(i - 1), sec.z3d(i - 1)), (sec.x3d(i), sec.y3d(i), sec.z3d(i))))
    return s


def nearest_point(sec, x):
    s = arc_lengths(sec)
    target = x * s[-1]
    return min(range(len(s)), key=lambda i: (abs(s[i] - target), i))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("cell")
    ap.add_argument("out")
    ap.add_argument("--apical", default="", help="primary tree (section name without [k]) to type as apical (4)")
    ap.add_argument("--json", default="", help="write NEURON's counts and the conversion's to this file")
    a = ap.parse_args()

    from neuron import h  # python3-neuron

    if not h.load_file(a.cell):
        sys.exit(f"nrn_to_swc: {a.cell}: NEURON could not load it")
    sections = list(h.allsec())
    roots = [s for s in sections if s.parentseg() is None]
    if len(roots) != 1:
        sys.exit(f"nrn_to_swc: {a.cell}: {len(roots)} root sections; expected one (the soma)")
    root = roots[0]

    def tree_of(sec):
        # The primary tree a section belongs to: its ancestor whose parent is the root, by base name.
        while sec.parentseg() is not None and sec.parentseg().sec != root:
            sec = sec.parentseg().sec
        return sec.name().split("[")[0]

    ids = {}  # (section name, 3-D index) -> SWC id
    rows = []

    def add(sec, i, typ, parent):
        ident = len(rows) + 1
        rows.append((ident, typ, sec.x3d(i), sec.y3d(i), sec.z3d(i), sec.diam3d(i) / 2, parent))
        ids[(sec.name(), i)] = ident
        return ident

    # The soma: root at its middle, two chains to its ends.
    n = int(root.n3d())
    if n == 0:
        sys.exit(f"nrn_to_swc: {a.cell}: the root section has no 3-D points")
    mid = nearest_point(root, 0.5)
    rtype = section_type(root.name(), "", a.apical)
    add(root, mid, rtype, -1)
    prev = ids[(root.name(), mid)]
    for i in range(mid - 1, -1, -1):
        prev = add(root, i, rtype, prev)
    prev = ids[(root.name(), mid)]
    for i in range(mid + 1, n):
        prev = add(root, i, rtype, prev)

    # The other sections, each after its parent (depth-first from the root).
    joins = 0.0
    stack = list(reversed(list(root.children())))
    order = []
    while stack:
        sec = stack.pop()
        order.append(sec)
        stack.extend(reversed(list(sec.children())))
    for sec in order:
        seg = sec.parentseg()
        parent_sec = seg.sec
        k = nearest_point(parent_sec, seg.x)
        parent = ids[(parent_sec.name(), k)]
        typ = section_type(sec.name(), tree_of(sec), a.apical)
        if int(sec.n3d()) == 0:
            sys.exit(f"nrn_to_swc: {a.cell}: section {sec.name()} has no 3-D points")
        p0 = (sec.x3d(0), sec.y3d(0), sec.z3d(0))
        q = (parent_sec.x3d(k), parent_sec.y3d(k), parent_sec.z3d(k))
        if parent_sec == root:
            joins += math.dist(p0, q)
        for i in range(int(sec.n3d())):
            parent = add(sec, i, typ, parent)

    def num(v):
        return repr(float(v))

    with open(a.out + ".partial", "w") as f:
        f.write(f"# converted by tools/nrn_to_swc.py from {os.path.basename(a.cell)} (NEURON {h.nrnversion(5)})\n")
        f.write("# units: um (SWC convention); id type x y z radius parent\n")
        for r in rows:
            f.write(f"{r[0]} {r[1]} {num(r[2])} {num(r[3])} {num(r[4])} {num(r[5])} {r[6]}\n")
    os.replace(a.out + ".partial", a.out)
    summary = {
        "points": len(rows),
        "neuron_n3d": sum(int(s.n3d()) for s in sections),
        "neuron_length_um": math.fsum(s.L for s in sections),
        "soma_join_length_um": joins,
        "sections": len(sections),
    }
    if a.json:
        with open(a.json, "w") as f:
            json.dump(summary, f)
    print(json.dumps(summary))


if __name__ == "__main__":
    main()
