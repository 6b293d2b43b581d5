"""A libtofu recording in ParaView: the tets coloured by their cut edges, saved
as a picture (docs/scene-format.md, "Recordings in ParaView, VTK and meshio").

    pvbatch  color_by_cut_edges.py tofu-out/recording.h5.xmf cut_edges.png
    pvpython color_by_cut_edges.py tofu-out/recording.h5.xmf cut_edges.png --time 0

Written for ParaView 5.11 (Debian 12's `paraview` package; paraview.simple as
in 5.10 to 5.13). Without ParaView it runs under a plain VTK Python (the
project venv's `vtk`, `make python`): paraview_shim.py, beside this file, does
the same few paraview.simple calls with VTK's vtkXdmfReader, off screen.

--time T picks the step at or before T seconds (default: the last step).
"""
import argparse

try:
    from paraview.simple import (ColorBy, GetActiveViewOrCreate, GetColorTransferFunction, SaveScreenshot, Show,
                                 XDMFReader)
except ImportError:  # not pvpython / pvbatch
    from paraview_shim import (ColorBy, GetActiveViewOrCreate, GetColorTransferFunction, SaveScreenshot, Show,
                               XDMFReader)

parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
parser.add_argument("xmf", help="the recording's XDMF sidecar (<recording>.h5.xmf)")
parser.add_argument("png", nargs="?", default="cut_edges.png", help="the picture to write")
parser.add_argument("--time", type=float, default=None, help="simulated time in s (default: the last step)")
args = parser.parse_args()

# ParaView's "XDMF Reader": two blocks, `tofu` (the tets) and `tool` (its axis).
reader = XDMFReader(FileNames=[args.xmf])
reader.UpdatePipelineInformation()
steps = list(reader.TimestepValues)
time = steps[-1] if args.time is None else max([t for t in steps if t <= args.time + 1e-9] or steps[:1])

view = GetActiveViewOrCreate("RenderView")
view.ViewSize = [800, 600]
view.ViewTime = time
view.Background = [1.0, 1.0, 1.0]
display = Show(reader, view)
# Per tet, how many of its 6 edges are cut (0: intact .. 6).
ColorBy(display, ("CELLS", "cut_edges"))
lut = GetColorTransferFunction("cut_edges")
lut.ApplyPreset("Cool to Warm", True)
lut.RescaleTransferFunction(0.0, 6.0)
display.SetScalarBarVisibility(view, True)
# From above and to the side, onto the hole the stick makes in the top.
view.CameraFocalPoint = [0.0, 0.02, 0.0]
view.CameraPosition = [0.06, 0.09, 0.08]
view.CameraViewUp = [0.0, 1.0, 0.0]
SaveScreenshot(args.png, view, ImageResolution=[800, 600])
print("wrote %s: t = %g s, tets coloured by cut_edges" % (args.png, time))
