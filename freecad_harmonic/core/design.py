"""The design of a strain wave gear: parameters, validation and derived values.

Lengths in mm, angles in degrees, clearances as multiples of the module m.

Derived values (radii of the pitch circles and of the neutral layer):
    r_F = m Z_F / 2, r_G = m Z_R / 2, r_m = r_F - e (e from the body, :mod:`.neutral`),
    w0 = omega* m,
    a = r_m + w0; ellipse: b solves 4 a E(1 - b^2/a^2) = 2 pi r_m (the neutral
    layer keeps its length); cosine: b = r_m - w0; ratio i = Z_F / (Z_R - Z_F).
"""
import math
import warnings
from dataclasses import field, make_dataclass

import numpy as np

from . import bearing, inputs, kinematics, neutral
from .errors import DesignError, DesignWarning  # noqa: F401  (DesignWarning is part of this API)
from .params import Param, check_all
from .teeth import DEFAULT_FORM, FORMS, SAMPLING, ToothContext, build_outline, custom

#: custom outlines of more points than this are simplified within SIMPLIFY m (the
#: engine's penetration limit is 2.5e-4 m: the simplification moves a flank by a
#: tenth of it at most, and the outline as given is checked exactly afterwards)
SIMPLIFY_ABOVE = 2000
SIMPLIFY = 2.5e-5

#: the window of omega* that the envelope-simulation literature recommends; outside
#: it the design is allowed but warned about
OMEGA_WINDOW = (0.8, 1.2)
#: the default fit tolerance is m / FIT_DIVISOR (0.5 µm at m = 0.2 mm)
FIT_DIVISOR = 400.0
#: an explicit fit tolerance, in multiples of m
FIT_TOLERANCE = (1e-4, 0.05)
WAVES = 2
#: the largest w0 / r_m accepted (Z_F = 20 at omega* = 2 is 0.2)
MAX_STRAIN = 0.25
#: the default radial thickness of the wave generator's bearing, t_b = BEARING d (d = m Z_F)
BEARING = 0.05
#: the default length of a cup or hat body: L = BODY_LENGTH d (d = m Z_F; common cups and
#: hats have L from 0.7 d to 1 d)
BODY_LENGTH = 0.8
#: the default face width b = FACE_WIDTH[body_type] d: a ring 0.25 d (10 mm at d = 40 mm); a
#: cup or hat 0.1 d, which keeps its front section within about 7 % of the design's omega*
#: at the default length (a section deformed more than that loses its flank contact,
#: see :mod:`.coning`)
FACE_WIDTH = {"ring": 0.25, "cup": 0.1, "hat": 0.1}
#: memory budget of the sampled family: positions x rays, each about 40 bytes in the
#: envelope's arrays (hits, forming segments and their temporaries): 1 GB
BYTES_PER_CELL = 40
MAX_CELLS = 25_000_000


