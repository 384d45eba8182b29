#!/usr/bin/python3
"""Peer test: `brainforest fit-surface` / `fit-curve` against Dierckx's FITPACK in
Debian's scipy (RectBivariateSpline, splrep, splrep per=1; the periodic parsur form,
which scipy does not expose, through scipy's bisplev evaluation of our output).

Usage: fit_cli_vs_scipy.py BRAINFOREST_BINARY [SCRATCH_DIR]
Prints one row per case (knot difference, residual relative difference, value
difference relative to the data range) and exits 1 on any disagreement
(knots > 1e-9 * domain, residual > 1e-6 relative, values > 1e-8 * range).
"""
import json
import os
import subprocess
import sys
import tempfile

import numpy as np
from scipy import interpolate


def run(binary, args):
    r = subprocess.run([binary] + args, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(" ".join(args) + ": " + r.stderr.strip())


def main():
    if len(sys.argv) < 2:
        sys.stderr.write(__doc__)
        return 2
    binary = sys.argv[1]
    scratch = sys.argv[2] if len(sys.argv) > 2 else tempfile.mkdtemp(prefix="bf-fit-peer-")
    os.makedirs(scratch, exist_ok=True)
    rng = np.random.default_rng(7)
    failures = 0
    print("%-34s %10s %12s %12s %12s %s" % ("case", "knots", "knot diff", "F rel diff", "value diff", "ok"))

    def grid(name, u, v, z):
        nonlocal failures
        energy = float(np.sum((z - z.mean()) ** 2))
        for f in (0.0, 1e-3, 1e-1, 10.0):
            s = f * energy
            gpath, opath = os.path.join(scratch, "grid.json"), os.path.join(scratch, "surf.json")
            with open(gpath, "w") as fh:
                json.dump({"u": u.tolist(), "v": v.tolist(), "values": z.tolist()}, fh)
            run(binary, ["fit-surface", "--grid", gpath, "--smoothing", repr(s), "--out", opath])
            ours = json.load(open(opath))
            ref = interpolate.RectBivariateSpline(u, v, z, s=s)
            tu, tv = ref.get_knots()
            same = len(tu) == len(ours["knots_u"]) and len(tv) == len(ours["knots_v"])
            kd = max(np.max(np.abs(tu - ours["knots_u"])), np.max(np.abs(tv - ours["knots_v"]))) if same else np.inf
            fr = abs(ours["residual"] - ref.get_residual()) / max(abs(ref.get_residual()), 1e-300) if s > 0 else 0.0
            c = np.array(ours["coefficients"])
            vals = interpolate.bisplev(u, v, (np.array(ours["knots_u"]), np.array(ours["knots_v"]), c, 3, 3))
            vd = float(np.max(np.abs(vals - ref(u, v)))) / float(np.ptp(z))
            ok = kd <= 1e-9 * max(np.ptp(u), np.ptp(v)) and fr <= 1e-6 and vd <= 1e-8
            failures += not ok
            print("%-34s %10s %12.3g %12.3g %12.3g %s" % ("%s S=%.4g" % (name, s), "%d,%d" % (len(tu), len(tv)),
                                                           kd, fr, vd, "ok" if ok else "FAIL"))

    u = np.linspace(0, 3, 30); v = np.linspace(-1, 2, 25)
    grid("smooth", u, v, np.sin(u)[:, None] * np.cos(v)[None, :])
    u = np.linspace(0, 4, 40); v = np.linspace(0, 3, 35)
    grid("noisy", u, v, np.sin(2 * u)[:, None] + np.cos(3 * v)[None, :] + 0.1 * rng.standard_normal((40, 35)))
    u = np.linspace(-1, 1, 35); v = np.linspace(-1, 1, 30)
    grid("steep", u, v, np.tanh(10 * (u[:, None] + 0.3 * v[None, :])))
    u = np.linspace(0, 1, 20); v = np.linspace(0, 1, 22)
    grid("nearly flat", u, v, 1 + 1e-3 * u[:, None] - 2e-3 * v[None, :] + 1e-5 * rng.standard_normal((20, 22)))
    u = 5 * np.linspace(0, 1, 28) ** 1.7; v = -2 + 4 * np.linspace(0, 1, 33) ** 1.4
    grid("non-uniform", u, v, np.exp(-0.3 * u)[:, None] * np.sin(2 * v)[None, :] + 0.02 * rng.standard_normal((28, 33)))

    def curve(name, x, y, per):
        nonlocal failures
        for s in (0.0, 0.01, 0.3, 3.0, 1e4):
            ppath, opath = os.path.join(scratch, "pts.json"), os.path.join(scratch, "curve.json")
            with open(ppath, "w") as fh:
                json.dump({"t": x.tolist(), "points": y.tolist()}, fh)
            run(binary, ["fit-curve", "--points", ppath, "--smoothing", repr(s), "--out", opath] + (["--periodic"] if per else []))
            ours = json.load(open(opath))
            (t, c, k), fp, ier, _m = interpolate.splrep(x, y, s=s, per=per, full_output=1)
            same = len(t) == len(ours["knots"])
            kd = float(np.max(np.abs(t - ours["knots"]))) if same else np.inf
            fr = abs(ours["residual"] - fp) / max(abs(fp), 1e-300) if s > 0 else 0.0
            oc = np.array(ours["coefficients"])
            vals = interpolate.splev(x, (np.array(ours["knots"]), np.concatenate([oc, np.zeros(k + 1)]), 3))
            vd = float(np.max(np.abs(vals - interpolate.splev(x, (t, c, k))))) / float(np.ptp(y))
            ok = kd <= 1e-9 * np.ptp(x) and fr <= 1e-6 and vd <= 1e-8
            failures += not ok
            print("%-34s %10d %12.3g %12.3g %12.3g %s" % ("%s S=%.4g" % (name, s), len(t), kd, fr, vd, "ok" if ok else "FAIL"))

    def periodic_surface(name, u, v, P, pu, pv):
        """parsur form (scipy has no parsur): our SPLINE.json evaluated by scipy's bisplev (FITPACK fpbisp)
        must give back our F at the used grid lines and be continuous across the seams."""
        nonlocal failures
        area = float(np.sum(np.linalg.norm(np.cross(P[1:, :-1] - P[:-1, :-1], P[:-1, 1:] - P[:-1, :-1]), axis=-1)))
        for rel in (0.0, 1e-8, 1e-6):
            gpath, opath = os.path.join(scratch, "pgrid.json"), os.path.join(scratch, "psurf.json")
            with open(gpath, "w") as fh:
                json.dump({"u": u.tolist(), "v": v.tolist(), "values": P.tolist(), "periodic_u": pu,
                           "periodic_v": pv}, fh)
            run(binary, ["fit-surface", "--grid", gpath, "--relative-smoothing", repr(rel), "--out", opath])
            ours = json.load(open(opath))
            tu, tv = np.array(ours["knots_u"]), np.array(ours["knots_v"])
            c = np.array(ours["coefficients"]).reshape(len(tu) - 4, len(tv) - 4, 3)
            uu, vv = (u[:-1] if pu else u), (v[:-1] if pv else v)
            vals = np.stack([interpolate.bisplev(uu, vv, (tu, tv, c[:, :, d].ravel(), 3, 3)) for d in range(3)], -1)
            f = float(np.sum((vals - P[:len(uu), :len(vv)]) ** 2))
            fr = abs(f - ours["residual"]) / max(ours["residual"], 1e-300) if rel > 0 else f
            seam = 0.0
            ends = lambda t: (t[3], t[-4] * (1 - 1e-15))
            for d in range(3):
                tck = (tu, tv, c[:, :, d].ravel(), 3, 3)
                if pu:
                    a, b = ends(tu)
                    seam = max(seam, float(np.max(np.abs(interpolate.bisplev([a], v, tck) - interpolate.bisplev([b], v, tck)))))
                if pv:
                    a, b = ends(tv)
                    seam = max(seam, float(np.max(np.abs(interpolate.bisplev(u, [a], tck) - interpolate.bisplev(u, [b], tck)))))
            ok = ours["periodic_u"] == pu and ours["periodic_v"] == pv and fr <= (1e-8 if rel > 0 else 1e-20) and seam <= 1e-9
            failures += not ok
            print("%-34s %10s %12s %12.3g %12.3g %s" % ("%s S'=%g" % (name, rel), "%d,%d" % (len(tu), len(tv)), "-",
                                                        fr, seam, "ok" if ok else "FAIL"))

    print("%-34s %10s %12s %12s %12s" % ("parsur (periodic)", "knots", "", "F vs bisplev", "seam jump"))
    u = np.linspace(0, 2 * np.pi, 41); v = np.linspace(0, 2 * np.pi, 29)
    U, V = np.meshgrid(u, v, indexing="ij")
    P = np.stack([(3 + np.cos(V)) * np.cos(U), (3 + np.cos(V)) * np.sin(U), np.sin(V)], -1)
    P[-1, :] = P[0, :]; P[:, -1] = P[:, 0]
    periodic_surface("torus (u, v periodic)", u, v, P, True, True)
    v = np.linspace(0, 5, 15)
    U, V = np.meshgrid(u, v, indexing="ij")
    P = np.stack([2 * np.cos(U), 2 * np.sin(U), V + 0.01 * rng.standard_normal(U.shape)], -1); P[-1] = P[0]
    periodic_surface("cylinder (u periodic)", u, v, P, True, False)

    x = np.sort(rng.uniform(0, 10, 150)); x[0], x[-1] = 0, 10
    curve("curve open", x, np.sin(x) + 0.05 * rng.standard_normal(150), 0)
    x = np.linspace(0, 2 * np.pi, 120)
    y = np.sin(x) + 0.3 * np.cos(4 * x) + 0.05 * rng.standard_normal(120); y[-1] = y[0]
    curve("curve periodic", x, y, 1)
    print("%d disagreement(s)" % failures)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
