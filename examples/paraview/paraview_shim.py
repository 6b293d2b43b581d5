"""The few paraview.simple calls of color_by_cut_edges.py, done with plain VTK
(pip's `vtk`, 9.x), off screen: for a machine without ParaView.

Only what that script uses: XDMFReader (VTK's vtkXdmfReader, the reader
behind ParaView's "XDMF Reader"), a render view with its camera, Show,
ColorBy on cell data, a colour map with the "Cool to Warm" preset, a scalar
bar, and SaveScreenshot to PNG. Blocks without the coloured array (the
tool) are drawn as dark grey lines, as ParaView draws them in a solid colour.
"""
import os

# Off screen through VTK's bundled OSMesa: no display, no X server warning.
os.environ.setdefault("VTK_DEFAULT_OPENGL_WINDOW", "vtkOSOpenGLRenderWindow")

import vtkmodules.vtkRenderingOpenGL2  # noqa: F401,E402  (the OpenGL back end)
import vtkmodules.vtkRenderingFreeType  # noqa: F401,E402  (text of the scalar bar)
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline  # noqa: E402
from vtkmodules.vtkFiltersGeometry import vtkDataSetSurfaceFilter  # noqa: E402
from vtkmodules.vtkIOImage import vtkPNGWriter  # noqa: E402
from vtkmodules.vtkIOXdmf2 import vtkXdmfReader  # noqa: E402
from vtkmodules.vtkRenderingAnnotation import vtkScalarBarActor  # noqa: E402
from vtkmodules.vtkRenderingCore import (vtkActor, vtkColorTransferFunction, vtkDataSetMapper,  # noqa: E402
                                         vtkRenderer, vtkRenderWindow, vtkWindowToImageFilter)

# ParaView's "Cool to Warm" (Moreland's diverging map), its three points.
PRESETS = {"Cool to Warm": [(0.0, (0.23137, 0.298039, 0.752941)), (0.5, (0.865003, 0.865003, 0.865003)),
                            (1.0, (0.705882, 0.0156863, 0.14902))]}


class XDMFReader:
    def __init__(self, FileNames):
        self.reader = vtkXdmfReader()
        self.reader.SetFileName(FileNames[0])

    def UpdatePipelineInformation(self):
        self.reader.UpdateInformation()

    @property
    def TimestepValues(self):
        info = self.reader.GetOutputInformation(0)
        return list(info.Get(vtkStreamingDemandDrivenPipeline.TIME_STEPS()) or [])


class ColorTransferFunction:
    def __init__(self):
        self.points = PRESETS["Cool to Warm"]
        self.range = (0.0, 1.0)

    def ApplyPreset(self, name, rescale=True):
        self.points = PRESETS[name]

    def RescaleTransferFunction(self, low, high):
        self.range = (low, high)

    def vtk(self):
        f = vtkColorTransferFunction()
        f.SetColorSpaceToDiverging()
        low, high = self.range
        for x, rgb in self.points:
            f.AddRGBPoint(low + x * (high - low), *rgb)
        return f


_luts = {}


def GetColorTransferFunction(name):
    return _luts.setdefault(name, ColorTransferFunction())


class Display:
    def __init__(self, source):
        self.source = source
        self.array = None
        self.scalar_bar = False

    def SetScalarBarVisibility(self, view, visible):
        self.scalar_bar = bool(visible)


class RenderView:
    def __init__(self):
        self.ViewSize = [800, 600]
        self.ViewTime = 0.0
        self.Background = [0.32, 0.34, 0.43]
        self.CameraPosition = None
        self.CameraFocalPoint = None
        self.CameraViewUp = [0.0, 1.0, 0.0]
        self.displays = []

    def render(self, size):
        renderer = vtkRenderer()
        renderer.SetBackground(*self.Background)
        for d in self.displays:
            d.source.reader.UpdateTimeStep(self.ViewTime)
            out = d.source.reader.GetOutputDataObject(0)
            blocks = [out.GetBlock(b) for b in range(out.GetNumberOfBlocks())] if out.IsA("vtkMultiBlockDataSet") \
                else [out]
            for block in blocks:
                surface = vtkDataSetSurfaceFilter()
                surface.SetInputData(block)
                mapper = vtkDataSetMapper()
                mapper.SetInputConnection(surface.GetOutputPort())
                actor = vtkActor()
                actor.SetMapper(mapper)
                association, name = d.array or ("POINTS", None)
                data = block.GetCellData() if association == "CELLS" else block.GetPointData()
                if name and data.GetArray(name) is not None:
                    lut = GetColorTransferFunction(name)
                    mapper.SetLookupTable(lut.vtk())
                    mapper.SetScalarRange(*lut.range)
                    mapper.SetScalarModeToUseCellFieldData() if association == "CELLS" else \
                        mapper.SetScalarModeToUsePointFieldData()
                    mapper.SelectColorArray(name)
                    mapper.SetColorModeToMapScalars()  # unsigned char values are not colours here
                    mapper.ScalarVisibilityOn()
                    if d.scalar_bar:
                        bar = vtkScalarBarActor()
                        bar.SetLookupTable(mapper.GetLookupTable())
                        bar.SetTitle(name)
                        bar.SetNumberOfLabels(7)
                        bar.GetTitleTextProperty().SetColor(0, 0, 0)
                        bar.GetLabelTextProperty().SetColor(0, 0, 0)
                        bar.SetPosition(0.88, 0.1)
                        bar.SetWidth(0.1)
                        bar.SetHeight(0.8)
                        renderer.AddViewProp(bar)
                else:
                    mapper.ScalarVisibilityOff()
                    actor.GetProperty().SetColor(0.25, 0.25, 0.25)
                    actor.GetProperty().SetLineWidth(4)
                renderer.AddActor(actor)
        camera = renderer.GetActiveCamera()
        if self.CameraFocalPoint is not None:
            camera.SetFocalPoint(*self.CameraFocalPoint)
        if self.CameraPosition is not None:
            camera.SetPosition(*self.CameraPosition)
        camera.SetViewUp(*self.CameraViewUp)
        if self.CameraPosition is None:
            renderer.ResetCamera()
        renderer.ResetCameraClippingRange()
        window = vtkRenderWindow()
        window.SetOffScreenRendering(1)
        window.SetSize(*size)
        window.AddRenderer(renderer)
        window.Render()
        grab = vtkWindowToImageFilter()
        grab.SetInput(window)
        grab.Update()
        return grab


_view = None


def GetActiveViewOrCreate(kind="RenderView"):
    global _view
    if _view is None:
        _view = RenderView()
    return _view


def Show(source, view):
    d = Display(source)
    view.displays.append(d)
    return d


def ColorBy(display, value):
    display.array = value


def SaveScreenshot(path, view, ImageResolution=None):
    grab = view.render(ImageResolution or view.ViewSize)
    writer = vtkPNGWriter()
    writer.SetFileName(str(path))
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()


__all__ = ["XDMFReader", "GetActiveViewOrCreate", "Show", "ColorBy", "GetColorTransferFunction", "SaveScreenshot"]
