"""Windows of the workbench: the envelope plot, the omega* study, the meshing
animation, and the exports."""
import FreeCAD as App
import FreeCADGui as Gui
from PySide import QtCore, QtGui

from ..cad import children, exports, feature, schema
from ..core import study
from ..core.errors import DesignError
from ..core.flexspline import output_turn
from ..report import files, plots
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


class _Work:
    """Progress with cancel for work on the pool of processes (study, optimiser)."""

    def __init__(self, parent, title):
        self.dialog = QtGui.QProgressDialog(title, "Cancel", 0, 1000, parent)
        self.dialog.setWindowModality(QtCore.Qt.WindowModal)
        self.dialog.setMinimumDuration(500)

    def step(self, done, total):
        self.message(done / total, f"{done} of {total} designs")

    def message(self, fraction, text):
        self.dialog.setValue(int(fraction * 1000))
        self.dialog.setLabelText(text)
        QtGui.QApplication.processEvents()

    def cancelled(self):
        QtGui.QApplication.processEvents()
        return self.dialog.wasCanceled()

    def close(self):
        self.dialog.close()


def _on_pool(dialog, title, job, cancelled_text):
    """``job(runner, work)`` on a pool of processes with a progress dialog: its result,
    or None with the reason (bad input, cancelled) in ``dialog.message``."""
    from ..core import DesignError
    from ..core.runner import Cancelled, Runner
    work = _Work(dialog, title)
    try:
        with Runner() as runner:
            return job(runner, work)
    except DesignError as exc:
        dialog.message.setText(str(exc))
    except Cancelled:
        dialog.message.setText(cancelled_text)
    finally:
        work.close()
    return None


def _design(obj):
    """(the drive's Design, None) or (None, the one-line reason it is not valid)."""
    from ..core import Design, DesignError
    try:
        return Design.from_dict(obj.Proxy.design_dict(obj)), None
    except DesignError as exc:
        return None, str(exc)


