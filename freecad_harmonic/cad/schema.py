"""The Harmonic Drive feature's properties: one table, and the one mapping between a
design (the JSON dict of core.design) and the properties.

Every engine key of core.design.PARAMS and of each tooth form's PARAMS is a property
(name: the key in CamelCase, the tooth keys prefixed with the form's, e.g.
``DoubleArcR1``; group: ``Param.group``; type from the unit: mm -> App::PropertyLength,
deg -> App::PropertyAngle, choices -> an enumeration). Adding a design key to PARAMS
is the one change that gives the feature, the task panel, the headless build and the
drawings' table their field. The CAD-only inputs, the body dimensions and the
read-only results follow in the tables below, each row (name, type, group, doc).

Functions:
- :func:`ensure` adds what an object lacks (old files gain new properties on restore);
- :func:`design_dict` reads the design of a drive, :func:`properties_from_design` is
  its inverse (a design dict -> property values);
- :func:`apply` sets changed properties in one undo step and recomputes.
"""
from collections import namedtuple

import FreeCAD as App

from ..core.design import PARAMS
from ..core.teeth import FORMS, DEFAULT_FORM
from ..core.bodydims import PROPORTIONS

DesignProperty = namedtuple("DesignProperty", "name param group path")

#: the CAD inputs that are no engine key: (name, type, group, doc)
INPUTS = [
    ("CustomPoints", "App::PropertyFile", "Tooth", "custom tooth outline (.csv, .json or .dxf, mm)"),
    ("CustomPointList", "App::PropertyVectorList", "Tooth",
     "custom tooth outline as points (mm, pitch frame; z ignored): used instead of CustomPoints "
     "when not empty (a design file's inline points)"),
    ("CustomMirror", "App::PropertyBool", "Tooth",
     "the custom points are one half of a symmetric tooth (tooth axis to root land)"),
    ("CustomSketch", "App::PropertyLink", "Tooth",
     "sketch of the flexspline tooth (its XY = the pitch frame: origin on the pitch "
     "circle, +Y along the tooth axis); used instead of CustomPoints when set"),
    ("OuterDiameter", "App::PropertyLength", "Body", "outer diameter of the circular spline (0: the default)"),
    ("ShowFlexspline", "App::PropertyBool", "Bodies", "build the flexspline body"),
    ("FlexsplineDeformed", "App::PropertyBool", "Bodies",
     "flexspline deformed by the wave generator (else round, as made)"),
    ("ShowWaveGenerator", "App::PropertyBool", "Bodies", "build the wave generator body"),
    ("WaveGeneratorAngle", "App::PropertyAngle", "Bodies",
     "angle of the wave generator's major axis, clockwise from +Y"),
    ("BodyFrames", "App::PropertyEnumeration", "Bodies",
     "frame of the flexspline and wave-generator bodies: 'circular spline' (placed as they run, "
     "the default) or 'own' (each in its own frame, its turn left to an assembly's joint: see cad.assembly)"),
    ("CheckInterference", "App::PropertyBool", "Interference",
     "on recompute, intersect the flexspline teeth with the circular-spline solid at three "
     "wave-generator angles (WaveGeneratorAngle, + half a pitch, + 45 deg)"),
    ("LoadTorque", "App::PropertyFloat", "Load",
     "torque on the flexspline (N m) of the load figures and the tooth colours"),
    ("StlTolerance", "App::PropertyLength", "Export",
     "chord tolerance of the Export command's STL (0: m / 50; allowed m / 50 to m / 10)"),
]
#: the frames the bodies can be built in (BodyFrames)
BODY_FRAMES = ("circular spline", "own")
#: the default LoadTorque of a drive (N m)
LOAD_TORQUE = 30.0
#: inputs whose new property takes a value other than FreeCAD's zero
INPUT_DEFAULTS = {"FlexsplineDeformed": True, "BodyFrames": BODY_FRAMES[0], "LoadTorque": LOAD_TORQUE}
CHOICES = {"BodyFrames": BODY_FRAMES}

