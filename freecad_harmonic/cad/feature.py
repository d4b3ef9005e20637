"""The parametric ``HarmonicDrive`` feature (Part::FeaturePython).

Its properties are those of :mod:`.schema` (one table, generated from the engine's
parameters for the design keys). Recompute: engine (cached on the design)
-> fitted B-splines built from poles, knots and degree -> the child sketch of one
tooth space -> the circular-spline solid. Results are read-only outputs.

Bad input: the engine's one-line message goes to the report view (no traceback), the
Status says "error: ..." and the tree its error icon, and the last good shape stays.
"""
import dataclasses
import hashlib
import json
import math
import os

import FreeCAD as App
import Part

from ..core import Design, DesignError, bodydims, flexspline, load, pancake, ratings, rims, run_design
from ..core.design import face_width
from ..core.flexspline import output_turn
from ..core.kinematics import CAMS, ROLLING, wave_generator
from ..core.pipeline import band_line
from ..core.thinring import ANGLED
from . import bodies, flexbody, hooks, interference, schema, shapes
from .children import adopt_all, body, set_body
from .toothsketch import sketch_points, update_sketch
from .schema import BODY_DIMENSIONS, BODY_FRAMES, LOAD_OUTPUTS, LOAD_TORQUE, OUTPUTS, PIN_OUTPUTS, value


def _pin_figure(pins, path):
    """The figure at ``path`` (keys into a figures dict, e.g. core.pins.figures), 0
    where there is none."""
    value = pins
    for key in path:
        value = value.get(key) if isinstance(value, dict) else None
    return float(value) if value is not None else 0.0


#: design keys a ring body's engine result does not depend on (edits recompute only the solids)
RING_INDEPENDENT = ("face_width", "body_length", "relief")
#: the bearing's balls move no tooth: the engine result is cached without them, and
#: the load figures take the drive's own (with its own bearing thickness)
BALL_KEYS = ("bearing_balls", "ball_diameter")


def built_width(obj, design):
    """The face width the solids are built with (mm): FaceWidth, or for 0 the body
    type's proportion (core.design.face_width; the engine result may be cached from
    another face width, which does not change the mesh of a ring)."""
    return face_width(design.body_type, design.module, design.z_flex, value(obj, "FaceWidth"))


