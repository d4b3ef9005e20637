"""Windows of the workbench: the envelope plot, the omega* study, the meshing
animation, and the exports."""
import os

import numpy as np
import FreeCAD as App
import FreeCADGui as Gui
from PySide import QtCore, QtGui

from ..cad import feature
from ..core import study
from ..core.flexspline import neutral_offset_curve, place_points, tooth_poses
from ..core.kinematics import wave_generator
from ..report import files, plots, profile_export
from .plotwidget import PlotWidget


class EnvelopeWindow(QtGui.QDialog):
    """The envelope-simulation picture and the fit deviation, zoomable, exportable (modeless)."""

    def __init__(self, obj, parent=None):
        super().__init__(parent or Gui.getMainWindow())
        self.setWindowTitle(f"Envelope: {obj.Label}")
        self.resize(1100, 700)
        self.result = obj.Proxy.result(obj)
        tabs = QtGui.QTabWidget(self)
        self.envelope = PlotWidget(size=(13, 6.2))
        self.deviation = PlotWidget(size=(12, 4.2))
        self.envelope.draw(plots.draw_envelope, self.result)
        self.deviation.draw(plots.draw_deviation, self.result)
        tabs.addTab(self.envelope, "Envelope and contact points")
        tabs.addTab(self.deviation, "Fit deviation")
        layout = QtGui.QVBoxLayout(self)
        layout.addWidget(tabs)
        row = QtGui.QHBoxLayout()
        for label, ext in (("Export PNG", "png"), ("Export SVG", "svg")):
            button = QtGui.QPushButton(label)
            button.clicked.connect(lambda checked=False, e=ext: self._export(e))
            row.addWidget(button)
        layout.addLayout(row)

    def _export(self, ext):
        path, _ = QtGui.QFileDialog.getSaveFileName(self, "Export plot", f"envelope.{ext}", f"*.{ext}")
        if path:
            self.envelope.export(path)


class OmegaStudyDialog(QtGui.QDialog):
    """Run the design at several omega*: the classic omega* comparison with measured numbers, a
    combined figure and a verdict per row; CSV and PNG export."""

    def __init__(self, obj, parent=None):
        super().__init__(parent or Gui.getMainWindow())
        self.obj = obj
        self.setWindowTitle("omega* study")
        self.resize(1200, 800)
        layout = QtGui.QVBoxLayout(self)
        row = QtGui.QHBoxLayout()
        row.addWidget(QtGui.QLabel("omega* values:"))
        self.values = QtGui.QLineEdit(" ".join(f"{w:g}" for w in study.DEFAULT_OMEGAS))
        row.addWidget(self.values)
        self.run_button = QtGui.QPushButton("Run")
        self.run_button.clicked.connect(self.run)
        row.addWidget(self.run_button)
        for label, fn in (("Export CSV", self.export_csv), ("Export PNG", self.export_png)):
            b = QtGui.QPushButton(label)
            b.clicked.connect(lambda checked=False, f=fn: f())
            row.addWidget(b)
        layout.addLayout(row)
        self.message = QtGui.QLabel("")
        self.message.setStyleSheet("color: #b00020;")
        layout.addWidget(self.message)
        self.table = QtGui.QTableWidget()
        layout.addWidget(self.table)
        self.plot = PlotWidget(size=(13, 5.2))
        layout.addWidget(self.plot)
        self.rows, self.results = [], []

    def run(self):
        try:
            omegas = [float(v) for v in self.values.text().replace(",", " ").split()]
        except ValueError:
            self.message.setText("omega* values: numbers separated by spaces, e.g. 0.8 1.0 1.2")
            return False
        from ..core import Design, DesignError
        progress = QtGui.QProgressDialog("omega* study", "Cancel", 0, len(omegas), self)
        progress.setMinimumDuration(1000)  # shown only for work longer than a second
        base = Design.from_dict(self.obj.Proxy.design_dict(self.obj))
        results = []
        try:
            for i, omega in enumerate(omegas):
                if progress.wasCanceled():
                    break
                res, _ = study.sweep(base, [omega])
                results += res
                progress.setValue(i + 1)
                QtGui.QApplication.processEvents()
        except DesignError as exc:
            self.message.setText(str(exc))
            return False
        finally:
            progress.close()
        self.results, self.rows = results, [study.row(r) for r in results]
        self.message.setText("")
        self._fill()
        return True

    def _fill(self):
        keys = [c[0] for c in study.COLUMNS] + ["verdict"]
        heads = [f"{h} [{u}]" if u else h for _, h, u, _ in study.COLUMNS] + ["verdict"]
        self.table.setColumnCount(len(keys))
        self.table.setHorizontalHeaderLabels(heads)
        self.table.setRowCount(len(self.rows))
        scale = {c[0]: c[3] for c in study.COLUMNS}
        for i, r in enumerate(self.rows):
            for j, k in enumerate(keys):
                v = r[k]
                text = v if isinstance(v, str) else "-" if v is None else \
                    (f"{int(v)}" if k == "contact_positions" else f"{v * scale[k]:.3f}")
                self.table.setItem(i, j, QtGui.QTableWidgetItem(text))
        self.table.resizeColumnsToContents()
        self.plot.draw(plots.draw_omega, self.results, self.rows)

    def export_csv(self, path=None):
        path = path or QtGui.QFileDialog.getSaveFileName(self, "Export table", "sweep.csv", "*.csv")[0]
        if path and self.rows:
            files.write_sweep_outputs(self.rows, os.path.dirname(path) or ".")
            os.replace(os.path.join(os.path.dirname(path) or ".", "sweep.csv"), path)
        return path

    def export_png(self, path=None):
        path = path or QtGui.QFileDialog.getSaveFileName(self, "Export figure", "omega_study.png", "*.png")[0]
        if path:
            self.plot.export(path)
        return path


