"""Workbench commands. Each runs through Gui.doCommand, so it is recorded as a macro
line and users see the scripting API; IsActive is true only when the command can work."""
import os

import FreeCAD as App
import FreeCADGui as Gui

ICONS = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))),
                     "resources", "icons")
GUI = "freecad_harmonic.gui"


def selected_drive():
    """The selected Harmonic Drive, or the only one in the document, or None."""
    doc = App.ActiveDocument
    if doc is None:
        return None
    for obj in Gui.Selection.getSelection():
        if "ZCircular" in obj.PropertiesList and getattr(obj, "Proxy", None) is not None:
            return obj
    drives = [o for o in doc.Objects if "ZCircular" in o.PropertiesList and getattr(o, "Proxy", None)]
    return drives[0] if len(drives) == 1 else None


def _drive_line():
    obj = selected_drive()
    return f"drive = App.ActiveDocument.getObject({obj.Name!r})"


class _Command:
    icon = "HarmonicDrive.svg"
    menu = tip = ""

    def GetResources(self):
        return {"Pixmap": os.path.join(ICONS, self.icon), "MenuText": self.menu, "ToolTip": self.tip}

    def IsActive(self):
        return selected_drive() is not None

    @staticmethod
    def run_on_drive(module, alias, statement):
        """Macro lines: the selected drive, ``import freecad_harmonic.gui.<module> as
        <alias>``, then ``statement``."""
        Gui.doCommand(_drive_line())
        Gui.doCommand(f"import {GUI}.{module} as {alias}")
        Gui.doCommand(statement)

    @classmethod
    def run_dialog(cls, statement):
        """:meth:`run_on_drive` with the dialogs module as hd_dialogs."""
        cls.run_on_drive("dialogs", "hd_dialogs", statement)


class _ModuleCommand(_Command):
    """A command that runs ``statement`` on the selected drive after importing the GUI
    module ``module`` as ``alias`` (every line recorded as a macro)."""
    module, alias, statement = "dialogs", "hd_dialogs", ""

    def Activated(self):
        self.run_on_drive(self.module, self.alias, self.statement)


class _DialogCommand(_ModuleCommand):
    """A command that opens a window of :mod:`.dialogs` on the selected drive:
    ``statement`` is the macro line that makes and shows it."""


class CreateHarmonicDrive(_Command):
    menu = "Harmonic drive"
    tip = "Create a parametric harmonic drive: m = 0.2 mm, Z_F = 200, Z_R = 202, omega* = 1, double-arc tooth"

    def IsActive(self):
        return App.ActiveDocument is not None

    def Activated(self):
        App.ActiveDocument.openTransaction("Create harmonic drive")
        Gui.doCommand("import freecad_harmonic")
        Gui.doCommand("drive = freecad_harmonic.make_harmonic_drive(App.ActiveDocument)")
        view = Gui.ActiveDocument.ActiveView if Gui.ActiveDocument else None
        body = view.getActiveObject("pdbody") if view and hasattr(view, "getActiveObject") else None
        part = view.getActiveObject("part") if view and hasattr(view, "getActiveObject") else None
        if body is not None:  # a Body takes PartDesign features only: the drive goes beside it
            part = body.getParentGeoFeatureGroup()
            where = f"in Part {part.Label!r}" if part is not None else "at the document's top level"
            App.Console.PrintWarning(f"Harmonic drive: a PartDesign Body holds only PartDesign features, so the "
                                     f"drive is placed beside Body {body.Label!r}, {where}\n")
        if part is not None:
            Gui.doCommand(f"App.ActiveDocument.getObject({part.Name!r}).addObject(drive)")
            Gui.doCommand("freecad_harmonic.cad.children.adopt_all(drive)")
        App.ActiveDocument.commitTransaction()
        Gui.doCommand("App.ActiveDocument.recompute()")
        Gui.doCommand("Gui.SendMsgToActiveView('ViewFit')")  # the new drive in view


class EditHarmonicDrive(_Command):
    icon = "HarmonicDriveEdit.svg"
    menu = "Edit harmonic drive"
    tip = "Edit the selected harmonic drive in a task panel with a live envelope preview"

    def Activated(self):
        Gui.doCommand(_drive_line())
        Gui.doCommand("Gui.ActiveDocument.setEdit(drive.Name, 0)")


class EnvelopePlot(_DialogCommand):
    icon = "HarmonicDriveEnvelope.svg"
    menu = "Envelope plot"
    tip = "The family of tooth positions, the envelope, the contact points and the fit deviation"
    statement = "hd_window = hd_dialogs.EnvelopeWindow(drive); hd_window.show()"


class OmegaStudy(_DialogCommand):
    icon = "HarmonicDriveStudy.svg"
    menu = "Design study"
    tip = "Compare the design at several values of a parameter (omega* by default), with verdicts"
    statement = "hd_study = hd_dialogs.OmegaStudyDialog(drive); hd_study.show(); hd_study.run()"


class OptimizeTooth(_DialogCommand):
    icon = "HarmonicDriveStudy.svg"
    menu = "Optimise the tooth"
    tip = "Find the tooth parameters that best meet a goal (most tooth pairs in contact, ...) under constraints"
    statement = "hd_optimize = hd_dialogs.OptimizeDialog(drive); hd_optimize.show()"


class AnimateMeshing(_DialogCommand):
    icon = "HarmonicDriveAnimate.svg"
    menu = "Animate meshing"
    tip = "Turn the wave generator: the deformed flexspline meshes with the fixed circular spline"
    statement = "hd_animation = hd_dialogs.MeshingAnimation(drive); hd_animation.show()"

    def IsActive(self):
        return selected_drive() is not None and Gui.ActiveDocument is not None


