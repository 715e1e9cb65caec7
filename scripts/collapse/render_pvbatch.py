# SPDX-License-Identifier: GPL-2.0-or-later
"""The drawing half of scripts/render, run by ParaView's pvbatch:

    xvfb-run -a pvbatch scripts/collapse/render_pvbatch.py JOB.json

JOB.json (written by collapse/render.py) holds the panel size and a list of
tasks; each task is one image: an .npz file with the particles (position
N x 3 and radius N in mm, value N: the colour quantity), the camera, the
colour range and the annotations. Every task is drawn in one render view
whose camera is set from the task, never reset, so panels of one case share
exactly one camera:

- the particles as ParaView's "Point Gaussian" representation with the
  "Sphere" shader: a lit sphere per particle whose radius is the particle's
  own (the radius array, scale 1: no transfer function);
- coloured by `value` on a fixed range (DEM displacement: Viridis; SPH
  plastic strain: Plasma; values outside are drawn at the ends, NaN grey);
- a ruler (ParaView's Ruler source) on the base in front of the column,
  labelled with its length in mm, and a grey ring of radius r_i on the
  base: where the column stood; a colour bar with the quantity's name; a
  title (solver, case, moment, time) in the upper left.

Reads nothing but the job and its .npz files (numpy only, no h5py), prints
one progress line "render: ..." at most every 5 s and at the end.
"""

import json
import os
import sys
import time

import numpy as np
from paraview import simple as pv
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

# pvbatch's Python has the project's scripts/ not on its path: the one
# dependency-free module it shares with the package
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from collapse.clock import hms  # noqa: E402

BAR_PX = 125    # the colour bar's distance from the right edge, pixels
COLORMAPS = {"displacement": "Viridis (matplotlib)", "plastic_strain": "Plasma (matplotlib)"}


def polydata(npz):
    """A vtkPolyData of vertices with point arrays radius and value."""
    d = np.load(npz)
    pos = np.ascontiguousarray(d["position"], dtype=np.float64)
    n = len(pos)
    pd = vtkPolyData()
    pts = vtkPoints()
    pts.SetData(numpy_support.numpy_to_vtk(pos, deep=1))
    pd.SetPoints(pts)
    verts = vtkCellArray()
    conn = np.arange(n, dtype=np.int64)
    offs = np.arange(n + 1, dtype=np.int64)
    verts.SetData(numpy_support.numpy_to_vtkIdTypeArray(offs, deep=1),
                  numpy_support.numpy_to_vtkIdTypeArray(conn, deep=1))
    pd.SetVerts(verts)
    for name in ("radius", "value"):
        a = numpy_support.numpy_to_vtk(np.ascontiguousarray(d[name], dtype=np.float64), deep=1)
        a.SetName(name)
        pd.GetPointData().AddArray(a)
    return pd, n