PARAMS = [
    Param("module", 0.2, "mm", "module m", low=0.05, high=50.0, group="Gear"),
    Param("z_flex", 200, "1", "flexspline tooth count Z_F", kind=int, low=20, high=100000, group="Gear"),
    Param("z_circular", 202, "1", "circular-spline tooth count Z_R (Z_R - Z_F: positive multiple of 2)",
          kind=int, low=22, high=100002, group="Gear"),
    Param("omega_star", 1.0, "1", "radial deformation coefficient omega* = w0 / m", low=0.0,
          low_open=True, high=3.0, group="Gear"),
    Param("wave_generator", "ellipse", "", "what deforms the flexspline, as the neutral curve it gives; ellipse: "
          "an ideal elliptical neutral layer; cosine: linear thin-ring theory, w0 cos 2 phi; cam: an elliptical cam "
          "with a flexible bearing (the neutral layer is the cam offset by the bearing and half the wall); "
          "cam_polynomial: the same on a 3-4-5 polynomial cam; two_rollers, four_rollers (at +-contact_angle), "
          "disc (the ring on two discs over +-contact_angle): thin-ring theory", kind=str,
          choices=("ellipse", "cosine", "cam", "cam_polynomial", "two_rollers", "four_rollers", "disc"), group="Gear"),
    Param("drive", "standard", "", "standard: the circular spline (Z_R) fixed, the flexspline the output; pancake: "
          "a ring flexspline between two circular splines, the fixed one (Z_R) and the dynamic one (Z_D = Z_F) that "
          "turns with the flexspline as the output", kind=str, choices=("standard", "pancake")),
    Param("bearing_thickness", 0.0, "mm", "radial thickness t_b of the wave generator's flexible bearing (inner "
          "ring, balls, outer ring; 0: 0.05 d, d = m Z_F): with a cam it sets the cam, and it is the bearing of "
          "the wave-generator body", low=0.0, high=5000.0, group="Gear"),
    Param("bearing_balls", 0, "1", "balls Z_b of the wave generator's flexible bearing (0: the most, even, at a "
          "pitch of 1.5 D_w): their radial give is part of the ratcheting torque", kind=int, low=0, high=100000,
          group="Gear"),
    Param("ball_diameter", 0.0, "mm", "ball diameter D_w of the wave generator's flexible bearing (0: 0.6 t_b)",
          low=0.0, high=5000.0, group="Gear"),
    Param("contact_angle", 30.0, "deg", "four_rollers: the rollers at +-contact_angle from the major axis; disc: "
          "half the arc over which the flexspline lies on each disc", low=5.0, high=40.0, group="Gear"),
    Param("neutral_layer", "body", "", "where the flexspline bends; body: the middle of the wall that bends, "
          "from the body (ring: the rim under the tooth roots, e = h_r + s / 2; cup or hat: the tube wall, "
          "e = h_r + s - t / 2); offset: e = neutral_offset, the rim made to match", kind=str,
          choices=("body", "offset"), group="Gear"),
    Param("neutral_offset", 0.0, "mm", "e: neutral layer to flexspline pitch circle (used with neutral_layer "
          "offset)", low=0.0, high=50.0, group="Gear"),
    Param("rim_thickness", 0.0, "mm", "rim s under the flexspline tooth roots (0: 0.01 m Z_F, or with "
          "neutral_layer offset the rim whose neutral layer is e)", low=0.0, high=5000.0, group="Flexspline body"),
    Param("wall_thickness", 0.0, "mm", "cup or hat tube wall thickness t, its bore flush with the rim's "
          "(0: 0.008 d, d = m Z_F)", low=0.0, high=5000.0, group="Flexspline body"),
    Param("steps", 181, "1", "sampled wave-generator positions over phi = -90..90 deg (each ray's maximum is "
          "then refined over continuous phi)", kind=int, low=31, high=200001),
    Param("rays", 2048, "1", "polar samples of the envelope over one circular-spline pitch (the fit takes every "
          "other one, the check all)", kind=int, low=1000, high=200000),
    Param("tip_clearance", 0.25, "m", "circular-spline tip circle above the flexspline tip at the minor axis",
          low=0.0, high=1.0),
    Param("root_clearance", 0.25, "m", "circular-spline root above the flexspline tip at the major axis",
          low=0.0, high=1.0),
    Param("backlash", 0.0, "mm", "normal offset of the circular-spline flanks (widens the space)",
          low=0.0, high=1.0),
    Param("fit_method", "bspline", "", "curve used for CAD and profile.csv", kind=str,
          choices=("bspline", "polynomial", "interpolating")),
    Param("fit_tolerance", 0.0, "mm", "fitted flank stays between the envelope and this far outside it "
          "(0: m / 400, 0.5 µm at m = 0.2)", low=0.0, high=2.5),
    Param("poly_degree", 7, "1", "degree of the polynomial fit", kind=int, low=1, high=20),
    Param("extraction", "polar", "", "envelope extraction (cartesian: the classic max-Y per X, for comparison)",
          kind=str, choices=("polar", "cartesian")),
    Param("face_width", 0.0, "mm", "face width b of the teeth (axial length of the tooth ring; 0: 0.25 d for a "
          "ring, 0.1 d for a cup or hat, d = m Z_F)", low=0.0, high=5000.0, group="Body"),
    Param("body_type", "ring", "", "flexspline body type; ring: the tooth ring on its rim, deformed the same "
          "along the face width; cup or hat: a wall closed by a diaphragm, the deformation grows along the face "
          "width (coning)", kind=str, choices=("ring", "cup", "hat"), group="Flexspline body"),
    Param("body_length", 0.0, "mm", "body length L from the diaphragm to the open end (cup or hat; 0: 0.8 d, "
          "d = m Z_F)", low=0.0, high=50000.0, group="Flexspline body"),
    Param("sections", 1, "1", "sections across the face width at which the mesh is computed (cup or hat: "
          "3 or more show the coning: rear, middle, front)", kind=int, low=1, high=41, group="Coning"),
    Param("relief", "profile", "", "longitudinal form of the flexspline tooth of a cup or hat (profile: at "
          "each section the profile shift and thickness change, either sign, that give it the most tooth pairs "
          "in contact without penetrating; sections: each section thinned just enough to clear; linear: thinned "
          "by c |z - z_g| / b; none: refuse a section that interferes)", kind=str,
          choices=("profile", "sections", "linear", "none"), group="Coning"),
    Param("profile_tolerance", 0.0, "mm", "profile tolerance of the teeth the clearance and the load-sharing "
          "pairs are judged against (0: ISO 1328-1 f_f_alpha of accuracy_grade)", low=0.0, high=1.0),
    Param("accuracy_grade", 5, "1", "ISO 1328-1 accuracy grade Q of the profile tolerance", kind=int, low=1,
          high=12),
    Param("omega_band", 0.02, "1", "wave generator tolerance: the flexspline is also meshed at omega* (1 -+ band) "
          "with the circular spline as built, and judged on the worst (0: off)", low=0.0, high=0.2),
    Param("generating_section", -1, "1", "the section whose envelope cuts the circular spline (0 = rear, "
          "sections - 1 = front; -1: found by the engine: with relief profile the first from the front whose "
          "shaped sections share the contact evenly, with the thinning laws the first that no other section penetrates)",
          kind=int, low=-1, high=40, group="Coning"),
]