class OmegaStudyDialog(QtGui.QDialog):
    """A study of any parameter of the drive (omega* by default): the figures, the
    verdict and its findings of every design, the study's picture; CSV and PNG export.
    The designs run on a pool of processes (all cores); Cancel stops it."""

    def __init__(self, obj, parent=None):
        super().__init__(parent or Gui.getMainWindow())
        self.obj = obj
        self.setWindowTitle("Design study")
        self.resize(1250, 820)
        layout = QtGui.QVBoxLayout(self)
        row = QtGui.QHBoxLayout()
        row.addWidget(QtGui.QLabel("Parameter:"))
        self.param = QtGui.QComboBox()
        base, _ = _design(obj)
        for key in (study.keys(base) if base is not None else ["omega_star"]):  # labels in words, keys as data
            self.param.addItem(study.label(base, key) if base is not None else key, key)
            self.param.setItemData(self.param.count() - 1, f"design key {key}", QtCore.Qt.ToolTipRole)
        self.param.setCurrentIndex(max(self.param.findData("omega_star"), 0))
        row.addWidget(self.param)
        row.addWidget(QtGui.QLabel("values:"))
        self.values = QtGui.QLineEdit(" ".join(f"{w:g}" for w in study.DEFAULT_OMEGAS))
        self.values.setToolTip("numbers separated by spaces, or START:STOP:COUNT (e.g. 0.8:1.2:50)")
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
        self.table.setWordWrap(True)
        header = self.table.horizontalHeader()
        header.setDefaultAlignment(QtCore.Qt.AlignCenter | QtCore.Qt.TextWordWrap)
        self.plot = PlotWidget(size=(13, 5.2))
        self.split = QtGui.QSplitter(QtCore.Qt.Vertical)  # drag to give the table or the plot more room
        self.split.addWidget(self.table)
        self.split.addWidget(self.plot)
        layout.addWidget(self.split)
        self.result = None

    def _values(self):
        text = self.values.text().strip()
        if text.count(":") == 2:
            a, b, n = text.split(":")
            return study.span(float(a), float(b), int(n))
        return [float(v) for v in text.replace(",", " ").split()]

    def run(self):
        try:
            values = self._values()
        except ValueError:
            self.message.setText("values: numbers separated by spaces, or START:STOP:COUNT, e.g. 0.8:1.2:50")
            return False
        base, error = _design(self.obj)
        if base is None:
            self.message.setText(error)
            return False
        param = self.param.currentData()
        result = _on_pool(self, f"Study of {self.param.currentText()}", lambda runner, work: study.run(
            base, param, values, runner=runner, progress=work.step, cancel=work.cancelled),
            "cancelled: nothing changed")
        if result is None:
            return False
        self.result = result
        self.message.setText("")
        self._fill()
        return True

    @property
    def rows(self):
        return self.result.table_rows() if self.result else []

    def _fill(self):
        rows = self.rows
        keys = [self.result.param] + [c[0] for c in study.COLUMNS] + ["verdict", "findings"]
        heads = [study.label(self.result.base, self.result.param)] + [f"{h} [{u}]" if u else h for _, h, u, _ in study.COLUMNS] + \
            ["verdict", "findings"]
        self.table.setColumnCount(len(keys))
        self.table.setHorizontalHeaderLabels(heads)
        self.table.setRowCount(len(rows))
        scale = {c[0]: c[3] for c in study.COLUMNS}
        for i, r in enumerate(rows):
            for j, k in enumerate(keys):
                v = r[k]
                if isinstance(v, str) or k == self.result.param:
                    text = v if isinstance(v, str) else f"{v:.6g}"
                elif v is None:
                    text = "-"
                else:
                    text = f"{int(v)}" if k == "contact_positions" else f"{v * scale[k]:.3f}"
                self.table.setItem(i, j, QtGui.QTableWidgetItem(text))
        header = self.table.horizontalHeader()
        for j, k in enumerate(keys):  # narrow figure columns, headers wrapped; the findings take the rest
            self.table.setColumnWidth(j, 95 if k not in ("findings", "verdict") else 80)
        header.setStretchLastSection(True)
        header.setMinimumHeight(48)
        self.table.resizeRowsToContents()
        shown = min(len(rows), 12)  # every row of a study of up to 12 designs without scrolling
        need = header.height() + sum(self.table.rowHeight(i) for i in range(shown)) + 6
        self.split.setSizes([need, max(self.height() - need - 80, 300)])
        from ..report import study_plots
        self.plot.draw(study_plots.draw_study, self.result)

    def export_csv(self, path=None):
        path = path or QtGui.QFileDialog.getSaveFileName(self, "Export table", "sweep.csv", "*.csv")[0]
        if path and self.rows:
            files.write_table(path, self.rows)
        return path

    def export_png(self, path=None):
        path = path or QtGui.QFileDialog.getSaveFileName(self, "Export figure", "study.png", "*.png")[0]
        if path:
            self.plot.export(path)
        return path


