"""Runs inside a real FreeCAD GUI (under Xvfb): every command, the task panel, the
plot windows, ten animation frames, screenshots. Writes FH_GUI_OUT/session.json.

Started by test_gui.py as ``xvfb-run freecad gui_session.py`` with the workbench
installed in a temporary HOME.
"""
import json
import os
import sys
import time
import traceback

import FreeCAD as App
import FreeCADGui as Gui
from PySide import QtCore, QtGui

OUT = os.environ["FH_GUI_OUT"]
errors = []
sys.excepthook = lambda t, v, tb: errors.append("".join(traceback.format_exception(t, v, tb)))
report = {"errors": errors, "steps": [], "freecad_version": ".".join(App.Version()[:2])}


START = time.perf_counter()


def step(name):
    """Mark a step done: its name, and the seconds since the session began (report["at_s"])."""
    report["steps"].append(name)
    report.setdefault("at_s", []).append(round(time.perf_counter() - START, 2))
    QtGui.QApplication.processEvents()


def report_view_text():
    """What the Report view shows (errors and warnings land there)."""
    for dock in Gui.getMainWindow().findChildren(QtGui.QDockWidget):
        if dock.objectName() == "Report view":
            edit = dock.findChild(QtGui.QTextEdit)
            return edit.toPlainText() if edit is not None else ""
    return ""


def shot3d(name, keep=False):
    """The 3D view as a picture: isometric and fitted, or as the command left it."""
    Gui.Selection.clearSelection()
    view = Gui.ActiveDocument.ActiveView
    if not keep:
        view.viewIsometric()
        view.fitAll()
    QtGui.QApplication.processEvents()
    path = os.path.join(OUT, name)
    view.saveImage(path, 1200, 900, "White")
    return path


def grab(widget, name):
    QtGui.QApplication.processEvents()
    path = os.path.join(OUT, name)
    widget.grab().save(path)
    return path