def face_width(body_type, module, z_flex, given=0.0):
    """The face width b (mm): ``given``, or for 0 the body type's FACE_WIDTH x d (d = m Z_F)."""
    return given or round(FACE_WIDTH[body_type] * module * z_flex, 9)


#: the dataclass fields come from PARAMS: one table holds every default
_Fields = make_dataclass(
    "_Fields",
    [(p.key, p.kind, field(default=p.default)) for p in PARAMS]
    + [("tooth", dict, field(default_factory=lambda: {"form": DEFAULT_FORM}))],
    namespace={"__post_init__": lambda self: None},  # so that __init__ calls Design's
    frozen=True)


class Design(_Fields):
    """A validated design. Build it with :meth:`from_dict` (JSON keys) or keywords:
    every key of PARAMS (module, z_flex, z_circular, omega_star, ...) and ``tooth``."""

    # ---- construction -------------------------------------------------------------
    @classmethod
    def from_dict(cls, data):
        """Check a design dict (the JSON contract). Unknown keys are errors; missing
        keys take their defaults. Warns (DesignWarning) outside the omega* window."""
        if not isinstance(data, dict):
            raise DesignError("design", "the design must be a JSON object")
        data = dict(data)
        tooth = data.pop("tooth", {"form": DEFAULT_FORM})
        if "neutral_offset" in data and "neutral_layer" not in data:
            data["neutral_layer"] = "offset"  # an e given is an e meant
        return cls(**check_all(PARAMS, data, ""), tooth=tooth)

    def __post_init__(self):
        """Every construction is checked: values, tooth form, cross-parameter rules."""
        values = check_all(PARAMS, {p.key: getattr(self, p.key) for p in PARAMS}, "")
        for key, value in values.items():
            object.__setattr__(self, key, value)
        object.__setattr__(self, "face_width", face_width(self.body_type, self.module, self.z_flex, self.face_width))
        object.__setattr__(self, "tooth", _check_tooth(self.tooth, SAMPLING * self.module))
        self.validate()

    def replace(self, **changes):
        """A new, validated design with some values changed (JSON keys)."""
        d = self.to_dict()
        d.update(changes)
        return Design.from_dict(d)

    def to_dict(self):
        d = {p.key: getattr(self, p.key) for p in PARAMS}
        d["tooth"] = dict(self.tooth)
        return d

    def validate(self):
        """Cross-parameter rules (single values are checked by their Param)."""
        diff = self.z_circular - self.z_flex
        if diff <= 0 or diff % WAVES:
            raise DesignError(
                "z_circular", f"Z_R - Z_F = {diff}: it must be a positive multiple of {WAVES} "
                f"(the number of waves), e.g. z_circular = {self.z_flex + WAVES}")
        if self.drive == "pancake" and self.body_type != "ring":
            raise DesignError("drive", f"a pancake drive has a ring flexspline: allowed body_type ring with drive "
                              f"pancake, not {self.body_type}")
        if self.neutral_layer == "body" and self.neutral_offset:
            raise DesignError("neutral_offset", f"{self.neutral_offset:g} mm is used with neutral_layer \"offset\" "
                              "only; with \"body\" e comes from the rim and wall: set neutral_layer to offset, or "
                              "neutral_offset to 0")
        # the tooth in the pitch frame, then the neutral layer of the body under it
        pitch, dense = self._build_outline()
        object.__setattr__(self, "_dense", dense)
        layer = neutral.resolve(self.module, self.z_flex, self.body_type, self.neutral_layer, self.neutral_offset,
                                self.rim_thickness, self.wall_thickness,
                                float(self.r_f - np.hypot(pitch[:, 0], pitch[:, 1] + self.r_f).min()))
        object.__setattr__(self, "_neutral", layer)
        if self.body_type != "ring" and layer.wall >= layer.rim:
            raise DesignError("wall_thickness", f"t = {layer.wall:.4g} mm: allowed t < rim s = {layer.rim:.4g} mm "
                              "(the tube's outer surface must stay below the tooth roots)")
        if not abs(layer.e) < 0.5 * self.r_f:
            key = "neutral_offset" if self.neutral_layer == "offset" else "rim_thickness"
            raise DesignError(key, f"the neutral layer lies e = {layer.e:.4g} mm below the pitch circle: allowed "
                              f"|e| < r_F / 2 = {0.5 * self.r_f:.4g} mm (e = h_r + s / 2 for a ring, h_r + s - t / 2 "
                              f"for a cup or hat; h_r = {layer.root_depth:.4g} mm, s = {layer.rim:.4g} mm)")
        if self.body_type != "ring":
            length = self.length
            if length <= self.face_width:
                raise DesignError("body_length", f"L = {length:.4g} mm: a {self.body_type} needs "
                                  f"L > face_width = {self.face_width:g} mm (the teeth sit at its open end)")
        if self.generating_section >= self.sections:
            raise DesignError("generating_section", f"{self.generating_section}: allowed -1 (automatic) or "
                              f"0 <= generating_section <= sections - 1 = {self.sections - 1}")
        cells = self.steps * (self.rays + 1)
        if cells > MAX_CELLS:
            raise DesignError("steps", f"steps x rays = {self.steps} x {self.rays + 1} = {cells:.3g} samples need "
                              f"about {cells * BYTES_PER_CELL / 1e9:.1f} GB (budget "
                              f"{MAX_CELLS * BYTES_PER_CELL / 1e9:.1f} GB): lower steps or rays; the envelope is "
                              "refined over continuous phi, so the defaults are exact already")
        if self.w0 >= MAX_STRAIN * self.r_m:
            raise DesignError("omega_star", f"w0 = omega* m = {self.w0:g} mm is more than {MAX_STRAIN:.0%} of the "
                              f"neutral radius r_m = {self.r_m:g} mm: allowed omega* < "
                              f"{MAX_STRAIN * self.r_m / self.module:.4g}")
        if self.backlash > 0 and self.backlash >= self.root_clearance * self.module:
            raise DesignError("backlash", f"{self.backlash:g} mm: allowed 0 <= backlash < root clearance "
                              f"({self.root_clearance * self.module:g} mm)")
        if self.fit_tolerance and not FIT_TOLERANCE[0] * self.module <= self.fit_tolerance \
                <= FIT_TOLERANCE[1] * self.module:
            raise DesignError("fit_tolerance", f"{self.fit_tolerance:g} mm: allowed 0 (= m / {FIT_DIVISOR:g}) or "
                              f"{FIT_TOLERANCE[0]:g} m <= fit_tolerance <= {FIT_TOLERANCE[1]:g} m "
                              f"({FIT_TOLERANCE[0] * self.module:.4g} .. {FIT_TOLERANCE[1] * self.module:.4g} mm)")
        lo, hi = OMEGA_WINDOW
        if not lo <= self.omega_star <= hi:
            warnings.warn(f"omega_star = {self.omega_star:g} is outside the recommended window {lo} <= omega* <= {hi}: "
                          "expect interference (below) or a risk of jumping (above)", DesignWarning, stacklevel=4)
        # the outline in the neutral-layer frame: the pitch-frame outline lifted by e
        object.__setattr__(self, "_outline", pitch + [0.0, layer.e])
        if self.wave_generator not in ("ellipse", "cosine"):
            kinematics.wave_generator(self)  # refuses a cam that does not fit or a curve that is not convex
        if self.wave_generator in bearing.WITH_BEARING:
            bearing.geometry(self)  # refuses balls that do not fit the bearing

    # ---- derived values -----------------------------------------------------------
    @property
    def r_f(self):
        """Flexspline pitch radius r_F = m Z_F / 2 (mm)."""
        return self.module * self.z_flex / 2

    @property
    def r_g(self):
        """Circular-spline pitch radius r_G = m Z_R / 2 (mm)."""
        return self.module * self.z_circular / 2

    @property
    def neutral(self):
        """The neutral layer (:class:`.neutral.NeutralLayer`): e, the body's rim and wall."""
        return self._neutral

    @property
    def e(self):
        """Neutral layer to pitch circle e (mm): from the body, or neutral_offset (neutral_layer offset)."""
        return self._neutral.e

    @property
    def rim(self):
        """The flexspline rim s under the tooth roots as built (mm)."""
        return self._neutral.rim

    @property
    def wall(self):
        """The cup or hat tube wall t as built (mm; 0 for a ring)."""
        return self._neutral.wall

    @property
    def bore_offset(self):
        """The flexspline's bore (the rim's inner surface) from the neutral layer, mm
        (negative: inside): e - h_r - s."""
        n = self._neutral
        return n.e - n.root_depth - n.rim

    @property
    def r_m(self):
        """Undeformed neutral-layer radius r_m = r_F - e (mm)."""
        return self.r_f - self.e

    @property
    def length(self):
        """L (mm): body_length, or BODY_LENGTH d for 0."""
        return self.body_length or BODY_LENGTH * self.module * self.z_flex

    @property
    def w0(self):
        """Maximum radial deformation of the neutral layer w0 = omega* m (mm)."""
        return self.omega_star * self.module

    @property
    def a(self):
        """Semi-major axis of the deformed neutral curve a = r_m + w0 (mm)."""
        return self.r_m + self.w0

    @property
    def b(self):
        """Smallest radius of the neutral curve, on the minor axis (mm): for the ellipse
        the perimeter-preserving semi-minor axis, r_m - w0 for the cosine model, the
        curve's own for the other wave generators (:mod:`.kinematics`)."""
        if self.wave_generator == "ellipse":
            return kinematics.ellipse_b(self.a, 2 * math.pi * self.r_m)
        if self.wave_generator == "cosine":
            return self.r_m - self.w0
        return kinematics.wave_generator(self).minor

    @property
    def bearing(self):
        """The wave generator's bearing thickness t_b (mm): bearing_thickness, or BEARING d for 0."""
        return self.bearing_thickness or BEARING * self.module * self.z_flex

    @property
    def fit_tol(self):
        """The fit tolerance in mm: ``fit_tolerance``, or m / 400 when it is 0."""
        return self.fit_tolerance or self.module / FIT_DIVISOR

    @property
    def ratio(self):
        """Reduction ratio with the circular spline fixed, i = Z_F / (Z_R - Z_F)."""
        return self.z_flex / (self.z_circular - self.z_flex)

    @property
    def pitch_angle(self):
        """Circular-spline angular pitch 2 pi / Z_R (rad)."""
        return 2 * np.pi / self.z_circular

    def tooth_context(self):
        """What a tooth form is drawn with: the pitch frame (r_m = r_F, e = 0)."""
        return ToothContext(self.module, self.z_flex, self.z_circular, self.r_f, self.r_f, 0.0,
                            SAMPLING * self.module)

    def pitch_outline(self):
        """The flexspline tooth outline (n, 2) in the pitch frame (origin on the pitch
        circle r_F), mm: the form's outline, or a custom tooth's points as given."""
        return self._outline - [0.0, self.e]

    def outline(self):
        """The flexspline tooth outline (n, 2) in the neutral-layer frame, mm (a copy of
        the one checked when the design was made)."""
        return self._outline.copy()

    def _build_outline(self):
        """(the checked outline, None) in the pitch frame; a custom outline of more than
        SIMPLIFY_ABOVE points: (its simplification within SIMPLIFY m, Douglas-Peucker by
        shapely, the outline as given, kept for the exact check of :meth:`given_outline`)."""
        form = self.tooth["form"]
        params = {k: v for k, v in self.tooth.items() if k != "form"}
        outline = build_outline(self.tooth_context(), form, params)
        if form == "custom" and len(outline) > SIMPLIFY_ABOVE:
            from shapely.geometry import LineString

            simple = np.asarray(LineString(outline).simplify(SIMPLIFY * self.module, preserve_topology=True).coords)
            if len(simple) < len(outline):
                return simple, outline
        return outline, None

    def given_outline(self):
        """The custom outline as given (neutral frame, mm) when the engine runs a
        simplified one (:meth:`_build_outline`), else None."""
        return None if self._dense is None else self._dense + [0.0, self.e]

    def derived(self):
        n = self.neutral
        return {"r_F": self.r_f, "r_G": self.r_g, "r_m": self.r_m, "e": n.e, "neutral_layer": n.mode,
                "rim_s": n.rim, "wall_t": n.wall, "root_depth_h_r": n.root_depth, "body_e": n.body_e,
                "neutral_mismatch": n.mismatch, "w0": self.w0, "a": self.a,
                "b": self.b, "ratio": self.ratio, "pitch_angle_deg": math.degrees(self.pitch_angle)}