def main(job_path):
    with open(job_path) as f:
        job = json.load(f)
    w, h = int(job["width"]), int(job["height"])
    view = pv.CreateRenderView()
    view.ViewSize = [w, h]
    view.OrientationAxesVisibility = 0
    if hasattr(view, "UseColorPaletteForBackground"):
        view.UseColorPaletteForBackground = 0
    view.Background = [1.0, 1.0, 1.0]
    view.UseFXAA = 1
    luts = {}
    for q, preset in COLORMAPS.items():
        lut = pv.GetColorTransferFunction(q)
        lut.ApplyPreset(preset, True)
        lut.NanColor = [0.6, 0.6, 0.6]
        lut.AutomaticRescaleRangeMode = "Never"
        luts[q] = lut
    # paraview.simple resets the camera on its first Render: done here, before any camera is set
    pv.Render(view)
    tasks = job["tasks"]
    t0, last = time.time(), 0.0
    for k, task in enumerate(tasks):
        pd, n = polydata(task["data"])
        src = pv.TrivialProducer()
        src.GetClientSideObject().SetOutput(pd)
        src.UpdatePipeline()
        rep = pv.Show(src, view)
        rep.SetRepresentationType("Point Gaussian")
        rep.ShaderPreset = "Sphere"
        rep.GaussianRadius = 1.0              # x the radius array: each sphere its own radius (mm)
        rep.ScaleByArray = 1
        rep.SetScaleArray = ["POINTS", "radius"]
        rep.UseScaleFunction = 0
        q = task["quantity"]
        lut = luts[q]
        lo, hi = task["range"]
        lut.RescaleTransferFunction(float(lo), float(hi))
        pv.ColorBy(rep, ("POINTS", "value"))
        rep.LookupTable = lut
        extras = []
        if not task["bare"]:
            bar = pv.GetScalarBar(lut, view)
            bar.Title = task["quantity_title"]
            bar.ComponentTitle = ""
            bar.Visibility = 1
            bar.WindowLocation = "Any Location"
            bar.Orientation = "Vertical"
            # BAR_PX from the right edge, the title above the bar (the camera leaves the room)
            bar.Position = [1 - BAR_PX / w, 0.1]
            bar.ScalarBarLength = 0.7
            bar.ScalarBarThickness = 14
            bar.HorizontalTitle = 1
            bar.TitleColor = bar.LabelColor = [0.0, 0.0, 0.0]
            bar.TitleFontSize, bar.LabelFontSize = 13, 12
            bar.RangeLabelFormat = "%-#.3g"
            rep.SetScalarBarVisibility(view, True)
            if task["ruler"]:
                r = task["ruler"]
                ruler = pv.Ruler(Point1=r["p1"], Point2=r["p2"])
                rr = pv.Show(ruler, view)
                rr.Color = rr.AxisColor = [0.0, 0.0, 0.0]
                rr.LabelFormat = "%g mm"
                rr.Graduation = float(r["length_mm"]) / 5
                rr.RulerMode = 1
                rr.AxisLineWidth = 2.0
                rr.FontSize = 14
                extras.append(ruler)
                # the initial column's footprint: a grey ring of radius r_i on the base
                ring = pv.Disk(InnerRadius=0.97 * r["r_i"], OuterRadius=r["r_i"],
                               CircumferentialResolution=128, RadialResolution=1)
                rg = pv.Show(ring, view)
                rg.AmbientColor = rg.DiffuseColor = [0.55, 0.55, 0.55]
                rg.ColorArrayName = ["POINTS", ""]
                extras.append(ring)
            if task["title"]:
                text = pv.Text(Text=task["title"])
                tr = pv.Show(text, view)
                tr.WindowLocation = "Upper Left Corner"
                tr.Color = [0.0, 0.0, 0.0]
                tr.FontSize = 14
                extras.append(text)
        cam = task["camera"]
        view.CameraPosition = cam["position"]
        view.CameraFocalPoint = cam["focal"]
        view.CameraViewUp = cam["up"]
        view.CameraViewAngle = cam["angle"]
        view.CameraParallelProjection = cam["parallel"]
        view.CameraParallelScale = cam["scale"]
        pv.Render(view)
        pv.SaveScreenshot(task["png"], view, ImageResolution=[w, h], TransparentBackground=0)
        if not task["bare"]:
            rep.SetScalarBarVisibility(view, False)
        for s in extras:
            pv.Hide(s, view)
            pv.Delete(s)
        pv.Hide(src, view)
        pv.Delete(src)
        now = time.time()
        if now - last >= 5 or k + 1 == len(tasks):
            el = now - t0
            left = el / (k + 1) * (len(tasks) - k - 1)
            print(f"render: [{k + 1}/{len(tasks)}] {n} particles, {hms(el)} in, about {hms(left)} left",
                  flush=True)
            last = now


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print("usage: xvfb-run -a pvbatch render_pvbatch.py JOB.json", file=sys.stderr)
        sys.exit(2)
    main(sys.argv[1])
