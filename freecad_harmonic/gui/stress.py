"""The "Flexspline stress" command's run in the GUI: :func:`freecad_harmonic.cad.fem.analyse`
under a progress dialog with Cancel, then CalculiX's result shown through FreeCAD's
result pipeline, coloured by the von Mises stress."""
import os
import tempfile

import FreeCAD as App
import FreeCADGui as Gui
from PySide import QtCore, QtGui

from ..cad import fem
from ..core import stress as core_stress
from ..core.errors import DesignError
from ..report import stress_plots, stress_vtu


def _workdir(doc):
    base = os.path.dirname(doc.FileName) if doc.FileName else tempfile.gettempdir()
    return os.path.join(base, f"{doc.Name}_flexspline_stress")


def _pipeline(doc, analysis, vtu):
    """A post-processing pipeline of the stressed surface read from ``vtu``
    (report.stress_vtu: the stresses in MPa, which FreeCAD's own pipeline of the result
    shows in Pa), coloured by the von Mises stress, in the analysis; the pipeline
    FreeCAD 1.0 makes of the result itself is kept, hidden. The view is the free end's
    face seen square-on: the tooth roots' stresses in their colours (an isometric view
    of the quarter ring shows mostly its unlit bore)."""
    import ObjectsFem  # noqa: F401  (registers FEM's Python types)

    for obj in analysis.Group:  # the meshes and 1.0's own pipeline would hide it
        if obj.isDerivedFrom("Fem::FemMeshObject") or obj.isDerivedFrom("Fem::FemPostPipeline"):
            if obj.ViewObject is not None:
                obj.ViewObject.Visibility = False
    pipe = doc.addObject("Fem::FemPostPipeline", "StressSurface")
    pipe.Label = "Flexspline stress (MPa)"
    analysis.addObject(pipe)
    pipe.read(vtu)
    pipe.recompute()
    doc.recompute()
    view = pipe.ViewObject
    if view is not None:
        view.DisplayMode = "Surface"
        QtGui.QApplication.processEvents()
        fields = view.getEnumerationsOfProperty("Field") or []
        if stress_vtu.FIELDS[0] in fields:
            view.Field = stress_vtu.FIELDS[0]
        view.Visibility = True
    return pipe


def _look_at_free_end(doc):
    """The document's 3D view square-on to the model's free end (+Z), fitted, at once
    (FreeCAD 1.0 animates a change of view: a picture taken next showed the old one)."""
    gui_doc = Gui.getDocument(doc.Name)
    view = gui_doc.ActiveView if gui_doc is not None else None
    if view is None or not hasattr(view, "viewTop"):
        return
    animated = view.isAnimationEnabled() if hasattr(view, "isAnimationEnabled") else False
    if animated:
        view.setAnimationEnabled(False)
    view.viewTop()
    view.fitAll()
    if animated:
        view.setAnimationEnabled(True)


def run(drive, mesh="default", workdir=None):
    """Run the analysis of the drive's toothed flexspline ring; returns the figures,
    or None when cancelled or refused (the reason is in the Report view and a message
    box). The drive is not changed; an earlier analysis is replaced only on success."""
    doc = drive.Document
    settings = core_stress.StressSettings(mesh=mesh)
    result = drive.Proxy.result(drive)
    curve = drive.Proxy.tooth_curve(result)
    workdir = workdir or _workdir(doc)
    earlier = [o for o in doc.Objects if o.Name.startswith(("FlexsplineStress", "StressModel"))]
    dialog = QtGui.QProgressDialog("Flexspline stress", "Cancel", 0, 100, Gui.getMainWindow())
    dialog.setWindowTitle("Flexspline stress")
    dialog.setWindowModality(QtCore.Qt.WindowModal)
    dialog.setMinimumDuration(0)
    dialog.setValue(0)

    def progress(fraction, stage):
        dialog.setValue(int(100 * fraction))
        dialog.setLabelText(f"Flexspline stress: {stage} ...")
        QtGui.QApplication.processEvents()

    try:
        analysis, figures, arrays = fem.analyse(doc, result.design, result, curve, settings, workdir,
                                               progress, dialog.wasCanceled)
    except fem.Cancelled as exc:
        App.Console.PrintMessage(f"Flexspline stress: {exc}; nothing was changed\n")
        return None
    except DesignError as exc:
        App.Console.PrintError(f"Flexspline stress: {exc}\n")
        QtGui.QMessageBox.warning(Gui.getMainWindow(), "Flexspline stress", str(exc))
        return None
    finally:
        dialog.close()
    for obj in earlier:
        fem._remove_tree(doc, obj)
    vtu = stress_vtu.write(os.path.join(workdir, "stress_surface.vtu"), arrays["points"], arrays["tensor"],
                           arrays["surface"])
    _pipeline(doc, analysis, vtu)
    for obj in [drive] + [doc.getObject(getattr(drive, p, "") or "") for p in ("FlexsplineBody",
                                                                             "WaveGeneratorBody",
                                                                             "ToothSpaceSketch")]:
        if obj is not None and obj.ViewObject is not None:
            obj.ViewObject.Visibility = False  # the stress model sits where the drive is
    _look_at_free_end(doc)
    png = os.path.join(workdir, "stress.png")
    stress_plots.stress_figure(result.design, settings, figures, arrays["points"], arrays["tensor"],
                               arrays["triangles"], png)
    vm, fat = figures["von_mises"], figures["fatigue"]
    App.Console.PrintMessage(
        f"Flexspline stress ({figures['nodes']} nodes, {figures['timings']['total']:.0f} s): largest von Mises "
        f"{vm['value']:.1f} MPa at the {vm['where']}; fatigue safety factor {fat['safety_factor']:.2f} "
        f"({fat['formula']}); picture {png}; the coloured surface in MPa {vtu}. The drive is hidden: show it "
        "again with Space.\n")
    return figures
