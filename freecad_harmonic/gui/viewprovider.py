"""View provider of the Harmonic Drive: icon, colours per body, double-click and
context menu open the task panel."""
import os

import FreeCADGui as Gui
from PySide import QtGui

from ..cad.persistence import Stateless
from .commands import ICONS

COLORS = {"drive": (0.55, 0.60, 0.68), "FlexsplineBody": (0.85, 0.55, 0.20),
          "WaveGeneratorBody": (0.35, 0.55, 0.35)}
#: the display's angular deflection (deg) for the drive and its bodies. FreeCAD's
#: default, 28.65, makes OCC's display mesh of the toothed solids take seconds at every
#: edit: the default drive's omega* edit in the GUI took 4.6 to 12.8 s at 28.65 deg,
#: 1.6 to 1.7 s at 45 (2.1 s with the drive hidden), FreeCAD 0.20 under Xvfb,
#: 2026-12-24. The chord deviation (the Deviation property) still bounds the mesh, and
#: the teeth look the same (docs/BENCHMARKS.md).
DISPLAY_ANGLE = 45.0
#: FreeCAD's own default: a value still at it is raised to DISPLAY_ANGLE, one the user
#: chose is kept
FREECAD_ANGLE = 28.65


def coarse_angle(vobj):
    """Raise a view object's angular deflection from FreeCAD's default to DISPLAY_ANGLE."""
    if hasattr(vobj, "AngularDeflection") and abs(float(vobj.AngularDeflection) - FREECAD_ANGLE) < 0.01:
        vobj.AngularDeflection = DISPLAY_ANGLE


def matte(vobj):
    """Take the specular highlight off a view object's materials. FreeCAD 1.0's default
    material washes a face seen square-on under the headlight out to white (the drive's
    front face, the tooth loads' colours: measured, 0 of 1.08 million pixels in the
    drive's colour in a top view); 0.20 has no ShapeAppearance and keeps the colour."""
    if not hasattr(vobj, "ShapeAppearance"):
        return
    materials = []
    for material in vobj.ShapeAppearance:
        material.SpecularColor = (0.0, 0.0, 0.0, 0.0)
        materials.append(material)
    vobj.ShapeAppearance = materials


class ViewProviderHarmonicDrive(Stateless):
    """Never rename: files store this class path."""

    def __init__(self, vobj):
        vobj.Proxy = self
        vobj.ShapeColor = COLORS["drive"]
        coarse_angle(vobj)
        matte(vobj)

    def attach(self, vobj):
        self.Object = vobj.Object
        coarse_angle(vobj)  # files saved before DISPLAY_ANGLE too

    def getIcon(self):
        obj = getattr(self, "Object", None)
        failed = obj is not None and str(getattr(obj, "Status", "")).startswith("error")
        return os.path.join(ICONS, "HarmonicDriveError.svg" if failed else "HarmonicDrive.svg")

    def updateData(self, obj, prop):
        if prop == "Status" and obj.ViewObject is not None and hasattr(obj.ViewObject, "signalChangeIcon"):
            obj.ViewObject.signalChangeIcon()  # the error icon on or off
        if prop in ("FlexsplineBody", "WaveGeneratorBody"):
            child = obj.Document.getObject(getattr(obj, prop) or "")
            if child is not None and child.ViewObject is not None:
                child.ViewObject.ShapeColor = COLORS[prop]
                coarse_angle(child.ViewObject)
                matte(child.ViewObject)

    def onChanged(self, vobj, prop):
        pass

    def doubleClicked(self, vobj):
        Gui.ActiveDocument.setEdit(vobj.Object.Name, 0)
        return True

    def setupContextMenu(self, vobj, menu):
        action = menu.addAction(QtGui.QIcon(self.getIcon()), "Edit harmonic drive")
        action.triggered.connect(lambda: Gui.ActiveDocument.setEdit(vobj.Object.Name, 0))

    def setEdit(self, vobj, mode=0):
        if mode != 0:
            return False
        from .taskpanel import open_panel
        self.panel = open_panel(vobj.Object)
        return True

    def unsetEdit(self, vobj, mode=0):
        Gui.Control.closeDialog()
        return True



def attach_view_provider(obj):
    """Give a new drive its view provider (a hook of freecad_harmonic.cad.hooks.NEW_DRIVE,
    registered by InitGui.py when the GUI starts)."""
    if getattr(obj, "ViewObject", None) is not None:
        ViewProviderHarmonicDrive(obj.ViewObject)
