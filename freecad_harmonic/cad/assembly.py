"""The drive as an assembly: circular spline fixed, wave generator and flexspline
turning about the drive's axis at the drive's ratio.

Kinematics (circular spline fixed, right-hand angles about +Z): a wave-generator turn
psi_WG turns the flexspline by
    psi_FS = -psi_WG (Z_R - Z_F) / Z_F          (Z_R > Z_F: the opposite way, slower)
e.g. 80 / 82 teeth: -1/40 of the input. The feature's WaveGeneratorAngle (clockwise
from +Y) is -psi_WG, so the flexspline's deformation follows the input.

FreeCAD 1.0 (Mod/Assembly): an Assembly::AssemblyObject holding App::Links to the
circular spline (the drive), the wave generator and the flexspline bodies (built in
their own frames: BodyFrames = "own"), a grounded joint on the circular spline and a
revolute joint about the drive's axis for each moving part. The input is the drive's
WaveGeneratorAngle (= -psi_WG, kept as typed: 360 deg is a turn, not 0; or
:func:`turn`): the wave generator's and the flexspline's links follow it by
expressions. The coupling is an expression on the flexspline link's placement, not
1.0's Gears joint: that joint relates the orbit of one part's centre about the other
to its spin, so it has no meaning for coaxial parts (measured: the solver crashes on a
coaxial Gears or Belt joint, and between parts apart it leaves the second part still).

A pancake drive's dynamic spline (Z_D = Z_F, the output) is a fourth link on its own
revolute joint, bound to the flexspline's turn.

FreeCAD 0.20 has no Assembly workbench: the same links and expressions in an
App::Part, without joints.
"""
import FreeCAD as App

from . import freecad_path
from ..core.errors import DesignError
from .children import body
from .schema import value

#: names of the assembly's members (a pancake drive's dynamic spline also)
LINKS = (("CircularSplineLink", None), ("WaveGeneratorLink", "WaveGeneratorBody"),
         ("FlexsplineLink", "FlexsplineBody"), ("DynamicSplineLink", "DynamicSplineBody"))
#: the members that turn on their own revolute joint, and those that turn with the flexspline
MOVING = ("WaveGeneratorLink", "FlexsplineLink", "DynamicSplineLink")
OUTPUT = ("FlexsplineLink", "DynamicSplineLink")


def has_assembly(doc):
    """True when this FreeCAD has the Assembly workbench's objects (1.0)."""
    freecad_path.add_resource_paths("Assembly")
    try:
        import AssemblyApp  # noqa: F401  (registers Assembly::AssemblyObject)
    except ImportError:
        return False
    return "Assembly::AssemblyObject" in doc.supportedTypes()


def _joint_module():
    freecad_path.add_resource_paths("Assembly")
    import JointObject

    return JointObject


def signed_turn(placement):
    """Right-hand turn (deg, -180..180) of a placement about +Z: its yaw."""
    return placement.Rotation.toEuler()[0]