#: the CAD-only dimensions of the cup and hat bodies (core.bodydims.PROPORTIONS; 0 = the
#: proportion): (name, type, key, doc)
BODY_DIMENSIONS = [("DiaphragmThickness", "App::PropertyLength", "diaphragm_thickness",
                    "diaphragm (cup) or flange (hat) thickness"),
                   ("HubDiameter", "App::PropertyLength", "hub_diameter", "cup: hub outer diameter"),
                   ("HubLength", "App::PropertyLength", "hub_length", "cup: hub boss length outside the diaphragm"),
                   ("BoreDiameter", "App::PropertyLength", "bore_diameter", "cup: hub bore diameter"),
                   ("FlangeDiameter", "App::PropertyLength", "flange_diameter", "hat: flange outer diameter"),
                   ("BoltDiameter", "App::PropertyLength", "bolt_diameter", "bolt hole diameter"),
                   ("Bolts", "App::PropertyInteger", "bolts", "bolt holes on the bolt circle")]
assert [row[2] for row in BODY_DIMENSIONS] == list(PROPORTIONS), "one row per core.bodydims.PROPORTIONS key"

#: the engine's figures: (property, type, figure key or path, doc)
OUTPUTS = [
    ("MeshingDepth", "App::PropertyLength", "meshing_depth", "meshing depth at the major axis"),
    ("RootClearanceMajor", "App::PropertyLength", "root_clearance_major",
     "root clearance at the major axis: circular-spline root above the flexspline tip"),
    ("TipClearanceMinor", "App::PropertyLength", "tip_clearance_minor", "tip clearance at the minor axis"),
    ("MinClearance", "App::PropertyDistance", "min_clearance",
     "true smallest clearance between the final curves and the flexspline tooth at any wave-generator angle"),
    ("MeshingOutGap", "App::PropertyLength", "max_meshing_out_gap", "largest gap during meshing-out"),
    ("FitDeviation", "App::PropertyLength", "fit_max_deviation", "largest deviation of the fitted flank"),
    ("ProfileToleranceApplied", "App::PropertyLength", ("workshop", "profile_tolerance"),
     "profile tolerance of the teeth the workshop figures hold (ProfileTolerance, or ISO 1328-1 at AccuracyGrade)"),
]
#: the pins dimensions (core.pins): property, type, (part, key), doc; 0 where no pin fits
PIN_OUTPUTS = [
    ("PinsCircularSpline", "App::PropertyLength", ("circular_spline", "dimension"),
     "dimension between two pins of the circular spline"),
    ("PinDiameterCircularSpline", "App::PropertyLength", ("circular_spline", "pin_diameter"),
     "pin diameter of PinsCircularSpline (touching the working flanks' middle)"),
    ("PinsFlexspline", "App::PropertyLength", ("flexspline", "dimension"),
     "dimension over two pins of the undeformed flexspline"),
    ("PinDiameterFlexspline", "App::PropertyLength", ("flexspline", "pin_diameter"),
     "pin diameter of PinsFlexspline (touching the working flanks' middle)"),
    ("GaugePinsCircularSpline", "App::PropertyLength", ("circular_spline", "standard", "dimension"),
     "dimension between two gauge pins of the circular spline (the ideal pin rounded to 0.01 mm)"),
    ("GaugePinDiameterCircularSpline", "App::PropertyLength", ("circular_spline", "standard", "pin_diameter"),
     "gauge pin diameter of GaugePinsCircularSpline"),
    ("GaugePinsFlexspline", "App::PropertyLength", ("flexspline", "standard", "dimension"),
     "dimension over two gauge pins of the undeformed flexspline (the ideal pin rounded to 0.01 mm)"),
    ("GaugePinDiameterFlexspline", "App::PropertyLength", ("flexspline", "standard", "pin_diameter"),
     "gauge pin diameter of GaugePinsFlexspline"),
]
#: the load figures (core.ratings) at LoadTorque: property, type, doc
LOAD_OUTPUTS = [
    ("RatedTorque", "App::PropertyFloat", "rated torque (N m): the largest torque that keeps every limit"),
    ("RatedTorqueLimit", "App::PropertyString", "the limit that sets the rated torque"),
    ("RatchetingTorque", "App::PropertyFloat",
     "ratcheting torque (N m): the circular spline's rim and the wave generator's bearing give way by the "
     "meshing depth"),
    ("TorsionalStiffness", "App::PropertyFloat", "mesh stiffness between 9 and 30 N m (N m/rad)"),
    ("FatigueLimit", "App::PropertyFloat",
     "torque (N m) at which the flexspline's Goodman factor at the tooth root falls to 1 (0: not reached, or "
     "not checked: LoadUnchecked)"),
    ("LoadUnchecked", "App::PropertyStringList",
     "the limits the load analysis cannot vouch for on this drive, each with why (a custom tooth's fatigue, "
     "the contact limit of a material other than steel)"),
    ("LoadedPairs", "App::PropertyInteger", "tooth pairs carrying load at LoadTorque"),
    ("MaxToothForce", "App::PropertyFloat", "largest tooth-pair force at LoadTorque (N)"),
    ("MaxContactPressure", "App::PropertyFloat", "largest Hertz contact pressure at LoadTorque (MPa)"),
    ("ToothForces", "App::PropertyFloatList",
     "force of every flexspline tooth pair at LoadTorque (N), tooth 0 at the major axis, clockwise"),
]
#: the other read-only results and the names of the drive's children: (name, type, group, doc)
RESULTS = [
    ("Status", "App::PropertyString", "Results", "last recompute: ok or the error"),
    ("Verdict", "App::PropertyString", "Results",
     "good / warnings / fails: the findings against the default thresholds (docs/studies.md)"),
    ("Findings", "App::PropertyStringList", "Results",
     "each finding: the figure, its value and the threshold it was held to"),
    ("TeethInContact", "App::PropertyFloat", "Results", "tooth pairs in contact (weaker flank, both waves)"),
    ("OmegaBandMesh", "App::PropertyString", "Results",
     "the flexspline at omega* (1 -+ OmegaBand), the wave generator's tolerance, against the circular spline as "
     "built: each end's smallest clearance, tooth pairs and meshing depth (a ring body; a cup or hat has its "
     "sections instead)"),
    ("CircularSplineVolume", "App::PropertyVolume", "Results",
     "circular-spline volume: section area by Gauss-Legendre on every knot span x face "
     "width (OCC's Shape.Volume integrates a face of many spans with a fixed rule)"),
    ("FlexsplineVolume", "App::PropertyVolume", "Results",
     "flexspline volume, ring body: the same exact rule; cup or hat: OCC's"),
    ("InterferenceVolume", "App::PropertyVolume", "Interference",
     "largest volume shared by the flexspline teeth and the circular spline at the checked angles"),
    ("InterferenceAt", "App::PropertyString", "Interference",
     "where and at which wave-generator angle the largest shared volume lies, or 'none'"),
    ("ToothSpaceSketch", "App::PropertyString", "Body", "name of the sketch of one tooth space (follows this feature)"),
    ("FlexsplineBody", "App::PropertyString", "Bodies", "name of the flexspline body"),
    ("WaveGeneratorBody", "App::PropertyString", "Bodies", "name of the wave generator body"),
    ("DynamicSplineBody", "App::PropertyString", "Bodies",
     "name of the dynamic spline body (Drive pancake: Z_D = Z_F teeth beside the circular spline, "
     "turning with the flexspline)"),
]
#: kept by the feature, never shown
HIDDEN = [("SketchSignature", "App::PropertyString", "Body",
           "fingerprint of the generated sketch as last written (edits to it are reported)")]
