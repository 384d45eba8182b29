#!/usr/bin/python3
"""Picture of the anatomy stage's output: both surfaces coloured by gyrus (the label files' own colours, the
non-neocortex grey), with the lines of anatomy.json drawn on them: sulcal boundaries on a fundus in black, the
others (atlas borders kept) in white, lines of symmetry in yellow, ribs in magenta.  Lateral and medial views of the
white and the pial surface in one PNG, rendered by VTK off screen (run under xvfb-run where there is no display).

usage: xvfb-run -a tools/render_anatomy.py ANATOMY_DIR OUT.png [--size W H] [--title TEXT]
"""
import argparse
import json
import os

import nibabel
import numpy as np
import vtk
from vtk.util import numpy_support


def surface_polydata(gii, labels_gii):
    surf = nibabel.load(gii)
    points = surf.agg_data("NIFTI_INTENT_POINTSET").astype(np.float64)
    tris = surf.agg_data("NIFTI_INTENT_TRIANGLE").astype(np.int64)
    lab = nibabel.load(labels_gii)
    keys = np.asarray(lab.darrays[0].data).astype(np.int64)
    table = {k: v for k, v in lab.labeltable.get_labels_as_dict().items()}
    colours = {l.key: (l.red, l.green, l.blue) for l in lab.labeltable.labels}
    rgb = np.zeros((len(keys), 3), dtype=np.uint8)
    for k, c in colours.items():
        rgb[keys == k] = (np.array(c) * 255).astype(np.uint8)
    poly = vtk.vtkPolyData()
    pts = vtk.vtkPoints()
    pts.SetData(numpy_support.numpy_to_vtk(points, deep=True))
    poly.SetPoints(pts)
    cells = np.hstack([np.full((len(tris), 1), 3), tris]).ravel()
    ca = vtk.vtkCellArray()
    ca.SetCells(len(tris), numpy_support.numpy_to_vtkIdTypeArray(cells, deep=True))
    poly.SetPolys(ca)
    arr = numpy_support.numpy_to_vtk(rgb, deep=True)
    arr.SetName("rgb")
    poly.GetPointData().SetScalars(arr)
    normals = vtk.vtkPolyDataNormals()
    normals.SetInputData(poly)
    normals.SplittingOff()
    normals.Update()
    return normals.GetOutput(), table


def lines_actor(polylines, colour, width):
    pts, cells = vtk.vtkPoints(), vtk.vtkCellArray()
    for line in polylines:
        if len(line) < 2:
            continue
        ids = [pts.InsertNextPoint(*p) for p in line]
        cells.InsertNextCell(len(ids))
        for i in ids:
            cells.InsertCellPoint(i)
    poly = vtk.vtkPolyData()
    poly.SetPoints(pts)
    poly.SetLines(cells)
    mapper = vtk.vtkPolyDataMapper()
    mapper.SetInputData(poly)
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    actor.GetProperty().SetColor(*colour)
    actor.GetProperty().SetLineWidth(width)
    actor.GetProperty().SetRenderLinesAsTubes(True)
    return actor


def pieces(line):
    """A concatenated polyline split where consecutive points jump (the pieces of one border)."""
    if len(line) < 2:
        return [line]
    p = np.asarray(line)
    steps = np.linalg.norm(np.diff(p, axis=0), axis=1)
    cut = np.where(steps > 5 * max(np.median(steps), 1e-6))[0]
    out, start = [], 0
    for c in cut:
        out.append(line[start:c + 1])
        start = c + 1
    out.append(line[start:])
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("anatomy")
    ap.add_argument("out")
    ap.add_argument("--size", type=int, nargs=2, default=[1600, 1000])
    ap.add_argument("--title", default="")
    args = ap.parse_args()
    doc = json.load(open(os.path.join(args.anatomy, "anatomy.json")))
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(*args.size)
    views = [("white", 1), ("white", -1), ("pial", 1), ("pial", -1)]
    right = doc.get("hemisphere", "right") == "right"
    for i, (name, side) in enumerate(views):
        poly, _ = surface_polydata(os.path.join(args.anatomy, name + ".surf.gii"),
                                   os.path.join(args.anatomy, name + ".gyri.label.gii"))
        r = vtk.vtkRenderer()
        r.SetViewport((i % 2) * 0.5, 0.5 - (i // 2) * 0.5, (i % 2) * 0.5 + 0.5, 1.0 - (i // 2) * 0.5)
        r.SetBackground(1, 1, 1)
        mapper = vtk.vtkPolyDataMapper()
        mapper.SetInputData(poly)
        mapper.SetScalarModeToUsePointData()
        mapper.SetColorModeToDirectScalars()
        actor = vtk.vtkActor()
        actor.SetMapper(mapper)
        r.AddActor(actor)
        fundus = [p for b in doc["sulcal_boundaries"] if b["on_fundus"] for p in pieces(b[name])]
        other = [p for b in doc["sulcal_boundaries"] if not b["on_fundus"] for p in pieces(b[name])]
        symmetry = [g["line_of_symmetry"][name] for g in doc["gyri"]]
        ribs = [rib[name] for g in doc["gyri"] for rib in g["ribs"]]
        r.AddActor(lines_actor(fundus, (0, 0, 0), 3))
        r.AddActor(lines_actor(other, (1, 1, 1), 3))
        r.AddActor(lines_actor(symmetry, (1, 0.85, 0), 3))
        r.AddActor(lines_actor(ribs, (0.9, 0, 0.9), 4))
        b = poly.GetBounds()
        centre = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]
        lateral = 1 if right else -1
        cam = r.GetActiveCamera()
        cam.SetFocalPoint(*centre)
        cam.SetPosition(centre[0] + side * lateral * 500, centre[1], centre[2])
        cam.SetViewUp(0, 0, 1)
        r.ResetCamera()
        cam.Zoom(1.35)
        text = vtk.vtkTextActor()
        text.SetInput("%s, %s%s" % (name, "lateral" if side > 0 else "medial", (" - " + args.title) if args.title and i == 0 else ""))
        text.GetTextProperty().SetColor(0, 0, 0)
        text.GetTextProperty().SetFontSize(20)
        text.SetPosition(10, 10)
        r.AddActor2D(text)
        window.AddRenderer(r)
    window.Render()
    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.Update()
    writer = vtk.vtkPNGWriter()
    writer.SetFileName(args.out)
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()
    print(args.out)


if __name__ == "__main__":
    main()
