"""Task panel of the Harmonic Drive, laid out for FreeCAD's narrow task dock.

The panel is a list of task boxes (FreeCAD collapses each by its title): first the
verdict (good / warnings / fails with its findings in words), the figures and a
compact live preview of the tooth space, then the gear fields, the tooth, the body,
and last the clearances, fit and engine settings. Labels wrap above their fields when
the dock is narrow. Every field is checked on its own as it is typed (each bad one
marked, the messages name the labels on screen), then the design as a whole; the
preview recomputes, debounced, and says when it shows the last valid design.

Numbers: a decimal comma is a decimal point (never a thousands separator). Enter
checks the fields and refreshes the preview; OK applies every changed property in one
undo step (cad.schema.apply), Cancel leaves the drive as it was.
"""
import html
import os
import re

import FreeCAD as App
import FreeCADGui as Gui
from PySide import QtCore, QtGui

from ..cad import schema
from ..cad.schema import design_properties
from ..cad.schema import value as property_value
from ..core import Design, DesignError, run_design
from ..core.teeth import FORMS
from ..report import plots
from .plotwidget import PlotWidget

#: quiet time after the last edit before the preview recomputes (ms)
DEBOUNCE_MS = 60
#: the task boxes after the verdict, in order, and the property groups each holds
BOXES = [("Gear", ("Gear",)), ("Tooth", ("Tooth",)), ("Body", ("Body", "Flexspline body", "Coning")),
         ("Clearances, fit and engine", ("Engine",))]
#: the width the task dock gives a panel on FreeCAD's default layout (px)
DOCK_WIDTH = 240
BAD = "background-color: #ffd6d6;"
VERDICT_COLOURS = {"good": "#1b7f3b", "warnings": "#b36b00", "fails": "#b00020"}
FORM_WORDS = {"double_arc": "double circular arc", "tri_arc": "three circular arcs", "involute": "involute",
              "s_tooth": "S-tooth (Ishikawa)", "custom": "custom: points, a file or a sketch"}


class DecimalFilter(QtCore.QObject):
    """Enter refreshes instead of closing the panel; a typed ',' is a decimal point."""

    def __init__(self, panel):
        super().__init__()
        self.panel = panel

    def eventFilter(self, watched, event):
        if event.type() == QtCore.QEvent.KeyPress:
            if event.key() in (QtCore.Qt.Key_Return, QtCore.Qt.Key_Enter):
                self.panel.refresh()
                return True
            if event.text() == ",":
                edit = watched if isinstance(watched, QtGui.QLineEdit) else watched.findChild(QtGui.QLineEdit)
                if edit is not None:
                    edit.insert(".")
                    return True
        return False


class Section(QtGui.QWidget):
    """A titled part of the panel that folds by its header (an arrow button); its rows
    are in ``body`` (``layout()`` gives the rows' form layout)."""

    def __init__(self, title, refit):
        super().__init__()
        self.setWindowTitle(title)
        self.refit = refit
        self.header = QtGui.QToolButton()
        self.header.setText(title)
        self.header.setCheckable(True)
        self.header.setChecked(True)
        self.header.setToolButtonStyle(QtCore.Qt.ToolButtonTextBesideIcon)
        self.header.setArrowType(QtCore.Qt.DownArrow)
        self.header.setStyleSheet("QToolButton { border: none; font-weight: bold; }")
        self.header.toggled.connect(self.set_open)
        self.body = QtGui.QWidget()
        box = QtGui.QVBoxLayout(self)
        box.setContentsMargins(0, 2, 0, 2)
        box.setSpacing(0)
        box.addWidget(self.header)
        box.addWidget(self.body)

    def layout(self):
        return self.body.layout()

    def is_open(self):
        return self.header.isChecked()

    def set_open(self, on):
        if self.header.isChecked() != on:
            self.header.setChecked(on)  # comes back here through toggled
            return
        self.header.setArrowType(QtCore.Qt.DownArrow if on else QtCore.Qt.RightArrow)
        self.body.setVisible(on)
        self.refit()