#: the custom tooth's inputs, shown only for ToothForm custom
CUSTOM = ("CustomPoints", "CustomSketch", "CustomPointList", "CustomMirror")


def camel(key):
    """A design key as a property name: tooth_clearance -> ToothClearance."""
    return "".join(part[:1].upper() + part[1:] for part in key.split("_"))


def property_type(param):
    """The FreeCAD property type of a core.params.Param: lengths are
    App::PropertyDistance (a Length would clamp a typed -1 mm to 0, and the message
    would name 0), angles App::PropertyAngle, choices an enumeration."""
    if param.choices:
        return "App::PropertyEnumeration"
    if param.kind is int:
        return "App::PropertyInteger"
    return {"mm": "App::PropertyDistance", "deg": "App::PropertyAngle"}.get(param.unit, "App::PropertyFloat")


def _retype(obj, name, ftype, group, doc):
    """Give a property of an older file its new type, its value and expression kept."""
    keep = value(obj, name)
    expressions = [e for e in getattr(obj, "ExpressionEngine", []) if e[0] == name]
    obj.removeProperty(name)
    obj.addProperty(ftype, name, group, doc)
    setattr(obj, name, keep)
    for path, expression in expressions:
        obj.setExpression(path, expression)


def key_of(path):
    """The design key a DesignProperty's path is named by in messages and studies
    (DesignError.parameter): ``omega_star``, or ``tooth.r1`` for a tooth form's key."""
    return "tooth." + path[2] if path[0] == "tooth" else path[0]


