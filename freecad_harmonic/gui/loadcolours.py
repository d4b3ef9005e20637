"""Colour the flexspline's teeth by their load (the ToothLoads object of
:mod:`freecad_harmonic.cad.loadview`): grey for a tooth that carries nothing, then
from blue (least) to red (the largest force) on matplotlib's coolwarm map."""
import FreeCAD as App

from .viewprovider import matte

#: a tooth without load
IDLE = (0.75, 0.75, 0.75)


def colours(forces):
    """One (r, g, b) per tooth."""
    from matplotlib import colormaps

    cmap = colormaps["coolwarm"]
    top = max(forces) if forces else 0.0
    return [IDLE if f <= 0 or top <= 0 else tuple(float(c) for c in cmap(0.15 + 0.85 * f / top)[:3])
            for f in forces]


def show(drive):
    """Make or update the drive's ToothLoads object and colour its faces."""
    from ..cad import loadview

    obj = loadview.make(drive)
    vo = obj.ViewObject
    if vo is not None:
        vo.DiffuseColor = colours(list(obj.ToothForces))
        matte(vo)
        if "Shaded" in vo.listDisplayModes():
            vo.DisplayMode = "Shaded"  # the faces' colours without the teeth's black outlines
    top = max(obj.ToothForces) if obj.ToothForces else 0.0
    App.Console.PrintMessage(f"Tooth loads at {obj.LoadTorque:g} N m: {sum(f > 0 for f in obj.ToothForces)} "
                             f"pairs carry load, the largest {top:.4g} N (red)\n")
    return obj