class HarmonicDrive:
    """Proxy of the Harmonic Drive feature. Never rename: files store this class path."""

    def __init__(self, obj):
        obj.Proxy = self
        self._ensure_properties(obj)

    # ---- properties ---------------------------------------------------------------
    def _ensure_properties(self, obj):
        """Add what is missing (idempotent, cad.schema): old files gain new properties
        on restore."""
        if "AttacherType" not in obj.PropertiesList and hasattr(obj, "addExtension"):
            try:
                obj.addExtension("Part::AttachExtensionPython")
            except Exception:  # already attached or not available on this build
                pass
        added = schema.ensure(obj)
        if "NeutralLayer" in added and "Module" not in added:
            # a file from before the neutral layer came from the body: its e was NeutralOffset,
            # and so it stays (the verdict says how far the body's own neutral layer lies)
            obj.NeutralLayer = "offset"
        if "TipClearanceMajor" in obj.PropertiesList:  # files before 0.2 named the root clearance so
            obj.removeProperty("TipClearanceMajor")
        schema.show_form_properties(obj)

    def onChanged(self, obj, prop):
        if prop == "ToothForm" and "CustomPoints" in obj.PropertiesList:
            schema.show_form_properties(obj)
        if prop == "Placement":  # sketch and bodies follow the drive without a recompute
            for child in (body(obj, "FlexsplineBody"), body(obj, "WaveGeneratorBody"),
                          body(obj, "DynamicSplineBody"), body(obj, "ToothSpaceSketch")):
                if child is not None:
                    child.Placement = obj.Placement

    def onDocumentRestored(self, obj):
        self._ensure_properties(obj)

    # ---- persistence (0.20 uses __getstate__, 1.0 dumps) ---------------------------
    #: the proxy's own state: only a schema number (everything else is in properties);
    #: it must not be None, or FreeCAD 0.20 drops the proxy when the file is reopened
    SCHEMA = 1

    def dumps(self):
        return {"schema": self.SCHEMA}

    def loads(self, state):
        self.schema = state.get("schema", 0) if isinstance(state, dict) else 0

    __getstate__ = dumps
    __setstate__ = loads

    # ---- recompute ----------------------------------------------------------------
    def design_dict(self, obj):
        """The drive's design dict (cad.schema.design_dict)."""
        return schema.design_dict(obj, sketch_points)

    @staticmethod
    def body_design(obj, result):
        """The design the bodies are built with: the engine result's, with the drive's
        own BearingThickness (the engine result of a wave generator that is not a cam
        is cached without it: its bearing moves no tooth)."""
        d = result.design
        t_b = value(obj, "BearingThickness")
        return d if d.bearing_thickness == t_b else d.replace(bearing_thickness=t_b)

    def _bodies(self, obj, result):
        d = self.body_design(obj, result)
        wg = wave_generator(d)
        width = built_width(obj, d) * (2 if d.drive == "pancake" else 1)  # a pancake's ring spans both splines
        progress = self.progress(obj, d)
        own = getattr(obj, "BodyFrames", BODY_FRAMES[0]) == "own"
        if obj.ShowFlexspline:
            dims = body_dimensions(obj)
            inputs = (progress, obj.FlexsplineDeformed, width, dims, own)
            if not self._kept("_fs_built", result, *inputs):
                # the volume does not change with the angle (rigid teeth on the rim's offset
                # curve: measured 2e-14 apart at 0 and 10 deg): computed once per body
                same_body = self._kept("_fs_body", result, obj.FlexsplineDeformed, width, dims, own)
                shape, volume = self.flexspline_shape(obj, result, progress, obj.FlexsplineDeformed,
                                                      volume=not same_body)
                if volume is not None:
                    obj.FlexsplineVolume = volume
                    self._fs_body = (result, obj.FlexsplineDeformed, width, dims, own)
                if own:  # take the flexspline's own turn out: an assembly joint gives it back
                    turn = output_turn(d, value(obj, "WaveGeneratorAngle"))
                    m = App.Matrix()
                    m.rotateZ(math.radians(-turn))
                    shape.transformShape(m, True)  # copy: into the geometry, not a location
                set_body(obj, "FlexsplineBody", "Flexspline", shape)
                self._fs_built = (result, *inputs)
        if obj.ShowWaveGenerator:
            inputs = (0.0 if own else progress, width, d.bearing)
            if not self._kept("_wg_built", result, *inputs):
                shape = bodies.wave_generator(d, wg, width, 0.0 if own else progress)
                set_body(obj, "WaveGeneratorBody", "WaveGenerator", shape)
                self._wg_built = (result, *inputs)
        for child in (body(obj, "FlexsplineBody"), body(obj, "WaveGeneratorBody")):
            if child is not None and child.Placement != obj.Placement:  # an unchanged body stays untouched
                child.Placement = obj.Placement

    def flexspline_shape(self, obj, result, progress=0.0, deformed=False, volume=True):
        """The flexspline body (ring, cup or hat) and its volume (mm^3; None unless
        ``volume``) at wave-generator progress s (rad), deformed or round as made (the
        defaults: the part a drawing shows)."""
        d = self.body_design(obj, result)
        width = built_width(obj, d) * (2 if d.drive == "pancake" else 1)
        if d.body_type == "ring":
            shape = bodies.flexspline(d, wave_generator(d), self.tooth_curve(result), width, progress, deformed)
            return shape, shapes.prism_volume(shape, width) if volume else None
        dims = flexbody.dimensions(d, **body_dimensions(obj)._asdict())
        shape = flexbody.flexspline_body(d, result, result.figures.get("sections"),
                                         lambda o: self.curve_of(result, o), progress, deformed, dims)
        return shape, shape.Volume if volume else None

    def _dynamic_spline(self, obj, result, outer):
        """A pancake drive's dynamic spline (core.pancake): Z_F teeth cut by its own
        envelope, beside the circular spline (z from b to 2 b), turned with the
        flexspline's output at WaveGeneratorAngle (BodyFrames 'own': unturned)."""
        d = result.design
        if d.drive != "pancake":
            child = body(obj, "DynamicSplineBody")
            if child is not None:  # no longer a pancake drive
                obj.Document.removeObject(child.Name)
                obj.DynamicSplineBody = ""
            return
        width = built_width(obj, d)
        own = getattr(obj, "BodyFrames", BODY_FRAMES[0]) == "own"
        turn = 0.0 if own else output_turn(d, value(obj, "WaveGeneratorAngle"))
        if self._kept("_ds_built", result, width, outer, turn):
            return
        shape = self.dynamic_local(obj, result, outer)
        m = App.Matrix()
        m.rotateZ(math.radians(turn))
        m.move(App.Vector(0, 0, width))
        shape = shape.transformed(m, True)
        child = set_body(obj, "DynamicSplineBody", "DynamicSpline", shape)
        child.Placement = obj.Placement
        self._ds_built = (result, width, outer, turn)

    @staticmethod
    def dynamic_local(obj, result, outer):
        """The dynamic spline's solid in its own frame (z from 0 to b, its tooth space 0 on +Y)."""
        d = result.design
        return shapes.circular_spline(result.dynamic.pieces, d.z_flex, outer, built_width(obj, d))

    @staticmethod
    def progress(obj, design):
        """Wave-generator progress s (rad) at WaveGeneratorAngle (core.flexspline.progress)."""
        return flexspline.progress(design, value(obj, "WaveGeneratorAngle"))

    def tooth_curve(self, result):
        """B-spline of the flexspline tooth (cached with the engine result)."""
        return self.curve_of(result, result.outline)

    def curve_of(self, result, outline):
        """B-spline of a tooth outline (the design's, or a relieved one), cached per
        engine result."""
        cache = getattr(self, "_curves", None)
        if cache is None or cache[0] is not result:
            cache = self._curves = (result, {})
        key = outline.tobytes()
        if key not in cache[1]:
            d = result.design
            cache[1][key] = bodies.tooth_curve(outline, 0.02 * d.module, d.r_m, d.module)
        return cache[1][key]

    def interference(self, obj, angles_deg=None):
        """Interference of the flexspline teeth (deformed; coned and relieved for a cup
        or hat) with the circular-spline solid, at each wave-generator angle (deg;
        default the three of CheckInterference): a list of interference.Interference."""
        result = self.result(obj)
        d = result.design
        if angles_deg is None:
            a = value(obj, "WaveGeneratorAngle")
            angles_deg = [a, a + 180.0 / d.z_circular, a + 45.0]
        local = obj.Shape.copy()
        local.Placement = App.Placement()
        win = interference.windows(local, 0.005 * d.module)
        return [interference.check(local, d, result, result.figures.get("sections"),
                                   lambda o: self.curve_of(result, o), a, win) for a in angles_deg]

    def dynamic_interference(self, obj, angles_deg):
        """Interference of the flexspline teeth with a pancake drive's dynamic spline, in
        the frame that turns with the flexspline, the major axis at each angle (deg)
        from the dynamic spline's tooth space 0."""
        result = self.result(obj)
        d = result.design
        outer = rims.check_outer(d, result.figures["circular_spline_root_radius"], value(obj, "OuterDiameter"))
        local = self.dynamic_local(obj, result, outer)
        win = interference.windows(local, 0.005 * d.module)
        view = pancake.view(d)
        return [interference.check(local, view, result.dynamic, None, lambda o: self.curve_of(result, o), a, win)
                for a in angles_deg]

    def _check_interference(self, obj):
        d = self.result(obj).design
        fixed = self.interference(obj)
        angles = [f.angle_deg for f in fixed]
        found = [("", f) for f in fixed]
        if d.drive == "pancake":
            found += [("dynamic spline: ", f) for f in self.dynamic_interference(obj, angles)]
        which, worst = max(found, key=lambda item: item[1].volume)
        obj.InterferenceVolume = worst.volume
        if worst.volume < interference.tolerance(d):
            both = " of both splines" if d.drive == "pancake" else ""
            obj.InterferenceAt = f"none{both} (at " + ", ".join(f"{a:g}" for a in angles) + " deg)"
        else:
            x, y, z = worst.where
            frame = "its own frame" if which else "drive frame"
            obj.InterferenceAt = (f"{which}{worst.volume:.4g} mm^3 at wave-generator angle {worst.angle_deg:g} deg, "
                                  f"near x = {x:.3f}, y = {y:.3f}, z = {z:.3f} mm ({frame})")

    def result(self, obj):
        """The engine result for the object's current design (cached on the design)."""
        data = self.design_dict(obj)
        keyed = dict(data)
        if data.get("body_type", "ring") == "ring":  # the ring's mesh is the same along its width
            for name in RING_INDEPENDENT:
                keyed.pop(name, None)
        if data.get("wave_generator") not in CAMS:  # the bearing moves the neutral curve of a cam only
            keyed.pop("bearing_thickness", None)
        for name in BALL_KEYS:
            keyed.pop(name, None)
        if data.get("wave_generator") not in ANGLED:
            keyed.pop("contact_angle", None)
        key = json.dumps(keyed, sort_keys=True) + _file_stamp(data)
        cache = getattr(self, "_cache", None)
        if cache and cache[0] == key:
            return cache[1]
        result = run_design(Design.from_dict(data))
        self._cache = (key, result)
        return result

    def _kept(self, slot, result, *inputs):
        """True when ``slot`` holds this engine result (the same object: results are not
        compared by value) and the same other inputs: what was built from them stands."""
        kept = getattr(self, slot, None)
        return kept is not None and kept[0] is result and kept[1:] == inputs

    @staticmethod
    def refuse(obj, text):
        """Bad input: one line in the Report view (``<label>: <parameter>: <why and the
        range>``), Status "error: ...", the last good shape kept. Not raised: FreeCAD
        would print the line with a traceback and a "Recompute failed!" box; the tree
        shows the error icon (gui.viewprovider)."""
        obj.Status = f"error: {text}"
        App.Console.PrintError(f"{obj.Label}: {text}\n")

    def execute(self, obj):
        try:
            result = self.result(obj)
        except DesignError as exc:
            return self.refuse(obj, str(exc))
        d = result.design
        try:
            outer = rims.check_outer(d, result.figures["circular_spline_root_radius"], value(obj, "OuterDiameter"))
            bodydims.check(d, **body_dimensions(obj)._asdict())
            if d.wave_generator not in ROLLING:
                bodies.bearing_thickness(self.body_design(obj, result))
            changes = self.load_changes(obj, result)
            if any(k in BALL_KEYS for k in changes):
                d.replace(**changes)  # refuses balls that do not fit
        except DesignError as exc:
            return self.refuse(obj, str(exc))
        note = update_sketch(obj, result)
        adopt_all(obj)
        width = built_width(obj, d)
        if not (self._kept("_cs", result, outer, width) and not obj.Shape.isNull()):  # else obj.Shape is it
            solid = shapes.circular_spline(result.pieces, d.z_circular, outer, width)
            volume = shapes.prism_volume(solid, width)  # exact, and faster than OCC's
            problem = shapes.solid_problem(solid, volume=volume)
            if problem:
                return self.refuse(obj, f"circular spline: {problem}; nothing was changed")
            obj.CircularSplineVolume = volume
            solid.Placement = obj.Placement
            obj.Shape = solid
            self._cs = (result, outer, width)
        self._dynamic_spline(obj, result, outer)
        self._bodies(obj, result)
        if obj.CheckInterference:
            self._check_interference(obj)
        f = result.figures
        for name, _, key, _ in OUTPUTS:
            setattr(obj, name, _pin_figure(f, key if isinstance(key, tuple) else (key,)))
        pin = f["workshop"].get("pins")
        for name, _, path, _ in PIN_OUTPUTS:
            setattr(obj, name, _pin_figure(pin, path))
        verdict = result.verdict()
        obj.Verdict = verdict.overall
        obj.Findings = [finding.text for finding in verdict.findings] or ["none: every figure within its threshold"]
        obj.TeethInContact = float(f["teeth_in_contact"])
        band = f.get("band")
        obj.OmegaBandMesh = (band_line(band) if band else
                             "not computed: OmegaBand is 0" if d.omega_band == 0 else
                             "not computed: a cup's or hat's sections take its place")
        load_note = self._load(obj, result, outer)
        note = "; ".join(n for n in (note, load_note) if n)
        obj.Status = "ok" + (f"; {note}" if note else "")

    @staticmethod
    def load_changes(obj, result):
        """{key: value} of the drive's own that the cached engine result may lack and the
        load figures need: a ring's FaceWidth, the bearing's thickness and balls."""
        d = result.design
        own = {"face_width": built_width(obj, d), "bearing_thickness": value(obj, "BearingThickness"),
               "bearing_balls": int(getattr(obj, "BearingBalls", d.bearing_balls)),
               "ball_diameter": value(obj, "BallDiameter") if hasattr(obj, "BallDiameter") else d.ball_diameter}
        return {k: v for k, v in own.items() if getattr(d, k) != v}

    def _load(self, obj, result, outer):
        """The load figures (LOAD_OUTPUTS) at LoadTorque; a note when they cannot be had."""
        torque = getattr(obj, "LoadTorque", LOAD_TORQUE)
        try:
            changes = self.load_changes(obj, result)
        except (DesignError, ValueError) as exc:
            changes = str(exc)
        inputs = (torque, outer, json.dumps(changes, sort_keys=True))
        if self._kept("_load_inputs", result, *inputs):
            return self._load_note  # the same mesh at the same torque: its figures are set already
        self._load_note = self._load_figures(obj, result, outer, torque)
        self._load_inputs = (result,) + inputs
        return self._load_note

    def _load_figures(self, obj, result, outer, torque):
        try:
            if not (math.isfinite(torque) and 0 <= torque <= 1e6):
                raise DesignError("LoadTorque", f"{torque!r}: allowed 0 to 1e6 N m")
            changes = self.load_changes(obj, result)
            if changes:  # a cached result of another FaceWidth or bearing
                result = dataclasses.replace(result, design=result.design.replace(**changes))
            mesh = ratings.mesh_of(result, outer_diameter=outer)
            rating = mesh.rating()
            _, forces = mesh.solve(torque * 1e3)
            stiffness = mesh.stiffness()
        except (DesignError, ValueError, FloatingPointError) as exc:
            for name, ftype, _ in LOAD_OUTPUTS:
                setattr(obj, name, "" if ftype.endswith("String") else ([] if ftype.endswith("List") else 0))
            return f"load: {exc}"
        obj.RatedTorque = (rating["rated_torque"] or 0.0) / 1e3
        obj.RatedTorqueLimit = rating["limited_by"] or f"none below {ratings.CEILING / 1e3:g} N m"
        obj.RatchetingTorque = (rating["ratcheting_torque"] or 0.0) / 1e3
        obj.TorsionalStiffness = (stiffness or 0.0) / 1e3
        obj.FatigueLimit = (rating["limits"].get("fatigue") or 0.0) / 1e3
        obj.LoadUnchecked = [f"{name}: {why}" for name, why in rating["unchecked"].items()]
        teeth = load.per_tooth(mesh.pairs, forces)  # a cup's sections summed: one force per tooth
        obj.LoadedPairs = int((teeth > 0).sum())
        obj.MaxToothForce = float(teeth.max())
        obj.MaxContactPressure = float(ratings.contact_pressure(result.design, mesh.pairs, forces).max())
        obj.ToothForces = [float(v) for v in teeth]
        return ""


