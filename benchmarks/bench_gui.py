"""GUI benchmark, run inside FreeCAD (bash benchmarks/bench_gui.sh does the set-up): creating
the default drive, a recompute with nothing changed, omega* edits with the drive shown, the
task panel's OK;
the task panel's live preview (edit to updated preview, including the engine and the
matplotlib redraw) and the meshing animation's frame rate, on the default design."""
import os
import statistics
import sys
import time

import FreeCAD as App
import FreeCADGui as Gui
from PySide import QtCore, QtGui


def out(line):
    sys.__stdout__.write(line + "\n")
    sys.__stdout__.flush()


def pictures(anim, drive, name, shot):
    """An isometric view with the circular spline see-through, and a close view of the
    teeth at the major axis from the open end (wave-generator angle 0)."""
    anim.show_angle(0.0)
    view = Gui.ActiveDocument.ActiveView
    Gui.Selection.clearSelection()
    drive.ViewObject.Transparency = 75
    view.viewIsometric()
    view.fitAll()
    view.saveImage(os.path.join(shot, f"animation_{name}.png"), 1200, 900, "White")
    view.viewTop()
    view.fitAll()  # the camera's distance and clipping planes hold the whole drive
    cam = view.getCameraNode()
    r = drive.Proxy.result(drive).design.r_m
    z = cam.position.getValue()[2]
    cam.position.setValue(0, r, z)  # over the teeth at the major axis (+Y), seen from the open end
    cam.height.setValue(0.12 * r)
    view.redraw()
    QtGui.QApplication.processEvents()
    view.saveImage(os.path.join(shot, f"animation_{name}_teeth.png"), 1200, 900, "White")
    drive.ViewObject.Transparency = 0


def animate(main_module, drive, name, what):
    """50 frames of the animation command on the selected drive: frames/s, pictures."""
    Gui.runCommand("HarmonicDrive_Animate")
    anim = main_module.hd_animation
    t = time.perf_counter()
    for _ in range(50):
        anim.step()
        Gui.ActiveDocument.ActiveView.redraw()
        QtGui.QApplication.processEvents()
    out(f"meshing animation, {name} (shaded): {50 / (time.perf_counter() - t):.1f} frames/s over 50 frames {what}")
    shot = os.environ.get("FH_BENCH_SHOTS")
    if shot:
        pictures(anim, drive, name, shot)
    anim.done(0)


def main():
    import __main__
    try:
        Gui.activateWorkbench("HarmonicDriveWorkbench")
        doc = App.newDocument("bench")
        t = time.perf_counter()
        Gui.runCommand("HarmonicDrive_Create")
        QtGui.QApplication.processEvents()
        out(f"create the default drive: {time.perf_counter() - t:.2f} s")
        drive = doc.getObject("HarmonicDrive")
        t = time.perf_counter()
        doc.recompute()
        out(f"recompute with nothing changed: {(time.perf_counter() - t) * 1e3:.1f} ms")
        edits = []
        for omega in (1.2, 1.0, 1.2, 1.0):
            drive.OmegaStar = omega
            t = time.perf_counter()
            doc.recompute()
            QtGui.QApplication.processEvents()
            edits.append(time.perf_counter() - t)
        out("omega* edit, drive shown (4 edits): " + ", ".join(f"{e:.2f}" for e in edits) + " s")
        Gui.Selection.addSelection(drive)
        Gui.runCommand("HarmonicDrive_Edit")
        panel = drive.ViewObject.Proxy.panel
        panel.set_field("OmegaStar", 1.1)
        panel.refresh()
        t = time.perf_counter()
        panel.accept()
        QtGui.QApplication.processEvents()
        out(f"task-panel OK after an omega* edit: {time.perf_counter() - t:.2f} s")
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(drive)
        Gui.runCommand("HarmonicDrive_Edit")
        panel = drive.ViewObject.Proxy.panel
        times = []
        for omega in (1.01, 1.02, 1.03, 1.04, 1.05, 1.06, 1.07, 1.08, 1.09, 1.10):
            t = time.perf_counter()
            panel.set_field("OmegaStar", omega)
            panel.refresh()
            QtGui.QApplication.processEvents()
            times.append(time.perf_counter() - t)
        panel.reject()
        out(f"live preview (edit -> engine -> redrawn preview), median of 10: {statistics.median(times) * 1e3:.0f} ms"
            f" (max {max(times) * 1e3:.0f} ms; the debounce adds {__import__('freecad_harmonic.gui.taskpanel', fromlist=['x']).DEBOUNCE_MS} ms after the last keystroke)")
        animate(__main__, drive, "ring", "(200 teeth on their rim, both end faces, + wave generator)")
        cup = App.newDocument("cup")
        import freecad_harmonic
        drive = freecad_harmonic.make_harmonic_drive(cup, BodyType="cup")
        cup.recompute()
        Gui.Selection.clearSelection()
        Gui.Selection.addSelection(drive)
        animate(__main__, drive, "cup", "(teeth coned front to rear, tube to the diaphragm, open end)")
    finally:
        os._exit(0)


QtCore.QTimer.singleShot(300, main)
