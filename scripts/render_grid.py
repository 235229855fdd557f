"""Renders a freeflight grid (OUTPUT/grid.xmf) with ParaView to PNG: the wall surfaces (k = 1) of
every block but the first (the background): the flier's body and wings.

  build/bin/freeflight grid cases/drosophila/tethered.yaml --output output/grid
  xvfb-run -a pvbatch scripts/render_grid.py output/grid/grid.xmf output/grid/grid.png

ParaView comes from Debian (apt-get install paraview python3-paraview xvfb); it is not needed to build
or test freeflight.
"""
import sys

from paraview.simple import (CreateView, ExtractBlock, ExtractSubset, Render, SaveScreenshot, Show,
                             XDMFReader)


if len(sys.argv) != 3:
    sys.exit(__doc__)
reader = XDMFReader(FileNames=[sys.argv[1]])
reader.UpdatePipeline()
info = reader.GetDataInformation()
print(f"read {sys.argv[1]}: {info.GetNumberOfPoints()} points, {info.GetNumberOfCells()} cells")

view = CreateView("RenderView")
view.ViewSize = [1000, 800]
view.Background = [1, 1, 1]
try:
    view.UseColorPaletteForBackground = 0  # ParaView 5.11: honour Background
except AttributeError:
    pass
view.OrientationAxesVisibility = 1

# Block names from the XDMF file (ParaView 5.10+ selects blocks by /Root/NAME).
import xml.etree.ElementTree as ET  # noqa: E402

grids = [g.get("Name") for g in ET.parse(sys.argv[1]).getroot().iter("Grid") if g.get("GridType") == "Uniform"]
background, parts = grids[0], grids[1:]
for name in parts:
    one = ExtractBlock(Input=reader)
    one.Selectors = [f"/Root/{name}"]
    wall = ExtractSubset(Input=one)
    wall.VOI = [0, 100000, 0, 100000, 0, 0]
    d = Show(wall, view)
    d.Representation = "Surface With Edges"
    d.ColorArrayName = [None, ""]
    d.DiffuseColor = [0.85, 0.55, 0.2]
    d.EdgeColor = [0.3, 0.2, 0.1]

view.CameraPosition = [5.0, 9.0, 4.0]
view.CameraFocalPoint = [0.0, 0.0, 0.0]
view.CameraViewUp = [0, 0, 1]
view.ResetCamera()
Render(view)
SaveScreenshot(sys.argv[2], view, ImageResolution=[1000, 800])
print("saved", sys.argv[2])