def _file_stamp(data):
    """The content hash of a custom points file: the cache follows the file's content,
    not its name (an edited file updates the drive on the next recompute)."""
    path = data.get("tooth", {}).get("file")
    if not isinstance(path, str) or not os.path.isfile(path):
        return ""
    with open(path, "rb") as fh:
        return hashlib.sha256(fh.read()).hexdigest()


def body_dimensions(obj):
    """The cup and hat dimensions of the feature (flexbody keys; 0 = the proportion)."""
    return flexbody.Dims(**{key: value(obj, name) for name, _, key, _ in BODY_DIMENSIONS})


def make_harmonic_drive(doc=None, name="HarmonicDrive", **properties):
    """Create a Harmonic Drive feature in ``doc`` and return it.

    ``properties`` are FreeCAD property names and values, e.g. ``OmegaStar=1.2``.
    """
    doc = doc or App.ActiveDocument or App.newDocument()
    obj = doc.addObject("Part::FeaturePython", name)
    HarmonicDrive(obj)
    for hook in hooks.NEW_DRIVE:  # the GUI's view provider, when the GUI registered it
        hook(obj)
    for key, value in properties.items():
        setattr(obj, key, value)
    doc.recompute()
    return obj


__all__ = ["HarmonicDrive", "make_harmonic_drive", "Part"]
