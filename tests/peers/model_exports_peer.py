#!/usr/bin/python3
"""Peer test of the model exports (native/io/model_vtu_writer, model_msh_writer)
on the analytic shell-sector model (tests/support/analytic_hex_model.h): VTK
(Debian's python3-vtk9) reads model.vtu and Gmsh (python3-gmsh) reads
model.msh, each evaluates the elements with its own basis and point order, and
the results are compared with the sector's analytic map, which this script
re-implements from the sector's parameters alone.

Usage: model_exports_peer.py --vtu FILE --msh FILE [--rw 40 --rp 43 --theta0 0.6
       --theta1 1.4 --phi0 0.2 --phi1 1.1 --meU 2 --meV 2 --eu 2 --ev 3 --ew 1]
       [--tol 1e-2]

Checks (exit 1 on any failure, 77 when vtk or gmsh is not installed):
  vtu: cell count; every cell VTK_LAGRANGE_HEXAHEDRON with 64 points; VTK's
       EvaluateLocation at its own 64 nodal parametric points against the map
       (nodes are sampled from it: ~1e-12 mm, this fixes the point order) and on
       a 5^3 grid of parametric points (interpolation error, < tol mm); the cell
       arrays lobe, gyrus, macro_element, element (Int32) equal to the sector's
       layout, volume (Float64) within 1e-4 relative of the analytic element
       volume, scaled_jacobian (Float64) equal to vtkMeshQuality's hexahedral
       scaled Jacobian of the cell's 8 corners (1e-9) and positive.
  msh: element count, all of type 92 (64-node hexahedron); one 3D physical
       group per gyrus with name Gyrus_<id>, one volume entity, and that gyrus's
       element ids; each element's nodes at Gmsh's reference coordinates of type
       92 mapped by the sector (~1e-12 mm: fixes the node order) and equal to the
       .vtu's points; Gmsh's getJacobians positive and its physical coordinates
       on a 5^3 grid within tol mm of the map.
Prints the measured maxima.
"""
import argparse
import math
import sys

try:
    import numpy as np
    import vtkmodules.all as vtk
    from vtkmodules.util.numpy_support import vtk_to_numpy
    import gmsh
except ImportError as e:  # pragma: no cover
    print("model_exports_peer: missing module: %s" % e)
    sys.exit(77)

VTK_LAGRANGE_HEXAHEDRON = 72
GMSH_HEX64 = 92


class Sector:
    def __init__(self, a):
        self.__dict__.update(vars(a))
        self.nu, self.nv, self.nw = self.eu * self.meU, self.ev * self.meV, self.ew

    def map(self, u, v, w):
        th = self.theta0 + u * (self.theta1 - self.theta0)
        ph = self.phi0 + v * (self.phi1 - self.phi0)
        r = self.rw + w * (self.rp - self.rw)
        return np.stack([r * np.sin(th) * np.cos(ph), r * np.sin(th) * np.sin(ph), r * np.cos(th)], axis=-1)

    def elements(self):
        """The sector's elements in id order: (id, ME id, gyrus, lobe, (gi, gj, gk) global cell index)."""
        out = []
        for mu in range(self.meU):
            for mv in range(self.meV):
                me = mu * self.meV + mv + 1
                gyrus = mu + 1
                lobe = 1 if gyrus <= (self.meU + 1) // 2 else 2
                for k in range(self.ew):
                    for j in range(self.ev):
                        for i in range(self.eu):
                            out.append((len(out) + 1, me, gyrus, lobe, (mu * self.eu + i, mv * self.ev + j, k)))
        return out

    def element_map(self, cell, p):
        """Position of local parameters p (n x 3, in [0, 1]) of the element at global cell index `cell`."""
        gi, gj, gk = cell
        return self.map((gi + p[:, 0]) / self.nu, (gj + p[:, 1]) / self.nv, (gk + p[:, 2]) / self.nw)

    def element_volume(self, cell):
        gi, gj, gk = cell
        th = [self.theta0 + (gi + d) / self.nu * (self.theta1 - self.theta0) for d in (0, 1)]
        ph = [self.phi0 + (gj + d) / self.nv * (self.phi1 - self.phi0) for d in (0, 1)]
        r = [self.rw + (gk + d) / self.nw * (self.rp - self.rw) for d in (0, 1)]
        return (r[1] ** 3 - r[0] ** 3) / 3 * (math.cos(th[0]) - math.cos(th[1])) * (ph[1] - ph[0])


NODE_TOL, VOLUME_TOL = 1e-9, 1e-4


def parametric_grid():
    t = np.array([0.0, 0.17, 0.5, 0.83, 1.0])
    return np.array([(a, b, c) for c in t for b in t for a in t])


class Checks:
    def __init__(self):
        self.failures = 0

    def expect(self, ok, what):
        if not ok:
            self.failures += 1
            print("FAIL: " + what)
        return ok


