#!/usr/bin/python3
"""Reference results from Dierckx's FITPACK as shipped in Debian's scipy.

Usage: scipy_spline_reference.py REQUEST.json RESULT.json

REQUEST is a list of cases; each case is one of
  {"kind": "splrep", "x": [...], "y": [...], "s": S, "per": 0|1, "k": 3}
  {"kind": "splprep", "u": [...], "points": [[x0, y0, ...], ...], "s": S, "per": 0|1, "k": 3}
  {"kind": "regrid", "u": [...], "v": [...], "z": [[...], ...] (len(u) x len(v)), "s": S, "k": [3, 3]}
  {"kind": "lsqgrid", "u": [...], "v": [...], "z": [[...], ...], "tu": [...], "tv": [...], "k": [3, 3]}
    (least squares on the given interior knots tu, tv: LSQBivariateSpline, i.e. surfit with iopt = -1,
     on the grid's points)
RESULT is the list of answers in the same order:
  {"knots": [...] (or "knots_u", "knots_v"), "coefficients": [...] (point-major for splprep,
   u-major for regrid), "residual": fp, "values": spline at the data sites (same layout as the input)}
Used by the native tests (test_spline_*.cpp) and the peer scripts; needs /usr/bin/python3.
"""
import json
import sys
import warnings

import numpy as np
from scipy import interpolate


def answer(case):
    kind = case["kind"]
    if kind == "splrep":
        x = np.asarray(case["x"], float)
        y = np.asarray(case["y"], float)
        k = int(case.get("k", 3))
        (t, c, _k), fp, ier, _msg = interpolate.splrep(x, y, k=k, s=float(case["s"]),
                                                      per=int(case.get("per", 0)), full_output=1)
        n = len(t)
        coef = c[: n - k - 1]
        return {"knots": t.tolist(), "coefficients": coef.tolist(), "residual": float(fp), "ier": int(ier),
                "values": interpolate.splev(x, (t, c, k)).tolist()}
    if kind == "splprep":
        u = np.asarray(case["u"], float)
        pts = np.asarray(case["points"], float)
        k = int(case.get("k", 3))
        ((t, c, _k), _u), fp, ier, msg = interpolate.splprep(list(pts.T), u=u, k=k, s=float(case["s"]),
                                                           per=int(case.get("per", 0)), full_output=1,
                                                           quiet=1)
        n = len(t)
        coef = np.array([ci[: n - k - 1] for ci in c]).T
        vals = np.array(interpolate.splev(u, (t, c, k))).T
        return {"knots": t.tolist(), "coefficients": coef.ravel().tolist(), "residual": float(fp),
                "ier": int(ier), "values": vals.tolist()}
    if kind == "regrid":
        u = np.asarray(case["u"], float)
        v = np.asarray(case["v"], float)
        z = np.asarray(case["z"], float)
        kx, ky = case.get("k", [3, 3])
        spl = interpolate.RectBivariateSpline(u, v, z, kx=kx, ky=ky, s=float(case["s"]))
        tu, tv = spl.get_knots()
        return {"knots_u": tu.tolist(), "knots_v": tv.tolist(), "coefficients": spl.get_coeffs().tolist(),
                "residual": float(spl.get_residual()), "values": spl(u, v).tolist()}
    if kind == "lsqgrid":
        u = np.asarray(case["u"], float)
        v = np.asarray(case["v"], float)
        z = np.asarray(case["z"], float)
        kx, ky = case.get("k", [3, 3])
        uu, vv = np.meshgrid(u, v, indexing="ij")
        spl = interpolate.LSQBivariateSpline(uu.ravel(), vv.ravel(), z.ravel(), np.asarray(case["tu"], float),
                                             np.asarray(case["tv"], float), kx=kx, ky=ky,
                                             bbox=[u[0], u[-1], v[0], v[-1]])
        tu, tv = spl.get_knots()
        return {"knots_u": tu.tolist(), "knots_v": tv.tolist(), "coefficients": spl.get_coeffs().tolist(),
                "residual": float(spl.get_residual()), "values": spl(u, v).tolist()}
    raise ValueError("unknown case kind " + kind)


def main():
    if len(sys.argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    with open(sys.argv[1]) as f:
        cases = json.load(f)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        out = [answer(c) for c in cases]
    with open(sys.argv[2], "w") as f:
        json.dump(out, f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