class HarmonicDriveTaskPanel:
    def __init__(self, obj):
        self.obj = obj
        self.fields = {}      # property name -> (widget, param, path)
        self.filter = DecimalFilter(self)
        self.summary = self._box("Verdict and preview")
        top = self.summary.layout()
        self.verdict = QtGui.QLabel("")
        self.verdict.setWordWrap(True)
        self.verdict.setTextFormat(QtCore.Qt.RichText)
        self.message = QtGui.QLabel("")
        self.message.setWordWrap(True)
        self.message.setStyleSheet("color: #b00020;")
        self.figures = QtGui.QLabel("")
        self.figures.setWordWrap(True)
        self.preview_note = QtGui.QLabel("")
        self.preview_note.setWordWrap(True)
        self.preview_note.setStyleSheet("color: #666666;")
        self.preview = PlotWidget(self.summary, size=(2.6, 1.9), toolbar=False)
        self.preview.setMinimumHeight(170)
        for w in (self.verdict, self.message, self.figures, self.preview_note, self.preview):
            top.addRow(w)
        boxes = {title: self._box(title) for title, _ in BOXES}
        where = {group: title for title, groups in BOXES for group in groups}
        self.tooth_form = QtGui.QComboBox()
        for form in FORMS:
            self.tooth_form.addItem(FORM_WORDS.get(form, form), form)
        self.tooth_form.setCurrentIndex(list(FORMS).index(obj.ToothForm))
        boxes["Tooth"].layout().addRow("Tooth form", self.tooth_form)
        self.tooth_boxes = {}
        for name, param, group, path in design_properties():
            if path[0] == "tooth":
                box = self.tooth_boxes.get(path[1])
                if box is None:
                    box = self.tooth_boxes[path[1]] = QtGui.QWidget()
                    self._form_layout(box)
                    boxes["Tooth"].layout().addRow(box)
                layout = box.layout()
            else:
                layout = boxes[where.get(group, BOXES[-1][0])].layout()
            widget = self._widget(param, property_value(obj, name))
            widget.setToolTip(f"{param.doc} ({param.range_text()})")
            label = QtGui.QLabel(param.label())  # words and unit; the tooltip has the whole rule
            label.setWordWrap(True)
            label.setToolTip(f"{name}: {param.doc} ({param.range_text()})")
            layout.addRow(label, widget)
            self.fields[name] = (widget, param, path)
        self._custom_inputs(boxes["Tooth"].layout())
        self.sections = [self.summary] + [boxes[title] for title, _ in BOXES]
        self.form = QtGui.QWidget()
        self.form.setWindowTitle("Harmonic drive")
        outer = QtGui.QVBoxLayout(self.form)
        outer.setContentsMargins(0, 0, 0, 0)
        for section in self.sections:
            outer.addWidget(section)
        outer.addStretch(1)
        boxes[BOXES[-1][0]].set_open(False)  # the engine's settings: open them when needed
        self.timer = QtCore.QTimer()
        self.timer.setSingleShot(True)
        self.timer.timeout.connect(self.refresh)
        self.tooth_form.currentIndexChanged.connect(lambda *_: self._form_changed(self.form_name()))
        self.valid = True
        self.last_result = None
        self._form_changed(obj.ToothForm)

    # ---- layout -------------------------------------------------------------------------
    @staticmethod
    def _form_layout(widget):
        layout = QtGui.QFormLayout(widget)
        layout.setRowWrapPolicy(QtGui.QFormLayout.WrapLongRows)  # labels above their fields when narrow
        layout.setFieldGrowthPolicy(QtGui.QFormLayout.AllNonFixedFieldsGrow)
        layout.setContentsMargins(4, 4, 4, 4)
        return layout

    def fit_heights(self):
        """The panel as tall as its open sections' rows at the dock's width (the task
        view then scrolls instead of squeezing the rows)."""
        if not isinstance(getattr(self, "form", None), QtGui.QWidget):
            return
        need = 0
        for section in self.sections:
            need += section.header.sizeHint().height() + 6
            if section.is_open():
                layout = section.layout()
                layout.activate()
                rows = layout.sizeHint().height()
                if layout.hasHeightForWidth():
                    rows = max(rows, layout.heightForWidth(DOCK_WIDTH - 24))
                section.body.setMinimumHeight(rows)
                need += rows
        self.form.setMinimumHeight(need)

    def _box(self, title):
        box = Section(title, self.fit_heights)
        self._form_layout(box.body)
        return box

    def _custom_inputs(self, layout):
        """The custom tooth's points: a file (.csv, .json, .dxf) with a chooser, or a
        sketch of the document (its XY the pitch frame), or inline points kept as they are."""
        self.custom_box = QtGui.QWidget()
        inner = self._form_layout(self.custom_box)
        row = QtGui.QHBoxLayout()
        self.custom_file = QtGui.QLineEdit(self.obj.CustomPoints or "")
        self.custom_file.setPlaceholderText("points file (.csv, .json, .dxf)")
        browse = QtGui.QPushButton("Browse…")
        browse.clicked.connect(self.choose_points_file)
        row.addWidget(self.custom_file)
        row.addWidget(browse)
        inner.addRow("Points file", row)
        self.custom_sketch = QtGui.QComboBox()
        self.custom_sketch.addItem("(none: the file or the inline points)", "")
        for o in self.obj.Document.Objects:
            if o.TypeId == "Sketcher::SketchObject" and o.Name != getattr(self.obj, "ToothSpaceSketch", ""):
                self.custom_sketch.addItem(o.Label, o.Name)
        current = self.obj.CustomSketch.Name if self.obj.CustomSketch is not None else ""
        self.custom_sketch.setCurrentIndex(max(0, self.custom_sketch.findData(current)))
        inner.addRow("Or a sketch", self.custom_sketch)
        self.custom_mirror = QtGui.QCheckBox("the points are one half of a symmetric tooth")
        self.custom_mirror.setChecked(bool(self.obj.CustomMirror))
        inner.addRow(self.custom_mirror)
        for w in (self.custom_file,):
            w.textChanged.connect(self.changed)
        self.custom_sketch.currentIndexChanged.connect(self.changed)
        self.custom_mirror.toggled.connect(self.changed)
        layout.addRow(self.custom_box)

    def choose_points_file(self, path=None):
        """A points file from a file dialog (or ``path``, for scripts)."""
        if path is None:
            start = os.path.dirname(self.custom_file.text()) or os.path.dirname(self.obj.Document.FileName or "")
            path, _ = QtGui.QFileDialog.getOpenFileName(Gui.getMainWindow(), "Tooth outline", start,
                                                        "Tooth outline (*.csv *.json *.dxf)")
        if path:
            self.custom_file.setText(path)
        return path

    # ---- fields -----------------------------------------------------------------------
    def _widget(self, param, value):
        if param.choices:
            w = QtGui.QComboBox()
            w.addItems(list(param.choices))
            w.setCurrentText(str(value))
            w.currentTextChanged.connect(self.changed)
        elif param.kind is int:
            w = QtGui.QSpinBox()
            w.setRange(-10 ** 9, 10 ** 9)  # the range is checked and named, never clamped
            w.setValue(int(value))
            w.valueChanged.connect(self.changed)
        elif param.unit in ("mm", "deg"):
            w = Gui.UiLoader().createWidget("Gui::QuantitySpinBox")
            w.setProperty("unit", param.unit)
            w.setProperty("minimum", -1e9)
            w.setProperty("maximum", 1e9)
            w.setProperty("decimals", 6)
            w.setProperty("rawValue", float(value))
            w.valueChanged.connect(self.changed)
        else:
            w = QtGui.QDoubleSpinBox()
            w.setLocale(QtCore.QLocale.c())  # '.' the decimal point; ',' becomes one (DecimalFilter)
            w.setDecimals(6)
            w.setRange(-1e9, 1e9)
            w.setValue(float(value))
            w.valueChanged.connect(self.changed)
        w.installEventFilter(self.filter)
        edit = w.findChild(QtGui.QLineEdit)
        if edit is not None:
            edit.installEventFilter(self.filter)
        return w

    @staticmethod
    def _read(widget, param):
        if param.choices:
            return widget.currentText()
        if param.kind is int:
            return widget.value()
        if param.unit in ("mm", "deg"):
            return float(widget.property("rawValue"))
        return widget.value()

    def set_field(self, name, value):
        """Set a field as if the user typed it (used by scripts and tests)."""
        widget, param, _ = self.fields[name]
        if param.choices:
            widget.setCurrentText(str(value))
        elif param.unit in ("mm", "deg"):
            widget.setProperty("rawValue", float(value))
            self.changed()
        else:
            widget.setValue(value)

    def type_into(self, name, text):
        """Type ``text`` into a field key by key (scripts and tests: the decimal comma)."""
        widget, _, _ = self.fields[name]
        edit = widget.findChild(QtGui.QLineEdit)
        edit.selectAll()
        keys = {",": QtCore.Qt.Key_Comma, ".": QtCore.Qt.Key_Period, "-": QtCore.Qt.Key_Minus}
        for ch in text:
            key = keys.get(ch) or (QtCore.Qt.Key_0 + int(ch) if ch.isdigit() else QtCore.Qt.Key_Space)
            for kind in (QtCore.QEvent.KeyPress, QtCore.QEvent.KeyRelease):
                QtGui.QApplication.sendEvent(edit, QtGui.QKeyEvent(kind, key, QtCore.Qt.NoModifier, ch))
        if hasattr(widget, "interpretText"):
            widget.interpretText()

    def container(self):
        """The dock widget that shows the panel's boxes (for pictures), or the first box."""
        for dock in Gui.getMainWindow().findChildren(QtGui.QDockWidget):
            if dock.isAncestorOf(self.summary):
                return dock
        return self.summary

    def form_name(self):
        return self.tooth_form.itemData(self.tooth_form.currentIndex())

    def chosen_sketch(self):
        """The sketch picked for a custom tooth, or None."""
        return self.obj.Document.getObject(self.custom_sketch.itemData(self.custom_sketch.currentIndex()) or "")

    def design_dict(self):
        form = self.form_name()
        data = schema.design_of(lambda name: self._read(*self.fields[name][:2]), form)
        tooth = data["tooth"]
        if form == "custom":
            sketch = self.chosen_sketch()
            if sketch is not None:
                from ..cad.toothsketch import sketch_points
                tooth["points"] = sketch_points(sketch)
            elif self.custom_file.text():
                tooth["file"] = self.custom_file.text()
                if self.custom_mirror.isChecked():
                    tooth["mirror"] = True
            else:
                tooth.update({k: v for k, v in self.obj.Proxy.design_dict(self.obj)["tooth"].items()
                              if k in ("points", "mirror")})
        return data

    def custom_properties(self):
        """The custom tooth's inputs as properties (applied with the rest on OK)."""
        if self.form_name() != "custom":
            return {}
        out = {"CustomSketch": self.chosen_sketch(), "CustomPoints": self.custom_file.text(),
               "CustomMirror": self.custom_mirror.isChecked()}
        if self.custom_file.text():
            out["CustomPointList"] = []  # the file replaces inline points
        return out

    def _form_changed(self, form):
        for name, box in self.tooth_boxes.items():
            box.setVisible(name == form)
        self.custom_box.setVisible(form == "custom")
        self.fit_heights()
        self.changed()

    # ---- validation and preview ---------------------------------------------------------
    def changed(self, *args):
        self.timer.start(DEBOUNCE_MS)

    def field_errors(self):
        """{property name: message} of every field that is bad on its own (its range)."""
        form = self.form_name()
        bad = {}
        for name, (widget, param, path) in self.fields.items():
            if path[0] == "tooth" and path[1] != form:
                continue
            try:
                param.check(self._read(widget, param))
            except DesignError as exc:
                bad[name] = f"{param.words()}: {str(exc).split(': ', 1)[1]}"
        return bad

    def in_words(self, exc):
        """The engine's message with the key replaced by the label on screen."""
        text = str(exc)
        for name, (_, param, path) in self.fields.items():
            key = schema.key_of(path)
            if exc.parameter == key:
                text = f"{param.words()}: {text.split(': ', 1)[1]}"
            text = re.sub(rf"(?<![\w.]){re.escape(key)}(?![\w])", param.words(), text)
        return text

    def _mark(self, names):
        for name, (widget, _, _) in self.fields.items():
            widget.setStyleSheet(BAD if name in names else "")

    def refresh(self):
        """Check every field, then the design, and recompute the preview now."""
        self.timer.stop()
        bad = self.field_errors()
        if bad:
            return self._invalid(bad, list(bad.values()))
        try:
            design = Design.from_dict(self.design_dict())
            result = run_design(design)
        except DesignError as exc:
            names = [n for n, (_, _, path) in self.fields.items() if schema.key_of(path) == exc.parameter]
            return self._invalid(names, [self.in_words(exc)])
        self.valid = True
        self.message.setText("")
        self._mark(())
        self.last_result = result
        self._show(result)
        self.preview_note.setText("")
        self.fit_heights()
        return True

    def _invalid(self, names, messages):
        self.valid = False
        self.message.setText("\n".join(messages))
        self._mark(names)
        self.preview_note.setText("The preview shows the last valid design." if self.last_result is not None
                                  else "No valid design yet: nothing to preview.")
        self.fit_heights()
        return False

    def _show(self, result):
        f = result.figures
        verdict = result.verdict()
        colour = VERDICT_COLOURS.get(verdict.overall, "#000000")
        items = "".join(f"<li>{html.escape(finding.text)}</li>" for finding in verdict.findings)
        self.verdict.setText(f"<b style='color:{colour}'>Verdict: {verdict.overall}</b>"
                             + (f"<ul style='margin-left:-20px'>{items}</ul>" if items else
                                "<br>every figure within its threshold"))
        right = f["flanks"]["right"]
        self.figures.setText(
            f"meshing depth {f['meshing_depth'] * 1e3:.1f} µm; {right['teeth_in_contact']:.1f} tooth pairs in contact "
            f"per flank (wave-generator angle {right['contact_range_deg'][0]:.1f}° to "
            f"{right['contact_range_deg'][1]:.1f}°); smallest clearance {f['min_clearance'] * 1e3:.3f} µm; "
            f"meshing-out gap {f['max_meshing_out_gap'] * 1e3:.1f} µm; fitted flank within "
            f"{f['fit_max_deviation'] * 1e3:.3f} µm")
        self.preview.draw(plots.draw_preview, result)

    # ---- task dialog interface ---------------------------------------------------------------
    def getStandardButtons(self):
        return int(QtGui.QDialogButtonBox.Ok | QtGui.QDialogButtonBox.Cancel)

    def accept(self):
        if not self.refresh():
            return False  # a bad value is never applied; the panel stays open
        props = schema.properties_from_design(self.design_dict())
        if self.form_name() == "custom":  # the inputs as chosen, not the points read from them
            for name in schema.CUSTOM:
                props.pop(name, None)
            props.update(self.custom_properties())
        schema.apply(self.obj, props, "Edit harmonic drive")
        Gui.ActiveDocument.resetEdit()
        Gui.Control.closeDialog()
        return True

    def reject(self):
        Gui.ActiveDocument.resetEdit()
        Gui.Control.closeDialog()
        return True


def open_panel(obj):
    panel = HarmonicDriveTaskPanel(obj)
    Gui.Control.showDialog(panel)
    panel.refresh()
    return panel


__all__ = ["HarmonicDriveTaskPanel", "open_panel", "App"]
