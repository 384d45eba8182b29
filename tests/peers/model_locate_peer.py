#!/usr/bin/python3
"""Peer test of a model's exports and point location on any model (not only one
of known geometry): VTK (Debian's python3-vtk9) reads model.vtu and Gmsh
(python3-gmsh) reads model.msh; both must hold --elements cells, and VTK's own
point location (vtkStaticCellLocator over its Lagrange hexahedra, the cell's
EvaluatePosition) must name the same element as `brainforest locate` for at
least --agree of the points.  Where the locator finds no cell, the point counts
as agreeing when VTK's own map of the cell that `locate` names takes the
located (u,v,w) (inside the unit cube) to the point within 1e-6 mm: on
strongly curved cells VTK's inverse (EvaluatePosition) misses points that its
own forward map puts in the cell (22 of 2,000 on the anatomy phantom).

Usage: model_locate_peer.py --vtu FILE --msh FILE --elements N --located CSV [--agree 0.99]
  CSV: `brainforest locate` output (x,y,z,element,...; element 0 = in none).
Exit 0 when every check holds, 1 otherwise, 77 when vtk or gmsh is missing.
"""
import argparse
import csv
import sys

try:
    import vtkmodules.all as vtk
    from vtkmodules.util.numpy_support import vtk_to_numpy
    import gmsh
except ImportError as e:  # pragma: no cover
    print("model_locate_peer: missing module: %s" % e)
    sys.exit(77)

GMSH_HEX64 = 92


def maps_back(grid, c, x, row, tolerance=1e-6):
    """VTK's own map of cell c (the exported Lagrange hexahedron) takes the located (u,v,w), inside the unit
    cube, to x.  On strongly curved cells VTK's inverse (EvaluatePosition) misses points that this forward
    map puts in the cell."""
    p = [float(row["u"]), float(row["v"]), float(row["w"])]
    if not all(0.0 <= t <= 1.0 for t in p):
        return False
    y, sub, weights = [0.0] * 3, vtk.reference(0), [0.0] * 64
    grid.GetCell(c).EvaluateLocation(sub, p, y, weights)
    return sum((y[k] - x[k]) ** 2 for k in range(3)) ** 0.5 <= tolerance


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--vtu", required=True)
    ap.add_argument("--msh", required=True)
    ap.add_argument("--elements", type=int, required=True)
    ap.add_argument("--located", required=True)
    ap.add_argument("--agree", type=float, default=0.99)
    a = ap.parse_args()
    ok = True

    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(a.vtu)
    reader.Update()
    grid = reader.GetOutput()
    ids = vtk_to_numpy(grid.GetCellData().GetArray("element"))
    print("vtu: %d cells" % grid.GetNumberOfCells())
    ok &= grid.GetNumberOfCells() == a.elements

    gmsh.initialize(readConfigFiles=False)
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.open(a.msh)
        tags, _ = gmsh.model.mesh.getElementsByType(GMSH_HEX64)
        print("msh: %d elements of type 92" % len(tags))
        ok &= len(tags) == a.elements
    finally:
        gmsh.finalize()

    locator = vtk.vtkStaticCellLocator()
    locator.SetDataSet(grid)
    locator.BuildLocator()
    cell = vtk.vtkGenericCell()
    pcoords, weights = [0.0] * 3, [0.0] * 64
    agree = total = confirmed = 0
    cell_of = {int(e): i for i, e in enumerate(ids)}
    with open(a.located) as f:
        for row in csv.DictReader(f):
            x = [float(row["x"]), float(row["y"]), float(row["z"])]
            c = locator.FindCell(x, 1e-12, cell, pcoords, weights)
            theirs = int(ids[c]) if c >= 0 else 0
            ours = int(row["element"])
            if theirs == 0 and ours > 0 and maps_back(grid, cell_of[ours], x, row):
                confirmed += 1
                theirs = ours
            agree += theirs == ours
            total += 1
    print("locate: VTK names the same element for %d of %d points (%.3f %%; %d of them where its locator finds no cell "
          "but the named cell maps the point's (u,v,w) onto it)" % (agree, total, 100.0 * agree / max(total, 1), confirmed))
    ok &= total > 0 and agree >= a.agree * total
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
