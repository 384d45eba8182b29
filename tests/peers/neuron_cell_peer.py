#!/usr/bin/python3
"""Peer of tools/nrn_to_swc.py: NEURON's own counts of a hoc cell, written as JSON.

NEURON (python3-neuron) loads the cell and reports the sum over its sections of n3d (3-D points) and of L
(section length, um: NEURON's arc length of the section's 3-D points), and per primary tree (the base name of
a section, e.g. dendrite_1 for dendrite_1[7]) the same two sums.  Nothing of the converter is used.

usage: neuron_cell_peer.py CELL.hoc OUT.json
"""
import json
import math
import sys

from neuron import h

if len(sys.argv) != 3:
    sys.exit(__doc__)
if not h.load_file(sys.argv[1]):
    sys.exit(f"neuron_cell_peer: NEURON could not load {sys.argv[1]}")
trees = {}
for sec in h.allsec():
    t = trees.setdefault(sec.name().split("[")[0], {"n3d": 0, "lengths": []})
    t["n3d"] += int(sec.n3d())
    t["lengths"].append(sec.L)
out = {
    "n3d": sum(t["n3d"] for t in trees.values()),
    "length_um": math.fsum(l for t in trees.values() for l in t["lengths"]),
    "trees": {k: {"n3d": t["n3d"], "length_um": math.fsum(t["lengths"])} for k, t in trees.items()},
}
with open(sys.argv[2], "w") as f:
    json.dump(out, f)
