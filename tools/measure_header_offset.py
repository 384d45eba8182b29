#!/usr/bin/python3
"""Measure the world-space offset between two scans of one subject.

Resamples MOVING (e.g. Colin27 ch2.nii.gz, 1 mm, the grid AAL was drawn on)
onto the grid of FIXED (e.g. ch2better.nii.gz, 0.5 mm) through their sform
matrices, shifted by each candidate (dx, dy, dz) in mm, and prints the
Pearson correlation over FIXED's brain voxels.  The shift with the highest
correlation is what `brainforest segment --atlas-shift` should be given
(it is added to FIXED's world coordinates when looking up the atlas).

usage: tools/measure_header_offset.py [FIXED MOVING] [--step MM] [--range MM]
Needs Debian's python3-nibabel and python3-scipy (run with /usr/bin/python3).
"""
import argparse
import itertools
import sys

import nibabel as nib
import numpy as np
from scipy import ndimage


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("fixed", nargs="?", default="/usr/share/mricron/templates/ch2better.nii.gz")
    ap.add_argument("moving", nargs="?", default="/usr/share/mricron/templates/ch2.nii.gz")
    ap.add_argument("--step", type=float, default=0.25)
    ap.add_argument("--range", type=float, default=1.0)
    ap.add_argument("--subsample", type=int, default=3, help="use every Nth fixed voxel along each axis")
    a = ap.parse_args()

    fixed, moving = nib.load(a.fixed), nib.load(a.moving)
    f = np.asarray(fixed.dataobj, dtype=np.float32)
    m = np.asarray(moving.dataobj, dtype=np.float32)
    s = a.subsample
    ijk = np.stack(np.meshgrid(*[np.arange(0, n, s) for n in f.shape], indexing="ij"), -1).reshape(-1, 3)
    values = f[ijk[:, 0], ijk[:, 1], ijk[:, 2]]
    keep = values > 0
    ijk, values = ijk[keep], values[keep]
    world = ijk @ fixed.affine[:3, :3].T + fixed.affine[:3, 3]
    to_moving = np.linalg.inv(moving.affine)
    steps = np.arange(-a.range, a.range + 1e-9, a.step)
    results = []
    for d in itertools.product(steps, steps, steps):
        p = (world + np.array(d)) @ to_moving[:3, :3].T + to_moving[:3, 3]
        sampled = ndimage.map_coordinates(m, p.T, order=1, mode="constant")
        results.append((np.corrcoef(values, sampled)[0, 1], d))
    results.sort(key=lambda r: -r[0])
    zero = [r for r in results if all(abs(x) < 1e-9 for x in r[1])][0]
    print(f"fixed  {a.fixed}\nmoving {a.moving}\nvoxels {values.size}")
    print(f"{'dx':>6} {'dy':>6} {'dz':>6}  correlation")
    print(f"{0:6.2f} {0:6.2f} {0:6.2f}  {zero[0]:.5f}  (as written)")
    for r, d in results[:5]:
        print(f"{d[0]:6.2f} {d[1]:6.2f} {d[2]:6.2f}  {r:.5f}")
    best = results[0][1]
    print(f"best shift: {best[0]:.2f},{best[1]:.2f},{best[2]:.2f} mm")
    return 0


if __name__ == "__main__":
    sys.exit(main())
