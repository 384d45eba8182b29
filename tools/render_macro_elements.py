#!/usr/bin/python3
"""Picture of the macro-element stage's output: both surfaces coloured by macro element (the label files' own
colours, the non-neocortex grey), the layout's sides drawn in black and its irregular corners as red points.
Lateral and medial views of the white and the pial surface in one PNG, rendered by VTK off screen (run under
xvfb-run where there is no display).  The drawing helpers are tools/render_anatomy.py's.

usage: xvfb-run -a tools/render_macro_elements.py MACRO_DIR OUT.png [--size W H] [--title TEXT]
"""
import argparse
import json
import os
import sys

import vtk

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from render_anatomy import lines_actor, surface_polydata  # noqa: E402


def points_actor(points, colour, radius):
    pts = vtk.vtkPoints()
    for p in points:
        pts.InsertNextPoint(*p)
    poly = vtk.vtkPolyData()
    poly.SetPoints(pts)
    sphere = vtk.vtkSphereSource()
    sphere.SetRadius(radius)
    glyph = vtk.vtkGlyph3D()
    glyph.SetInputData(poly)
    glyph.SetSourceConnection(sphere.GetOutputPort())
    mapper = vtk.vtkPolyDataMapper()
    mapper.SetInputConnection(glyph.GetOutputPort())
    actor = vtk.vtkActor()
    actor.SetMapper(mapper)
    actor.GetProperty().SetColor(*colour)
    return actor


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("macro")
    ap.add_argument("out")
    ap.add_argument("--size", type=int, nargs=2, default=[1600, 1000])
    ap.add_argument("--title", default="")
    args = ap.parse_args()
    doc = json.load(open(os.path.join(args.macro, "macro_elements.json")))
    layout = doc["layout"]
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetSize(*args.size)
    right = doc.get("hemisphere", "right") == "right"
    corners = {"white": [c["white"] for c in layout["irregular"]]}
    # The pial corner of an irregular white corner: that corner's entry in an element that has it.
    pial_of = {}
    for m in doc["macro_elements"]:
        for w, p in zip(m["corners"]["white"], m["corners"]["pial"]):
            pial_of[tuple(w)] = p
    corners["pial"] = [pial_of[tuple(c)] for c in corners["white"] if tuple(c) in pial_of]
    for i, (name, side) in enumerate([("white", 1), ("white", -1), ("pial", 1), ("pial", -1)]):
        poly, _ = surface_polydata(os.path.join(args.macro, name + ".surf.gii"),
                                   os.path.join(args.macro, name + ".macro_elements.label.gii"))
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
        r.AddActor(lines_actor([s[name] for s in layout["sides"]], (0, 0, 0), 2))
        r.AddActor(points_actor(corners[name], (0.9, 0, 0), 0.8))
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
        text.SetInput("%s, %s%s" % (name, "lateral" if side > 0 else "medial",
                                    (" - " + args.title) if args.title and i == 0 else ""))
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