def design_properties():
    """DesignProperty(name, param, group, json path) of every engine key: PARAMS, then
    each tooth form's (path ("tooth", form, key), group Tooth)."""
    out = [DesignProperty(camel(p.key), p, p.group, (p.key,)) for p in PARAMS]
    for form, module in FORMS.items():
        out += [DesignProperty(camel(form) + camel(p.key), p, "Tooth", ("tooth", form, p.key)) for p in module.PARAMS]
    return out


def rows():
    """(name, type, group, doc, output) of every property the table defines, in the order
    they are added (the ToothForm enumeration after the engine keys)."""
    out = [(name, property_type(p), group, f"{p.doc} ({p.range_text()})", False)
           for name, p, group, _ in design_properties()]
    out.append(("ToothForm", "App::PropertyEnumeration", "Tooth", "flexspline tooth form", False))
    out += [row + (False,) for row in INPUTS]
    out += [(name, ftype, "Flexspline body", f"{doc} (0: the proportion in docs/freecad.md, Flexspline bodies)", False)
            for name, ftype, _, doc in BODY_DIMENSIONS]
    out += [row + (True,) for row in RESULTS]
    out += [(name, ftype, "Results", doc, True) for name, ftype, _, doc in OUTPUTS + PIN_OUTPUTS]
    out += [(name, ftype, "Load", doc, True) for name, ftype, doc in LOAD_OUTPUTS]
    return out


def output_names():
    """The read-only results (editor mode read-only, property status Output)."""
    return [name for name, *_, output in rows() if output]


def ensure(obj):
    """Add every property ``obj`` lacks, with its default; refresh an enumeration whose
    choices changed (the value kept); mark results read-only. Returns the names added."""
    have = set(obj.PropertiesList)
    added = []
    params = {name: p for name, p, _, _ in design_properties()}
    choices = dict(CHOICES, ToothForm=tuple(FORMS), **{n: p.choices for n, p in params.items() if p.choices})
    defaults = dict(INPUT_DEFAULTS, ToothForm=DEFAULT_FORM, **{n: p.default for n, p in params.items()})
    for name, ftype, group, doc, _ in rows() + [row + (False,) for row in HIDDEN]:
        if name in have and obj.getTypeIdOfProperty(name) != ftype:  # an older file's type
            _retype(obj, name, ftype, group, doc)
        if name in have:
            if name in choices and list(obj.getEnumerationsOfProperty(name) or []) != list(choices[name]):
                keep = getattr(obj, name)  # an older file's list of choices: the new ones, the value kept
                setattr(obj, name, list(choices[name]))
                setattr(obj, name, keep)
            continue
        obj.addProperty(ftype, name, group, doc)
        added.append(name)
        if name in choices:
            setattr(obj, name, list(choices[name]))
        if name in defaults:
            setattr(obj, name, defaults[name])
    for name, *_ in HIDDEN:
        obj.setEditorMode(name, 2)
    for name in output_names():
        obj.setEditorMode(name, 1)
        try:
            obj.setPropertyStatus(name, "Output")
            obj.setPropertyStatus(name, "NoModify")  # results do not mark the document modified
        except Exception:  # older FreeCAD without property status
            pass
    return added


