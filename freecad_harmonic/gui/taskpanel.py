"""Task panel of the Harmonic Drive: grouped, unit-aware fields, inline validation and a
live preview of the envelope, debounced so that typing never stalls.

Nothing is applied until OK, which sets every changed property in one undo
transaction; Cancel leaves the object as it was.
"""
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


class HarmonicDriveTaskPanel:
    def __init__(self, obj):
        self.obj = obj
        self.fields = {}      # property name -> (widget, param, path)
        self.form = QtGui.QWidget()
        self.form.setWindowTitle("Harmonic drive")
        outer = QtGui.QVBoxLayout(self.form)
        groups = {}
        self.tooth_boxes = {}
        self.tooth_form = QtGui.QComboBox()
        self.tooth_form.addItems(list(FORMS))
        self.tooth_form.setCurrentText(obj.ToothForm)
        for name, param, group, path in design_properties():
            if path[0] == "tooth":
                box = self.tooth_boxes.get(path[1])
                if box is None:
                    box = self.tooth_boxes[path[1]] = QtGui.QGroupBox(f"Tooth: {path[1]}")
                    QtGui.QFormLayout(box)
                layout = box.layout()
            else:
                if group not in groups:
                    gbox = QtGui.QGroupBox(group)
                    QtGui.QFormLayout(gbox)
                    groups[group] = gbox
                    outer.addWidget(gbox)
                layout = groups[group].layout()
            widget = self._widget(param, property_value(obj, name))
            widget.setToolTip(f"{param.doc} ({param.range_text()})")
            row = QtGui.QLabel(param.label())  # words and unit; the tooltip has the whole rule
            row.setToolTip(f"{name}: {param.doc} ({param.range_text()})")
            layout.addRow(row, widget)
            self.fields[name] = (widget, param, path)
        tbox = QtGui.QGroupBox("Tooth")
        tl = QtGui.QVBoxLayout(tbox)
        tl.addWidget(self.tooth_form)
        for box in self.tooth_boxes.values():
            tl.addWidget(box)
        outer.addWidget(tbox)
        self.message = QtGui.QLabel("")
        self.message.setWordWrap(True)
        self.message.setStyleSheet("color: #b00020;")
        outer.addWidget(self.message)
        self.figures = QtGui.QLabel("")
        self.figures.setWordWrap(True)
        outer.addWidget(self.figures)
        self.preview = PlotWidget(self.form, size=(6, 3.6), toolbar=False)
        self.preview.setMinimumHeight(300)
        outer.addWidget(self.preview)
        self.timer = QtCore.QTimer()
        self.timer.setSingleShot(True)
        self.timer.timeout.connect(self.refresh)
        self.tooth_form.currentTextChanged.connect(self._form_changed)
        self.valid = True
        self.last_result = None
        self._form_changed(obj.ToothForm)
        self.form.setMinimumHeight(outer.sizeHint().height())  # the task view scrolls

    # ---- fields -----------------------------------------------------------------------
    def _widget(self, param, value):
        if param.choices:
            w = QtGui.QComboBox()
            w.addItems(list(param.choices))
            w.setCurrentText(str(value))
            w.currentTextChanged.connect(self.changed)
        elif param.kind is int:
            w = QtGui.QSpinBox()
            w.setRange(int(param.low if param.low is not None else -10 ** 6), int(param.high or 10 ** 6))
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
            w.setDecimals(6)
            w.setRange(-1e9, 1e9)
            w.setValue(float(value))
            w.valueChanged.connect(self.changed)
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

    def design_dict(self):
        data, tooth = {}, {"form": self.tooth_form.currentText()}
        for name, (widget, param, path) in self.fields.items():
            if path[0] == "tooth":
                if path[1] == tooth["form"]:
                    tooth[path[2]] = self._read(widget, param)
            else:
                data[path[0]] = self._read(widget, param)
        if tooth["form"] == "custom":
            tooth.update({k: v for k, v in self.obj.Proxy.design_dict(self.obj)["tooth"].items()
                          if k in ("points", "file")})
        data["tooth"] = tooth
        return data

    def _form_changed(self, form):
        for name, box in self.tooth_boxes.items():
            box.setVisible(name == form)
        self.changed()

    # ---- validation and preview ---------------------------------------------------------
    def changed(self, *args):
        self.timer.start(DEBOUNCE_MS)

    def _mark(self, parameter):
        """Colour the field the engine's message names (JSON key, e.g. tooth.r1)."""
        for widget, _, path in self.fields.values():
            key = "tooth." + path[2] if path[0] == "tooth" else path[0]
            widget.setStyleSheet("background-color: #ffd6d6;" if key == parameter else "")

    def refresh(self):
        """Validate and recompute the preview now."""
        self.timer.stop()
        try:
            design = Design.from_dict(self.design_dict())
            result = run_design(design)
        except DesignError as exc:
            self.valid = False
            self.message.setText(str(exc))
            self._mark(exc.parameter)
            return False
        self.valid = True
        self.message.setText("")
        self._mark("")
        self.last_result = result
        f = result.figures
        right = f["flanks"]["right"]
        self.figures.setText(
            f"meshing depth {f['meshing_depth'] * 1e3:.1f} µm, contact phi {right['contact_range_deg'][0]:.2f}.."
            f"{right['contact_range_deg'][1]:.2f} deg ({right['teeth_in_contact']:.1f} pairs/flank), "
            f"min clearance {f['min_clearance'] * 1e3:.3f} µm, meshing-out gap "
            f"{f['max_meshing_out_gap'] * 1e3:.1f} µm, fit {f['fit_max_deviation'] * 1e3:.3f} µm")
        self.preview.draw(plots.draw_preview, result)
        return True

    # ---- task dialog interface ---------------------------------------------------------------
    def getStandardButtons(self):
        return int(QtGui.QDialogButtonBox.Ok | QtGui.QDialogButtonBox.Cancel)

    def accept(self):
        if not self.refresh():
            return False  # a bad value is never applied; the panel stays open
        schema.apply(self.obj, schema.properties_from_design(self.design_dict()), "Edit harmonic drive")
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