class OptimizeDialog(QtGui.QDialog):
    """The tooth optimiser on the selected drive: variables, goal and constraints;
    progress with the time left and Cancel; Apply writes the best design to the drive
    in one undo step."""

    def __init__(self, obj, parent=None):
        from ..core import optimize
        super().__init__(parent or Gui.getMainWindow())
        self.obj, self.best = obj, None
        self.setWindowTitle(f"Optimise the tooth: {obj.Label}")
        self.resize(900, 720)
        layout = QtGui.QVBoxLayout(self)
        self.base, error = _design(obj)
        keys = study.keys(self.base) if self.base is not None else []
        chosen = optimize.default_variables(self.base) if self.base is not None else []
        box = QtGui.QGroupBox("Variables (bounds: the default window of each)")
        grid = QtGui.QGridLayout(box)
        self.checks = {}
        for n, key in enumerate(k for k in keys if k.startswith("tooth.") or k in ("omega_star", "neutral_offset")):
            check = QtGui.QCheckBox(study.label(self.base, key))
            check.setToolTip(f"design key {key}")
            check.setChecked(key in chosen)
            grid.addWidget(check, n // 2, n % 2)  # labels in words: two columns
            self.checks[key] = check
        layout.addWidget(box)
        form = QtGui.QFormLayout()
        self.goal = QtGui.QComboBox()
        for name, (_, _, _, words) in optimize.GOALS.items():
            self.goal.addItem(words, name)
        form.addRow("Goal:", self.goal)
        self.clearance = self._spin(0.0, 1.0, 4, self.base.backlash if self.base else 0.0, " mm")
        form.addRow("Minimum clearance >=", self.clearance)
        self.tip = self._spin(0.0, 2.0, 3, 0.1, " x module")
        form.addRow("Tip clearance at the minor axis >=", self.tip)
        self.depth = self._spin(0.0, 5.0, 3, 0.0, " x module")
        self.depth.setToolTip("0: the verdict's threshold, half the tooth height")
        form.addRow("Meshing depth >= (0: half the tooth height)", self.depth)
        self.generations = QtGui.QSpinBox()
        self.generations.setRange(1, 500)
        self.generations.setValue(optimize.MAXITER)
        form.addRow("Generations:", self.generations)
        layout.addLayout(form)
        buttons = QtGui.QHBoxLayout()
        self.run_button = QtGui.QPushButton("Run")
        self.run_button.clicked.connect(self.run)
        self.apply_button = QtGui.QPushButton("Apply to the drive")
        self.apply_button.setEnabled(False)
        self.apply_button.clicked.connect(self.apply)
        buttons.addWidget(self.run_button)
        buttons.addWidget(self.apply_button)
        layout.addLayout(buttons)
        self.message = QtGui.QLabel(error or "")
        self.message.setWordWrap(True)
        layout.addWidget(self.message)
        self.plot = PlotWidget(size=(8, 4.2))
        layout.addWidget(self.plot)
        self.plot.draw(_placeholder, "Run to see the goal and the best design, generation by generation")

    @staticmethod
    def _spin(lo, hi, decimals, value, suffix):
        spin = QtGui.QDoubleSpinBox()
        spin.setRange(lo, hi)
        spin.setDecimals(decimals)
        spin.setSingleStep(10 ** -decimals * 10)
        spin.setValue(value)
        spin.setSuffix(suffix)
        return spin

    def problem(self):
        from ..core import optimize
        return optimize.Problem(self.base, [(k, None, None) for k, c in self.checks.items() if c.isChecked()],
                                goal=self.goal.currentData(), min_clearance=self.clearance.value(),
                                tip_clearance=self.tip.value(), depth=self.depth.value() or None)

    def run(self):
        from ..core import optimize
        if self.base is None:
            return False
        best = _on_pool(self, "Optimising", lambda runner, work: optimize.optimize(
            self.problem(), runner, work.message, work.cancelled, maxiter=self.generations.value()),
            "cancelled before a design was evaluated")
        if best is None:
            return False
        self.best, problem = best, best.problem
        ok = optimize.feasible(self.best)
        goal = optimize.GOALS[problem.goal]
        start, end = self.best.goal_value(self.best.start_row), self.best.goal_value(self.best.best_row)
        lines = [f"{self.best.evaluations} designs in {self.best.seconds:.1f} s ({self.best.status}); "
                 f"{optimize.FIGURE_WORDS[goal[0]]}: {_num(start)} -> {_num(end)} {goal[2]}; "
                 f"verdict {self.best.best_row['summary']}"]
        lines += [f"{study.label(self.base, k)}: {v:.6g}" for k, v in zip(problem.keys, self.best.candidates[0][0])]
        if not ok:
            lines.insert(0, "no design met the constraints: nothing to apply")
        self.message.setText("\n".join(lines))
        self.apply_button.setEnabled(ok)
        from ..report import study_plots
        self.plot.draw(study_plots.draw_convergence, self.best)
        return ok

    def apply(self):
        """The best design onto the drive, one undo step, then one recompute."""
        if self.best is None:
            return False
        changed = schema.apply(self.obj, schema.properties_from_design(self.best.best), "Apply optimised tooth")
        self.message.setText(f"Applied to {self.obj.Label}: " + (", ".join(changed) or "nothing changed")
                             + f"; its verdict now: {self.obj.Verdict}. Edit > Undo gives the drive back.")
        self.apply_button.setEnabled(False)
        return True


def _placeholder(fig, text):
    """An empty figure that says what will be drawn there."""
    fig.text(0.5, 0.5, text, ha="center", va="center", color="0.45", fontsize=10)


def _num(v):
    return "-" if v is None else f"{v:.4g}"


class MeshingAnimation(QtGui.QDialog):
    """Steps the wave-generator angle: the deformed flexspline (shaded teeth; a cup's or
    hat's coned tube and open end) and the wave generator move in the 3D view, the
    circular spline stays fixed. The solid bodies are hidden while it runs; the scene
    (:mod:`.meshing_scene`) moves the points of fixed coin face sets per frame."""

    def __init__(self, obj, parent=None):
        super().__init__(parent or Gui.getMainWindow())
        from pivy import coin
        from ..cad import bodies
        from . import meshing_scene as scene

        self.obj = obj
        self.setWindowTitle("Meshing animation")
        self.result = obj.Proxy.result(obj)
        d = self.result.design
        race = d.bore_offset
        width = feature.built_width(obj, d)
        wall = d.wall
        self.geometry = scene.Geometry(d, obj.Proxy.tooth_curve(self.result), race, width, wall)
        self.bore = bodies.CAM_BORE * d.r_m
        self.root = coin.SoSeparator()
        self.root.addChild(self._placement(coin))
        self.ring = scene.ShadedSet(coin, self.root, (0.85, 0.45, 0.1), self.geometry.ring_faces())
        self.tube = (scene.ShadedSet(coin, self.root, (0.85, 0.55, 0.25), self.geometry.tube_faces())
                     if self.geometry.tube else None)
        self.cam = scene.ShadedSet(coin, self.root, (0.25, 0.45, 0.75), self.geometry.round_faces())
        Gui.ActiveDocument.ActiveView.getSceneGraph().addChild(self.root)
        self.hidden = []
        for prop in ("FlexsplineBody", "WaveGeneratorBody"):
            child = children.body(obj, prop)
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
        self.readout = QtGui.QLabel("")
        layout.addWidget(self.readout)
        self.timer = QtCore.QTimer(self)
        self.timer.timeout.connect(self.step)
        self.angle = 0.0
        self.show_angle(0.0)
        self._corner()

    def _corner(self):
        """Sit in the main window's lower left corner, off the model in the middle of
        the 3D view."""
        main = Gui.getMainWindow()
        if main is None:
            return
        frame = main.frameGeometry()
        hint = self.sizeHint()
        self.move(frame.left() + 40, frame.bottom() - hint.height() - 80)

    def _placement(self, coin):
        t = coin.SoTransform()
        pl = self.obj.Placement
        t.translation = tuple(pl.Base)
        q = pl.Rotation.Q
        t.rotation = coin.SbRotation(q[0], q[1], q[2], q[3])
        return t

    def show_angle(self, angle):
        self.angle = angle
        self.readout.setText(f"wave generator at {angle:.1f}° (its major axis, clockwise from +Y); "
                             f"flexspline turned {output_turn(self.result.design, angle):+.3f}° "
                             "(right hand about +Z, circular spline fixed)")
        ring, tube = self.geometry.flexspline(angle)
        self.ring.move(ring)
        if self.tube is not None:
            self.tube.move(tube)
        self.cam.move(self.geometry.wave_generator(angle, self.bore))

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
    """Export by extension (cad.exports): .dxf/.svg/.csv the bore, .step/.stl the
    circular spline. A file that cannot be written is one line in the Report view and a
    message box, no traceback; returns the path, or None. The status bar says what is
    written (a STEP or STL of a large drive takes a few seconds)."""
    bar = Gui.getMainWindow().statusBar()
    bar.showMessage(f"Exporting {obj.Label} to {path} ...")
    QtGui.QApplication.setOverrideCursor(QtCore.Qt.WaitCursor)
    try:
        done = exports.export(obj, path)
        bar.showMessage(f"Exported {obj.Label} to {path}", 8000)
        return done
    except (DesignError, OSError) as exc:
        bar.clearMessage()
        text = f"{obj.Label}: {exc}"
        App.Console.PrintError(text + "\n")
        box = QtGui.QMessageBox(QtGui.QMessageBox.Warning, "Export harmonic drive", text, QtGui.QMessageBox.Ok,
                                Gui.getMainWindow())
        box.setAttribute(QtCore.Qt.WA_DeleteOnClose)
        box.open()  # window-modal, without blocking the caller (a macro, a script)
        return None
    finally:
        QtGui.QApplication.restoreOverrideCursor()