def show_form_properties(obj):
    """Show the chosen tooth form's properties (and the custom inputs for custom) only;
    a file being restored has not all of them yet."""
    have = set(obj.PropertiesList)
    if "ToothForm" not in have:
        return
    for name, _, _, path in design_properties():
        if path[0] == "tooth" and name in have:
            obj.setEditorMode(name, 0 if path[1] == obj.ToothForm else 2)
    for name in CUSTOM:
        if name in have:
            obj.setEditorMode(name, 0 if obj.ToothForm == "custom" else 2)


def value(obj, name):
    """A property's plain value (mm and deg for quantities)."""
    v = getattr(obj, name)
    return v.Value if hasattr(v, "Value") else v


def design_of(read, form):
    """The design dict of the engine keys and ``form``'s tooth parameters, each read as
    ``read(property name)`` (a drive's property, or a task-panel field); the custom
    tooth's inputs are the caller's."""
    data, tooth = {}, {"form": form}
    for name, _, _, path in design_properties():
        if path[0] != "tooth":
            data[path[0]] = read(name)
        elif path[1] == form:
            tooth[path[2]] = float(read(name))
    data["tooth"] = tooth
    return data


def design_dict(obj, sketch_points=None):
    """The design dict of a drive's properties (the inverse of
    :func:`properties_from_design`); a custom tooth's points come from CustomSketch
    (read by ``sketch_points(sketch)``), CustomPointList or the file CustomPoints."""
    form = obj.ToothForm
    data = design_of(lambda name: value(obj, name), form)
    tooth = data["tooth"]
    if form == "custom":
        if getattr(obj, "CustomSketch", None) is not None and sketch_points is not None:
            tooth["points"] = sketch_points(obj.CustomSketch)
        elif getattr(obj, "CustomPointList", None):
            tooth["points"] = [[v.x, v.y] for v in obj.CustomPointList]
            if getattr(obj, "CustomMirror", False):
                tooth["mirror"] = True
        else:
            tooth["file"] = obj.CustomPoints
    return data


def properties_from_design(data, cad=None):
    """FreeCAD property values for a design dict (the inverse of :func:`design_dict`);
    ``cad`` holds the CAD-only keys (outer_diameter and the cup and hat dimensions)."""
    cad = cad or {}
    props = {}
    tooth = data.get("tooth", {})
    form = tooth.get("form", DEFAULT_FORM)
    props["ToothForm"] = form
    for name, _, _, path in design_properties():
        if path[0] == "tooth":
            if path[1] == form and path[2] in tooth:
                props[name] = tooth[path[2]]
        elif path[0] in data:
            props[name] = data[path[0]]
    if form == "custom" and "file" in tooth:
        props["CustomPoints"] = tooth["file"]
    elif form == "custom" and "points" in tooth:  # inline points: the document carries them
        props["CustomPointList"] = [App.Vector(float(x), float(y), 0.0) for x, y in tooth["points"]]
        if "mirror" in tooth:
            props["CustomMirror"] = bool(tooth["mirror"])
    for key in ("outer_diameter",) + tuple(PROPORTIONS):
        if key in cad:
            props[camel(key)] = int(cad[key]) if key == "bolts" else float(cad[key])
    return props


def apply(obj, props, label):
    """Set the properties that differ from ``props`` in one undo step named ``label``,
    then recompute; returns the names changed."""
    doc = obj.Document
    changed = [name for name, v in props.items() if value(obj, name) != v]
    doc.openTransaction(label)
    for name in changed:
        setattr(obj, name, props[name])
    doc.commitTransaction()
    doc.recompute()
    return changed