class MeshingAnimation(QtGui.QDialog):
    """Steps the wave-generator angle: the deformed flexspline and the wave generator
    move in the 3D view (light coin line sets, recomputed from the kinematics per
    frame), the circular spline stays fixed."""

    def __init__(self, obj, parent=None):
        super().__init__(parent or Gui.getMainWindow())
        from pivy import coin

        self.obj = obj
        self.setWindowTitle("Meshing animation")
        self.result = obj.Proxy.result(obj)
        d = self.result.design
        self.wg = wave_generator(d)
        self.curve = obj.Proxy.tooth_curve(self.result)
        from ..core.fitting import evaluate
        self.tooth = evaluate(self.curve, np.linspace(0, 1, 120))
        rim = feature.value(obj, "RimThickness") or 0.01 * d.module * d.z_flex
        self.race = self.result.outline[:, 1].min() - rim
        self.width = feature.value(obj, "FaceWidth")
        self.root = coin.SoSeparator()
        self.root.addChild(self._placement(coin))
        self.coords = coin.SoCoordinate3()
        self.lines = coin.SoLineSet()
        color = coin.SoBaseColor()
        color.rgb = (0.85, 0.45, 0.1)
        style = coin.SoDrawStyle()
        style.lineWidth = 2
        for node in (color, style, self.coords, self.lines):
            self.root.addChild(node)
        Gui.ActiveDocument.ActiveView.getSceneGraph().addChild(self.root)
        self.hidden = []
        for prop in ("FlexsplineBody", "WaveGeneratorBody"):
            child = feature.body(obj, prop)
            if child is not None and child.ViewObject.Visibility:
                child.ViewObject.Visibility = False
                self.hidden.append(child)
        layout = QtGui.QVBoxLayout(self)
        row = QtGui.QHBoxLayout()
        self.play = QtGui.QPushButton("Play")
        self.play.setCheckable(True)
        self.play.toggled.connect(self._toggle)
        row.addWidget(self.play)
        row.addWidget(QtGui.QLabel("speed [deg/frame]"))
        self.speed = QtGui.QDoubleSpinBox()
        self.speed.setRange(0.01, 45)
        self.speed.setValue(1.0)
        row.addWidget(self.speed)
        layout.addLayout(row)
        self.slider = QtGui.QSlider(QtCore.Qt.Horizontal)
        self.slider.setRange(0, 3600)
        self.slider.valueChanged.connect(lambda v: self.show_angle(v / 10.0))
        layout.addWidget(self.slider)
        self.timer = QtCore.QTimer(self)
        self.timer.timeout.connect(self.step)
        self.angle = 0.0
        self.show_angle(0.0)

    def _placement(self, coin):
        t = coin.SoTransform()
        pl = self.obj.Placement
        t.translation = tuple(pl.Base)
        q = pl.Rotation.Q
        t.rotation = coin.SbRotation(q[0], q[1], q[2], q[3])
        return t

    def frame_points(self, angle):
        """Line-set points and counts: every tooth (top and bottom) and the WG cam."""
        d = self.result.design
        progress = np.radians(angle) * d.z_circular / d.z_flex
        placed = tooth_poses(d, self.wg, progress, True)
        x, y = place_points(self.tooth, placed)
        teeth = np.stack([x, y], axis=-1).reshape(-1, 2)
        cam = neutral_offset_curve(self.wg, self.race, progress, True, samples=240)
        cam = np.vstack([cam, cam[:1]])
        ring = np.vstack([teeth, teeth[:1]])
        pts, counts = [], []
        for z in (0.0, self.width):
            for poly in (ring, cam):
                pts.append(np.column_stack([poly, np.full(len(poly), z)]))
                counts.append(len(poly))
        return np.vstack(pts), counts

    def show_angle(self, angle):
        self.angle = angle
        pts, counts = self.frame_points(angle)
        self.coords.point.setValues(0, len(pts), pts.tolist())
        self.coords.point.setNum(len(pts))
        self.lines.numVertices.setValues(0, len(counts), counts)

    def step(self):
        self.show_angle((self.angle + self.speed.value()) % 360.0)

    def _toggle(self, on):
        self.play.setText("Pause" if on else "Play")
        if on:
            self.timer.start(40)
        else:
            self.timer.stop()

    def done(self, code):
        self.timer.stop()
        Gui.ActiveDocument.ActiveView.getSceneGraph().removeChild(self.root)
        for child in self.hidden:
            child.ViewObject.Visibility = True
        super().done(code)


def export_to(obj, path):
    """Export by extension: .dxf/.svg/.csv (the bore), .step/.stl (the circular spline)."""
    ext = os.path.splitext(path)[1].lower()
    result = obj.Proxy.result(obj)
    bore = profile_export.bore_points(result.profile, result.design.z_circular)
    if ext == ".dxf":
        profile_export.write_dxf(path, bore, obj.Shape.BoundBox.XMax)
    elif ext == ".svg":
        profile_export.write_svg(path, bore, obj.Shape.BoundBox.XMax)
    elif ext == ".csv":
        profile_export.write_csv(path, bore)
    elif ext in (".step", ".stp"):
        obj.Shape.exportStep(path)
    elif ext == ".stl":
        from ..cad.headless import export_stl
        export_stl(obj.Shape, path, result.design.module)
    else:
        raise ValueError(f"unknown export type {ext!r}: use .dxf, .svg, .csv, .step or .stl")
    return path
