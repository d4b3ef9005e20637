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
from ..report import stress_plots


def _workdir(doc):
    base = os.path.dirname(doc.FileName) if doc.FileName else tempfile.gettempdir()
    return os.path.join(base, f"{doc.Name}_flexspline_stress")


def _pipeline(doc, analysis):
    """FreeCAD's post-processing pipeline of the analysis' result (1.0 makes one while
    loading the results; 0.20 gets one here), showing the von Mises stress."""
    import ObjectsFem

    result = next(o for o in analysis.Group if o.isDerivedFrom("Fem::FemResultObject"))
    pipe = next((o for o in analysis.Group if o.isDerivedFrom("Fem::FemPostPipeline")), None)
    if pipe is None:
        pipe = ObjectsFem.makePostVtkResult(doc, result)
        analysis.addObject(pipe)
    view = pipe.ViewObject
    view.DisplayMode = "Surface"
    pipe.load(result)
    pipe.recompute()
    pipe.recomputeChildren()
    doc.recompute()
    QtGui.QApplication.processEvents()
    fields = view.getEnumerationsOfProperty("Field") or []
    for name in ("von Mises Stress", "vonMises"):
        if name in fields:
            view.Field = name
            break
    if hasattr(view, "updateColorBars"):
        view.updateColorBars()
    view.Visibility = True
    for obj in analysis.Group:  # the meshes would hide the coloured surface
        if obj.isDerivedFrom("Fem::FemMeshObject") and obj.ViewObject is not None:
            obj.ViewObject.Visibility = False
    return pipe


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
    _pipeline(doc, analysis)
    for obj in [drive] + [doc.getObject(getattr(drive, p, "") or "") for p in ("FlexsplineBody",
                                                                             "WaveGeneratorBody",
                                                                             "ToothSpaceSketch")]:
        if obj is not None and obj.ViewObject is not None:
            obj.ViewObject.Visibility = False  # the stress model sits where the drive is
    png = os.path.join(workdir, "stress.png")
    stress_plots.stress_figure(result.design, settings, figures, arrays["points"], arrays["tensor"],
                               arrays["triangles"], png)
    vm, fat = figures["von_mises"], figures["fatigue"]
    App.Console.PrintMessage(
        f"Flexspline stress ({figures['nodes']} nodes, {figures['timings']['total']:.0f} s): largest von Mises "
        f"{vm['value']:.1f} MPa at the {vm['where']}; fatigue safety factor {fat['safety_factor']:.2f} "
        f"({fat['formula']}); picture {png}. The drive is hidden: show it again with Space.\n")
    return figures