def read_config(path):
    """The design dict of a JSON file (not yet validated); DesignError("config") when
    the file cannot be read or is not a JSON object."""
    raw = inputs.read_bytes(path, "config", "config")
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise DesignError("config", f"{path} is not UTF-8 text (a design file is JSON, UTF-8)") from None
    data = inputs.parse_json(text, "config", path)
    if not isinstance(data, dict):
        raise DesignError("config", "the design must be a JSON object")
    return data


def _check_tooth(tooth, tol):
    """Validate the ``tooth`` object; returns it with defaults filled in. ``tol`` (mm)
    is the chord error for curves read from a DXF file."""
    if not isinstance(tooth, dict):
        raise DesignError("tooth", "must be an object like {\"form\": \"double_arc\"}")
    tooth = dict(tooth)
    form = tooth.pop("form", DEFAULT_FORM)
    if not isinstance(form, str) or form not in FORMS:
        raise DesignError("tooth.form", f"{form!r} is not allowed: one of " + ", ".join(repr(f) for f in FORMS))
    if form == "custom":
        for key in tooth:
            if key not in custom.KEYS:
                raise DesignError("tooth." + key, "unknown key; allowed keys: " + ", ".join(custom.KEYS))
        if "file" in tooth and "points" not in tooth:
            tooth["points"] = custom.load_points(tooth["file"], tol)
        if "points" in tooth:
            tooth["points"] = np.asarray(tooth["points"], dtype=float).tolist() \
                if _is_numeric_table(tooth["points"]) else tooth["points"]
        return {"form": form, **tooth}
    return {"form": form, **check_all(FORMS[form].PARAMS, tooth, "tooth.")}


def _is_numeric_table(points):
    try:
        np.asarray(points, dtype=float)
        return True
    except (TypeError, ValueError, OverflowError, RecursionError):
        return False