class FlexsplineStress(_ModuleCommand):
    icon = "HarmonicDriveStress.svg"
    menu = "Flexspline stress"
    tip = ("FEM stress of the flexspline ring under the wave generator (Gmsh, CalculiX): largest von Mises "
           "stress, where, the fatigue safety factor, and FreeCAD's result pipeline")
    module, alias, statement = "stress", "hd_stress", "hd_stress_figures = hd_stress.run(drive)"


class ToothLoads(_ModuleCommand):
    icon = "HarmonicDriveStress.svg"
    menu = "Tooth loads"
    tip = ("Colour the flexspline's teeth by the force each pair carries at the drive's LoadTorque "
           "(Load group of its properties): grey idle, blue to red the largest")
    module, alias, statement = "loadcolours", "hd_loads", "hd_tooth_loads = hd_loads.show(drive)"


class MakeAssembly(_Command):
    icon = "HarmonicDriveAssembly.svg"
    menu = "Assembly"
    tip = ("Make the drive an assembly: circular spline grounded, wave generator and flexspline on revolute "
           "joints, the flexspline turning -(Z_R - Z_F)/Z_F x the wave generator (FreeCAD 1.0; an App::Part "
           "on 0.20). Turn the wave generator to run it")

    def Activated(self):
        App.ActiveDocument.openTransaction("Harmonic drive assembly")
        Gui.doCommand(_drive_line())
        Gui.doCommand("import freecad_harmonic.cad.assembly as hd_assembly")
        Gui.doCommand("hd_asm = hd_assembly.make_assembly(drive)")
        App.ActiveDocument.commitTransaction()


def close_page_windows(drive):
    """Close the windows of the drive's drawing pages (they are about to be made anew)."""
    from PySide import QtGui
    labels = {p.Label for p in drive.Document.findObjects("TechDraw::DrawPage")
              if getattr(p, "HarmonicDrive", None) == drive.Name}
    area = Gui.getMainWindow().findChild(QtGui.QMdiArea)
    for window in area.subWindowList() if area is not None and labels else []:
        title = window.windowTitle()
        if any(title == label or title.startswith(label + " ") or title.startswith(label + ":") for label in labels):
            window.close()
    QtGui.QApplication.processEvents()


class MakeDrawings(_Command):
    icon = "HarmonicDriveDrawing.svg"
    menu = "Drawings"
    tip = ("TechDraw pages of the circular spline and the flexspline as made: axial view, tooth profile, "
           "gear data table (module, tooth counts, tooth form, pins dimension, profile tolerance); "
           "made again when they exist")

    def Activated(self):
        from PySide import QtCore, QtGui
        close_page_windows(selected_drive())  # FreeCAD 1.0 crashes when an open page is deleted
        QtGui.QApplication.setOverrideCursor(QtCore.Qt.WaitCursor)
        try:
            App.ActiveDocument.openTransaction("Harmonic drive drawings")
            Gui.doCommand(_drive_line())
            Gui.doCommand("import freecad_harmonic.cad.drawings as hd_drawings")
            Gui.doCommand("hd_pages = hd_drawings.make_drawings(drive)")
            App.ActiveDocument.commitTransaction()
            Gui.doCommand("hd_pages[0].ViewObject.doubleClicked()")
            Gui.doCommand("Gui.SendMsgToActiveView('ViewFit')")
        finally:
            QtGui.QApplication.restoreOverrideCursor()


class ExportDrive(_Command):
    icon = "HarmonicDriveExport.svg"
    menu = "Export"
    tip = "Export the bore profile (DXF, SVG, CSV) or the circular spline (STEP, STL)"

    #: where the last export went, and its file type (FreeCAD's user parameters)
    PREFS = "User parameter:BaseApp/Preferences/Mod/HarmonicDrive"

    def Activated(self):
        from PySide import QtGui
        from ..cad import exports

        prefs = App.ParamGet(self.PREFS)
        chosen = prefs.GetString("ExportFilter", "") or exports.filters().split(";;")[0]
        doc_folder = os.path.dirname(App.ActiveDocument.FileName or "")
        folder = prefs.GetString("ExportFolder", "") or doc_folder or os.path.expanduser("~")
        path, selected = QtGui.QFileDialog.getSaveFileName(
            Gui.getMainWindow(), "Export harmonic drive", os.path.join(folder, exports.default_name(chosen)),
            exports.filters(), chosen)
        if not path:
            return
        path = exports.with_extension(path, selected)
        prefs.SetString("ExportFolder", os.path.dirname(path))
        prefs.SetString("ExportFilter", selected or chosen)
        self.run_dialog(f"hd_dialogs.export_to(drive, {path!r})")


COMMANDS = {
    "HarmonicDrive_Create": CreateHarmonicDrive,
    "HarmonicDrive_Edit": EditHarmonicDrive,
    "HarmonicDrive_EnvelopePlot": EnvelopePlot,
    "HarmonicDrive_OmegaStudy": OmegaStudy,
    "HarmonicDrive_Optimize": OptimizeTooth,
    "HarmonicDrive_Animate": AnimateMeshing,
    "HarmonicDrive_Stress": FlexsplineStress,
    "HarmonicDrive_ToothLoads": ToothLoads,
    "HarmonicDrive_Assembly": MakeAssembly,
    "HarmonicDrive_Drawings": MakeDrawings,
    "HarmonicDrive_Export": ExportDrive,
}
TOOLBAR = list(COMMANDS)


def register():
    for name, cls in COMMANDS.items():
        Gui.addCommand(name, cls())