def check_vtu(path, sector, tol, ck):
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    elements = sector.elements()
    n = grid.GetNumberOfCells()
    if not ck.expect(n == len(elements), "vtu: %d cells, expected %d" % (n, len(elements))):
        return None
    types = {grid.GetCellType(c) for c in range(n)}
    ck.expect(types == {VTK_LAGRANGE_HEXAHEDRON}, "vtu: cell types %s" % sorted(types))

    cd = grid.GetCellData()
    arrays = {}
    for name, vtk_type in (("lobe", vtk.VTK_INT), ("gyrus", vtk.VTK_INT), ("macro_element", vtk.VTK_INT),
                           ("element", vtk.VTK_INT), ("scaled_jacobian", vtk.VTK_DOUBLE), ("volume", vtk.VTK_DOUBLE)):
        a = cd.GetArray(name)
        if ck.expect(a is not None, "vtu: no cell array %s" % name):
            ck.expect(a.GetDataType() == vtk_type, "vtu: %s has VTK type %d" % (name, a.GetDataType()))
            arrays[name] = vtk_to_numpy(a)
    if len(arrays) < 6:
        return None
    expected = np.array([e[:4] for e in elements])
    for col, name in enumerate(("element", "macro_element", "gyrus", "lobe")):
        ck.expect(np.array_equal(arrays[name], expected[:, col]), "vtu: %s values differ from the layout" % name)
    analytic_volume = np.array([sector.element_volume(e[4]) for e in elements])
    vol_rel = float(np.max(np.abs(arrays["volume"] / analytic_volume - 1)))
    ck.expect(vol_rel < VOLUME_TOL, "vtu: volume relative error %.3g" % vol_rel)

    # Evaluation by VTK's own Lagrange basis and point order.
    grid_p = parametric_grid()
    node_err = interp_err = 0.0
    sub = vtk.reference(0)
    x = [0.0, 0.0, 0.0]
    weights = [0.0] * 64
    linear = vtk.vtkUnstructuredGrid()
    linear.SetPoints(grid.GetPoints())
    linear.Allocate(n)
    for c, e in enumerate(elements):
        cell = grid.GetCell(c)
        if not ck.expect(cell.GetNumberOfPoints() == 64 and cell.GetClassName() == "vtkLagrangeHexahedron",
                         "vtu: cell %d is %s with %d points" % (c, cell.GetClassName(), cell.GetNumberOfPoints())):
            return None
        pc = cell.GetParametricCoords()
        nodal = np.array([pc[i] for i in range(3 * 64)]).reshape(64, 3)
        for params, sink in ((nodal, "node"), (grid_p, "interp")):
            got = np.empty((len(params), 3))
            for q, p in enumerate(params):
                cell.EvaluateLocation(sub, list(p), x, weights)
                got[q] = x
            err = float(np.max(np.linalg.norm(got - sector.element_map(e[4], params), axis=1)))
            if sink == "node":
                node_err = max(node_err, err)
            else:
                interp_err = max(interp_err, err)
        ids = cell.GetPointIds()
        linear.InsertNextCell(vtk.VTK_HEXAHEDRON, 8, [ids.GetId(i) for i in range(8)])
    ck.expect(node_err < NODE_TOL, "vtu: VTK's nodes off the map by %.3g mm (point order)" % node_err)
    ck.expect(interp_err < tol, "vtu: VTK's interpolant off the map by %.3g mm (tol %g)" % (interp_err, tol))

    quality = vtk.vtkMeshQuality()
    quality.SetInputData(linear)
    quality.SetHexQualityMeasureToScaledJacobian()
    quality.Update()
    sj = vtk_to_numpy(quality.GetOutput().GetCellData().GetArray("Quality"))
    sj_err = float(np.max(np.abs(sj - arrays["scaled_jacobian"])))
    ck.expect(sj_err < 1e-9, "vtu: scaled_jacobian differs from vtkMeshQuality's by %.3g" % sj_err)
    ck.expect(float(np.min(sj)) > 0, "vtu: scaled Jacobian %.3g <= 0 (orientation)" % float(np.min(sj)))
    print("vtu: %d cells, %d points; VTK nodes vs map %.2e mm, VTK interpolant vs map %.2e mm; "
          "volume rel %.2e; scaled_jacobian vs vtkMeshQuality %.2e (min %.4f)"
          % (n, grid.GetNumberOfPoints(), node_err, interp_err, vol_rel, sj_err, float(np.min(sj))))
    return vtk_to_numpy(grid.GetPoints().GetData())