def make_assembly(drive, name="HarmonicDriveAssembly", joints=None):
    """The assembly of ``drive`` (see the module doc); returns it. ``joints``: None =
    FreeCAD's Assembly when present (1.0), False = an App::Part (0.20's way)."""
    doc = drive.Document
    drive.ShowFlexspline = True
    drive.ShowWaveGenerator = True
    drive.BodyFrames = "own"
    doc.recompute()
    if joints is None:
        joints = has_assembly(doc)
    if joints:
        asm = doc.addObject("Assembly::AssemblyObject", name)
    else:
        asm = doc.addObject("App::Part", name)
    asm.Label = "Harmonic drive assembly"
    links = {}
    for link_name, prop in LINKS:
        target = drive if prop is None else body(drive, prop)
        if target is None:  # a standard drive has no dynamic spline
            continue
        link = asm.newObject("App::Link", link_name) if joints else doc.addObject("App::Link", link_name)
        if not joints:
            asm.addObject(link)
        link.LinkedObject = target
        link.Placement = App.Placement()
        links[link_name] = link
        if target.ViewObject is not None:
            target.ViewObject.Visibility = False  # the links show them, placed
    sketch = body(drive, "ToothSpaceSketch")
    if sketch is not None and sketch.ViewObject is not None:
        sketch.ViewObject.Visibility = False
    # one source: the drive's WaveGeneratorAngle (= -psi), kept as typed (a placement
    # keeps a rotation, not a count of turns: psi = 360 deg would read back as 0 and put
    # the flexspline at 0 instead of -(Z_R - Z_F) / Z_F of a turn). It deforms the
    # flexspline, places the wave generator's link and turns the output's at the ratio
    # of the drive's tooth counts. (A property of the assembly cannot be the source: the
    # assembly depends on its links, so their expressions may not read it.)
    # 1.0's solver writes placements back with either sign of the axis: bind the yaw
    # there (a yaw must lie in [-180, 180] deg: the links' turns are wrapped into it, the
    # drive's angle is not); 0.20 has no Yaw path (and no solver)
    path = ".Placement.Rotation.Yaw" if joints else ".Placement.Rotation.Angle"
    psi = f"(-{drive.Name}.WaveGeneratorAngle)"
    out = f"({psi} * ({drive.Name}.ZFlex - {drive.Name}.ZCircular) / {drive.Name}.ZFlex)"
    wg = links["WaveGeneratorLink"]
    wg.Placement = App.Placement()
    wg.setExpression(path, _wrapped(psi))
    for name in OUTPUT:  # the dynamic spline is the output: it turns with the flexspline
        if name in links:
            links[name].Placement = App.Placement()
            links[name].setExpression(path, _wrapped(out))
    if joints:
        _joints(asm, links)
    doc.recompute()
    solve(asm)
    return asm


def _wrapped(angle):
    """An expression of ``angle`` (an expression in deg) wrapped into [-180, 180] deg."""
    return f"({angle} - 360 deg * round({angle} / (360 deg)))"


def _joints(asm, links):
    JointObject = _joint_module()
    group = asm.newObject("Assembly::JointGroup", "Joints")
    ground = group.newObject("App::FeaturePython", "GroundedCircularSpline")
    JointObject.GroundedJoint(ground, links["CircularSplineLink"])
    cs = links["CircularSplineLink"]
    for part in (name for name in MOVING if name in links):
        joint = group.newObject("App::FeaturePython", part.replace("Link", "Revolute"))
        JointObject.Joint(joint, JointObject.JointTypes.index("Revolute"))
        # empty elements: each part's own origin and Z axis, the drive's axis
        joint.Proxy.setJointConnectors(joint, [[asm, [cs.Name + ".", cs.Name + "."]],
                                               [asm, [links[part].Name + ".", links[part].Name + "."]]])
        joint.Label = part.replace("Link", " revolute (drive axis)")


def solve(asm):
    """Solve the joints (1.0) and recompute; returns the solver's code (0 = solved)."""
    code = asm.solve() if hasattr(asm, "solve") else 0
    asm.Document.recompute()
    return code


def turn(asm, degrees):
    """Turn the input to ``degrees`` (right hand about +Z, any value: kept as given, the
    drive's WaveGeneratorAngle = -degrees), recompute and solve; returns the
    flexspline's turn (deg) as its placement holds it."""
    drive = member(asm, "CircularSplineLink").LinkedObject
    if any(path == "WaveGeneratorAngle" for path, _ in drive.ExpressionEngine):
        # an assembly made before the drive's angle was the source: the wave
        # generator's placement is its input
        member(asm, "WaveGeneratorLink").Placement = App.Placement(
            App.Vector(), App.Rotation(App.Vector(0, 0, 1), degrees))
    else:
        drive.WaveGeneratorAngle = -degrees
        if abs(value(drive, "WaveGeneratorAngle") + degrees) > 1e-9:  # 1.0 clamps an angle to one turn
            raise DesignError("WaveGeneratorAngle", f"{degrees:g} deg is beyond the -360 to 360 deg this FreeCAD's "
                              "angle properties hold: turn the input by at most one turn either way")
    asm.Document.recompute()
    solve(asm)
    return signed_turn(member(asm, "FlexsplineLink").Placement)


def member(asm, name):
    """The assembly's link ``name`` (one of LINKS)."""
    for obj in asm.Group:
        if obj.TypeId == "App::Link" and obj.Name.rstrip("0123456789") == name:
            return obj
    raise KeyError(name)


def export_step(asm, path):
    """STEP of the assembly: one body per part, placed (FreeCAD's Import writes the
    App::Part / Assembly with its links as a STEP assembly)."""
    import Import

    Import.export([asm], path)
    return path