def main():
    import __main__
    try:
        Gui.activateWorkbench("HarmonicDriveWorkbench")
        report["commands"] = sorted(c for c in Gui.listCommands() if c.startswith("HarmonicDrive_"))
        step("workbench")
        doc = App.newDocument("gui")
        Gui.runCommand("HarmonicDrive_Create")
        drive = doc.getObject("HarmonicDrive")
        QtGui.QApplication.processEvents()
        report["view_created"] = os.path.join(OUT, "view_created.png")  # as the command left it: no fit here
        Gui.ActiveDocument.ActiveView.saveImage(report["view_created"], 600, 450, "White")
        doc.recompute()
        report["v0"] = drive.Shape.Volume
        from freecad_harmonic.gui.viewprovider import DISPLAY_ANGLE
        report["angular_deflection"] = (float(drive.ViewObject.AngularDeflection), DISPLAY_ANGLE)
        report["view_drive"] = shot3d("view_drive.png")
        step("create")
        # a bad value as the property editor sets it: one line, the error icon, the shape kept
        drive.ZCircular = 201
        doc.recompute()
        QtGui.QApplication.processEvents()
        report["bad_property"] = {"status": drive.Status, "icon": os.path.basename(drive.ViewObject.Proxy.getIcon()),
                                  "volume": drive.Shape.Volume}
        drive.ZCircular = 202
        doc.recompute()
        report["bad_property"]["icon_after"] = os.path.basename(drive.ViewObject.Proxy.getIcon())
        step("bad property")
        # saved, closed and opened again: the same drive, its view provider and colour, no Report view line
        saved = os.path.join(OUT, "reopen.FCStd")
        doc.saveAs(saved)
        App.closeDocument(doc.Name)
        QtGui.QApplication.processEvents()
        doc = App.openDocument(saved)
        drive = doc.getObject("HarmonicDrive")
        restored = drive.Status
        drive.touch()  # the user's Recompute
        doc.recompute()
        QtGui.QApplication.processEvents()
        report["reopened"] = {"restored": restored, "status": drive.Status, "proxy": type(drive.Proxy).__name__,
                              "view": type(drive.ViewObject.Proxy).__name__,
                              "colour": list(drive.ViewObject.ShapeColor[:3]), "volume": drive.Shape.Volume}
        report["view_reopened"] = shot3d("view_reopened.png")
        step("reopen")

        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(drive)
        report["active"] = {c: Gui.Command.get(c).isActive() for c in report["commands"]} \
            if hasattr(Gui, "Command") else {}
        Gui.runCommand("HarmonicDrive_Edit")
        panel = drive.ViewObject.Proxy.panel
        t = time.perf_counter()
        panel.set_field("OmegaStar", 1.2)
        panel.refresh()
        report["preview_s"] = time.perf_counter() - t
        report["panel"] = grab(panel.container(), "panel.png")
        report["panel_boxes"] = [box.windowTitle() for box in panel.sections]
        report["panel_open"] = [box.is_open() for box in panel.sections]
        report["panel_box_widths"] = {box.windowTitle(): box.minimumSizeHint().width() for box in panel.sections}
        report["panel_box_widths"]["the panel"] = panel.form.minimumSizeHint().width()
        gear = panel.sections[1]
        report["panel_gear_rows_height"] = (gear.body.height(), gear.body.layout().heightForWidth(gear.body.width()))
        report["panel_verdict"] = panel.verdict.text()
        report["accepted"] = panel.accept()
        report["v_omega12"] = drive.Shape.Volume
        report["omega_after"] = drive.OmegaStar
        doc.undo()
        doc.recompute()
        report["v_undo"] = drive.Shape.Volume
        report["omega_undo"] = drive.OmegaStar
        step("panel ok and undo")

        Gui.runCommand("HarmonicDrive_Edit")
        panel = drive.ViewObject.Proxy.panel
        panel.set_field("ZCircular", 201)
        panel.refresh()
        report["bad_message"] = panel.message.text()
        report["bad_marked"] = "ffd6d6" in panel.fields["ZCircular"][0].styleSheet()
        report["bad_accept"] = panel.accept()
        report["z_after_bad"] = drive.ZCircular
        report["panel_bad"] = grab(panel.container(), "panel_bad.png")
        # two bad fields at once, both marked, each named by its label
        panel.set_field("ZCircular", 202)
        panel.set_field("ZFlex", 5)
        panel.set_field("OmegaStar", -1.0)
        panel.refresh()
        report["two_bad"] = {"message": panel.message.text(), "note": panel.preview_note.text(),
                             "marked": sorted(n for n, (w, _, _) in panel.fields.items() if "ffd6d6" in w.styleSheet())}
        panel.set_field("ZFlex", 200)
        # a decimal comma typed: a decimal point
        panel.type_into("OmegaStar", "1,15")
        report["comma"] = panel.fields["OmegaStar"][0].value()
        # Enter checks and refreshes, never closes the panel
        edit = panel.fields["Module"][0].findChild(QtGui.QLineEdit)
        for kind in (QtCore.QEvent.KeyPress, QtCore.QEvent.KeyRelease):
            QtGui.QApplication.sendEvent(edit, QtGui.QKeyEvent(kind, QtCore.Qt.Key_Return, QtCore.Qt.NoModifier))
        QtGui.QApplication.processEvents()
        report["enter_kept_open"] = Gui.Control.activeDialog() and panel.valid
        # the custom tooth: a points file chosen for it
        points = os.path.join(OUT, "tooth.csv")
        with open(points, "w") as fh:
            fh.write("x,y\n-0.3,-0.18\n-0.2,-0.18\n-0.09,0.16\n0.09,0.16\n0.2,-0.18\n0.3,-0.18\n")
        panel.set_field("OmegaStar", 1.0)
        panel.tooth_form.setCurrentIndex(panel.tooth_form.findData("custom"))
        panel.choose_points_file(points)
        report["custom_ok"] = panel.refresh() and panel.design_dict()["tooth"].get("file") == points
        report["custom_message"] = panel.message.text()
        report["custom_visible"] = panel.custom_box.isVisible()
        panel.reject()
        step("bad value")

        Gui.Selection.addSelection(drive)
        Gui.runCommand("HarmonicDrive_EnvelopePlot")
        report["envelope_window"] = grab(__main__.hd_window, "envelope_window.png")
        __main__.hd_window.close()
        step("envelope plot")

        Gui.runCommand("HarmonicDrive_OmegaStudy")
        study = __main__.hd_study
        report["study_param"] = (study.param.currentText(), study.param.currentData())
        report["study_heads"] = [study.table.horizontalHeaderItem(j).text() for j in range(study.table.columnCount())]
        report["study_rows"] = study.table.rowCount()
        report["study_verdicts"] = [study.table.item(i, study.table.columnCount() - 2).text()
                                    for i in range(study.table.rowCount())]
        study.export_csv(os.path.join(OUT, "study.csv"))
        study.export_png(os.path.join(OUT, "study.png"))
        report["study_window"] = grab(study, "study_window.png")
        study.close()
        step("omega study")

        Gui.runCommand("HarmonicDrive_Optimize")
        opt = __main__.hd_optimize
        report["opt_empty_plot"] = [t.get_text() for t in opt.plot.figure.texts]
        import freecad_harmonic.gui.dialogs as dialogs
        progress = []
        real_message = dialogs._Work.message
        dialogs._Work.message = lambda self, fraction, text: (progress.append((time.perf_counter(), text)),
                                                              real_message(self, fraction, text))
        for key, check in opt.checks.items():  # one variable, one generation: 30 designs
            check.setChecked(key == "omega_star")  # (tests/core/test_studies runs the long ones)
        opt.generations.setValue(1)
        report["drive_verdict"] = drive.Verdict
        report["pairs_before"] = drive.TeethInContact
        report["opt_ran"] = opt.run()
        report["opt_message"] = opt.message.text()
        report["opt_checks"] = [check.text() for check in opt.checks.values()]
        report["opt_best_pairs"] = opt.best.best_row["figures"]["teeth_in_contact"] if opt.best else None
        # the goal (tooth pairs, the worst over the omega* band) of the drive and of the best
        report["opt_goal"] = [opt.best.goal_value(opt.best.start_row), opt.best.goal_value(opt.best.best_row)] \
            if opt.best else None
        report["opt_window"] = grab(opt, "optimize_window.png")
        done = time.perf_counter()
        dialogs._Work.message = real_message
        report["opt_progress"] = [(done - t, text) for t, text in progress]  # (seconds really left, message)
        report["opt_applied"] = opt.apply()
        report["opt_applied_message"] = opt.message.text()
        report["pairs_applied"] = drive.TeethInContact
        doc.undo()
        doc.recompute()
        report["pairs_undo"] = drive.TeethInContact
        opt.close()
        step("optimiser")

        drive.ShowFlexspline = True
        drive.ShowWaveGenerator = True
        doc.recompute()
        report["view_bodies"] = shot3d("view_bodies.png")
        Gui.runCommand("HarmonicDrive_Animate")
        anim = __main__.hd_animation
        t = time.perf_counter()
        for _ in range(10):
            anim.step()
            Gui.ActiveDocument.ActiveView.redraw()
            QtGui.QApplication.processEvents()
        report["fps"] = 10 / (time.perf_counter() - t)
        report["anim_angle"] = anim.angle
        report["anim_readout"] = anim.readout.text()
        view = Gui.getMainWindow().centralWidget()
        centre = view.mapToGlobal(view.rect().center())
        report["anim_over_centre"] = anim.frameGeometry().contains(centre)
        report["view_animation"] = shot3d("view_animation.png")
        anim.done(0)
        step("animation")

        import freecad_harmonic.gui.dialogs as dialogs
        for ext in ("step", "dxf", "svg", "csv"):
            dialogs.export_to(drive, os.path.join(OUT, f"export.{ext}"))
        # the Export command as a user runs it: a name typed without an extension, the
        # DXF filter chosen (the file dialog answered here); the dialog's proposal kept
        from freecad_harmonic.cad import exports
        asked = {}

        def answer(parent, caption, where, filters, chosen):
            asked.update(where=where, chosen=chosen)
            return os.path.join(OUT, "typed_without_extension"), "DXF (*.dxf): the bore profile"

        real = QtGui.QFileDialog.getSaveFileName
        QtGui.QFileDialog.getSaveFileName = staticmethod(answer)
        try:
            Gui.Selection.clearSelection()
            Gui.Selection.addSelection(drive)
            Gui.runCommand("HarmonicDrive_Export")
            Gui.runCommand("HarmonicDrive_Export")  # the second proposes the folder and type of the first
        finally:
            QtGui.QFileDialog.getSaveFileName = real
        report["export_proposed"] = asked
        report["export_typed"] = os.path.isfile(os.path.join(OUT, "typed_without_extension.dxf"))
        report["export_bad"] = dialogs.export_to(drive, os.path.join(OUT, "export.iges")) is None
        for w in QtGui.QApplication.topLevelWidgets():  # the bad export's message box
            if isinstance(w, QtGui.QMessageBox):
                report["export_message"] = w.text()
                w.close()
        step("exports")
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(drive)
        Gui.runCommand("HarmonicDrive_Edit")
        Gui.getMainWindow().resize(1600, 1000)
        report["main_window"] = grab(Gui.getMainWindow(), "main_window.png")
        drive.ViewObject.Proxy.panel.reject()

        # the assembly: the command on the drive, the input turned, a picture
        import freecad_harmonic
        doc2 = App.newDocument("assembly")
        drive2 = freecad_harmonic.make_harmonic_drive(doc2, ZFlex=80, ZCircular=82, Module=0.5)
        doc2.recompute()
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(drive2)
        Gui.runCommand("HarmonicDrive_Assembly")
        import freecad_harmonic.cad.assembly as hd_assembly
        asm = __main__.hd_asm
        report["assembly_type"] = asm.TypeId
        # a whole turn typed is kept: the drive's angle the source, the flexspline at -9 deg
        drive2.WaveGeneratorAngle = -360.0
        doc2.recompute()
        report["assembly_whole_turn"] = (hd_assembly.signed_turn(hd_assembly.member(asm, "FlexsplineLink").Placement),
                                         float(drive2.WaveGeneratorAngle.Value))
        report["assembly_out"] = hd_assembly.turn(asm, 60.0)
        report["view_assembly"] = shot3d("view_assembly.png")
        Gui.Selection.clearSelection()
        for name in ("WaveGeneratorRevolute", "FlexsplineRevolute", "FlexsplineLink"):
            if doc2.getObject(name) is not None:
                Gui.Selection.addSelection(doc2.getObject(name))  # the tree opens to show them
        mw = Gui.getMainWindow()
        for tabs in mw.findChildren(QtGui.QTabWidget):  # the combo view's Model tab
            for i in range(tabs.count()):
                if tabs.tabText(i) == "Model":
                    tabs.setCurrentIndex(i)
        trees = [t for t in mw.findChildren(QtGui.QTreeWidget) if t.isVisible()]
        if trees:
            trees[0].expandAll()
            trees[0].resize(420, 620)
            report["assembly_tree"] = grab(trees[0], "assembly_tree.png")
        step("assembly")

        # the drawings: the command on the assembly's drive, the first page shown and exported
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(drive2)
        t = time.perf_counter()
        Gui.runCommand("HarmonicDrive_Drawings")
        report["drawings_s"] = time.perf_counter() - t
        pages = __main__.hd_pages
        import TechDrawGui
        import freecad_harmonic.cad.drawings as hd_drawings
        report["drawing_pages"] = [p.Name for p in pages]
        report["drawing_problems"] = [hd_drawings.page_problem(p) for p in pages]
        import re
        table = next(v for v in pages[0].Views if v.isDerivedFrom("TechDraw::DrawViewSpreadsheet"))
        report["drawing_table"] = re.findall(r">([^<>]+)</text>", table.Symbol)
        for _ in range(20):
            QtGui.QApplication.processEvents()
        report["drawing_svg"] = os.path.join(OUT, "drawing.svg")
        TechDrawGui.exportPageAsSvg(pages[0], report["drawing_svg"])
        report["drawing_window"] = grab(Gui.getMainWindow(), "drawing_window.png")
        Gui.runCommand("HarmonicDrive_Drawings")  # again: the pages are made anew, not added
        report["drawing_pages_again"] = sorted(p.Name for p in doc2.findObjects("TechDraw::DrawPage"))
        Gui.Selection.clearSelection()
        App.setActiveDocument(doc.Name)
        Gui.activeDocument().activeView()
        step("drawings")

        report["report_view_before_stress"] = report_view_text()
        # the stress command's run (coarse here to keep CI short; the command runs the default mesh)
        import freecad_harmonic.gui.stress as hd_stress
        bar = []
        real_analyse = hd_stress.fem.analyse

        def watched(doc_, design, result, curve, settings, workdir, progress=None, cancelled=None):
            def seen(fraction, stage):
                bar.append((fraction, stage))
                return progress(fraction, stage)
            return real_analyse(doc_, design, result, curve, settings, workdir, seen, cancelled)

        hd_stress.fem.analyse = watched
        t = time.perf_counter()
        figures = hd_stress.run(drive, mesh="coarse")
        report["stress_s"] = time.perf_counter() - t
        hd_stress.fem.analyse = real_analyse
        report["stress_bar"] = bar
        report["stress_vm"] = figures["von_mises"]["value"] if figures else None
        analysis = doc.getObject("FlexsplineStress")
        report["stress_group"] = sorted(o.TypeId for o in analysis.Group) if analysis else []
        report["stress_safety"] = analysis.FatigueSafetyFactor if analysis else None
        report["stress_drive_status"] = drive.Status
        shown = [o for o in analysis.Group if o.isDerivedFrom("Fem::FemPostPipeline") and o.ViewObject.Visibility]
        report["stress_shown"] = [(o.Label, o.ViewObject.Field) for o in shown]
        report["view_stress"] = shot3d("view_stress.png", keep=True)  # as the command shows it
        step("stress")

        # the tooth loads: one coloured face per flexspline tooth, seen from the front
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(drive)
        Gui.runCommand("HarmonicDrive_ToothLoads")
        loads = __main__.hd_tooth_loads
        report["tooth_load_faces"] = len(loads.Shape.Faces)
        report["tooth_load_colours"] = len({tuple(round(v, 3) for v in c[:3]) for c in loads.ViewObject.DiffuseColor})
        report["tooth_load_forces"] = list(loads.ToothForces)
        for o in doc.Objects:  # the drive and its tooth loads only
            if getattr(o, "ViewObject", None) is not None:
                o.ViewObject.Visibility = o in (drive, loads)
        Gui.Selection.clearSelection()
        view = Gui.ActiveDocument.ActiveView
        view.viewTop()
        view.fitAll()
        view.zoomIn()
        QtGui.QApplication.processEvents()
        report["view_tooth_loads"] = os.path.join(OUT, "view_tooth_loads.png")
        view.saveImage(report["view_tooth_loads"], 1200, 900, "White")
        step("tooth loads")
    except Exception:
        errors.append(traceback.format_exc())
    finally:
        report["report_view"] = report_view_text()
        with open(os.path.join(OUT, "session.json"), "w") as fh:
            json.dump(report, fh, indent=1, default=str)
        os._exit(0)


QtCore.QTimer.singleShot(300, main)