def check_msh(path, sector, tol, ck, vtu_points):
    gmsh.initialize(readConfigFiles=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.open(path)
        elements = sector.elements()
        types, tags, _ = gmsh.model.mesh.getElements(3)
        ck.expect(list(types) == [GMSH_HEX64], "msh: element types %s" % list(types))
        count = sum(len(t) for t in tags)
        if not ck.expect(count == len(elements), "msh: %d elements, expected %d" % (count, len(elements))):
            return

        groups = sorted(gmsh.model.getPhysicalGroups(3))
        gyri = sorted({e[2] for e in elements})
        ck.expect([g[1] for g in groups] == gyri, "msh: physical groups %s, expected gyri %s" % (groups, gyri))
        for _, tag in groups:
            name = gmsh.model.getPhysicalName(3, tag)
            ck.expect(name == "Gyrus_%d" % tag, "msh: physical group %d named %r" % (tag, name))
            ents = list(gmsh.model.getEntitiesForPhysicalGroup(3, tag))
            ck.expect(ents == [tag], "msh: physical group %d has entities %s" % (tag, ents))
            got = sorted(int(t) for ts in gmsh.model.mesh.getElements(3, tag)[1] for t in ts)
            want = [e[0] for e in elements if e[2] == tag]
            ck.expect(got == want, "msh: gyrus %d has elements %s, expected %s" % (tag, got, want))

        node_tags, coords, _ = gmsh.model.mesh.getNodes()
        xyz = {int(t): coords[3 * i:3 * i + 3] for i, t in enumerate(node_tags)}
        props = gmsh.model.mesh.getElementProperties(GMSH_HEX64)
        ref = (np.array(props[4]).reshape(-1, 3) + 1) / 2  # Gmsh's [-1, 1]^3 -> the element's [0, 1]^3
        el_tags, el_nodes = gmsh.model.mesh.getElementsByType(GMSH_HEX64)
        el_nodes = np.array(el_nodes, dtype=np.int64).reshape(-1, 64)
        by_id = {e[0]: e for e in elements}
        node_err = vtu_diff = 0.0
        for tag, nodes in zip(el_tags, el_nodes):
            e = by_id[int(tag)]
            got = np.array([xyz[int(t)] for t in nodes])
            node_err = max(node_err, float(np.max(np.linalg.norm(got - sector.element_map(e[4], ref), axis=1))))
            if vtu_points is not None:
                vtu_diff = max(vtu_diff, float(np.max(np.abs(got - vtu_points[nodes - 1]))))
        ck.expect(node_err < NODE_TOL, "msh: nodes off the map by %.3g mm (node order)" % node_err)
        ck.expect(vtu_diff == 0.0, "msh: node coordinates differ from the vtu's points by %.3g mm" % vtu_diff)

        local = parametric_grid()
        _, dets, phys = gmsh.model.mesh.getJacobians(GMSH_HEX64, list((2 * local - 1).ravel()))
        dets = np.array(dets).reshape(len(el_tags), -1)
        phys = np.array(phys).reshape(len(el_tags), -1, 3)
        interp_err = 0.0
        for q, tag in enumerate(el_tags):
            e = by_id[int(tag)]
            interp_err = max(interp_err, float(np.max(np.linalg.norm(phys[q] - sector.element_map(e[4], local), axis=1))))
        ck.expect(float(dets.min()) > 0, "msh: Gmsh's Jacobian determinant %.3g <= 0" % float(dets.min()))
        ck.expect(interp_err < tol, "msh: Gmsh's interpolant off the map by %.3g mm (tol %g)" % (interp_err, tol))
        print("msh: %d elements in %d gyri, %d nodes; Gmsh nodes vs map %.2e mm, vs vtu %.1e; "
              "Gmsh interpolant vs map %.2e mm; min det J %.3g"
              % (count, len(groups), len(node_tags), node_err, vtu_diff, interp_err, float(dets.min())))
    finally:
        gmsh.finalize()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--vtu", required=True)
    ap.add_argument("--msh", required=True)
    for name, default in (("rw", 40.0), ("rp", 43.0), ("theta0", 0.6), ("theta1", 1.4), ("phi0", 0.2), ("phi1", 1.1)):
        ap.add_argument("--" + name, type=float, default=default)
    for name, default in (("meU", 2), ("meV", 2), ("eu", 2), ("ev", 3), ("ew", 1)):
        ap.add_argument("--" + name, type=int, default=default)
    ap.add_argument("--tol", type=float, default=1e-2, help="interpolation error bound, mm")
    # A model whose nodes come from spline patches approximating the sector (the CLI test's) is checked
    # with looser node and volume bounds; a wrong point order still puts nodes millimetres off.
    ap.add_argument("--node-tol", type=float, default=1e-9, help="node-to-map bound, mm")
    ap.add_argument("--volume-tol", type=float, default=1e-4, help="relative element volume bound")
    a = ap.parse_args()
    global NODE_TOL, VOLUME_TOL
    NODE_TOL, VOLUME_TOL = a.node_tol, a.volume_tol
    tol = a.tol
    sector = Sector(argparse.Namespace(**{k: v for k, v in vars(a).items()
                                         if k not in ("vtu", "msh", "tol", "node_tol", "volume_tol")}))
    ck = Checks()
    points = check_vtu(a.vtu, sector, tol, ck)
    check_msh(a.msh, sector, tol, ck, points)
    print("model_exports_peer: %s" % ("ok" if ck.failures == 0 else "%d failures" % ck.failures))
    return 1 if ck.failures else 0


if __name__ == "__main__":
    sys.exit(main())
