"""The drive as an assembly (FreeCAD 1.0: Assembly workbench with joints; 0.20: an
App::Part). Output angles are compared with the ratio computed here from the tooth
counts; the flexspline in the assembly must sit where the drive itself puts it."""

import numpy as np
import pytest

from .conftest import freecad

App = freecad()
from freecad_harmonic.cad import assembly, make_harmonic_drive  # noqa: E402
from freecad_harmonic.core.errors import DesignError  # noqa: E402


def expected_turn(z_flex, z_circular, psi):
    # circular spline fixed: one wave-generator turn moves the flexspline back by
    # (Z_R - Z_F) teeth out of Z_F
    return -psi * (z_circular - z_flex) / z_flex


def wrap(deg):
    return (deg + 180.0) % 360.0 - 180.0


# one size on each FreeCAD version (tests/conftest.py, once_on)
@pytest.mark.parametrize("z_flex, z_circular, module", [
    pytest.param(80, 82, 0.5, marks=pytest.mark.once_on("1.0")),
    pytest.param(120, 124, 0.4, marks=pytest.mark.once_on("0.20"))])
def test_turning_the_input_turns_the_output_at_the_ratio(doc, z_flex, z_circular, module):
    drive = make_harmonic_drive(doc, ZFlex=z_flex, ZCircular=z_circular, Module=module)
    asm = assembly.make_assembly(drive)
    assert drive.Status.startswith("ok")
    for psi in (25.0, -70.0, 150.0, 360.0, -360.0):  # a whole turn is a turn, kept as typed
        out = assembly.turn(asm, psi)
        assert out == pytest.approx(expected_turn(z_flex, z_circular, psi), abs=1e-9)
        assert float(drive.WaveGeneratorAngle.Value) == pytest.approx(-psi, abs=1e-9)
        cs = assembly.member(asm, "CircularSplineLink")
        assert cs.Placement.isIdentity()
    # beyond a turn: FreeCAD's angle property holds -360..360 deg (0.20 and 1.0), so
    # one line, never the silent other angle the property would clamp it to
    try:
        out = assembly.turn(asm, -540.0)
    except DesignError as exc:
        assert "WaveGeneratorAngle" in str(exc) and "360" in str(exc)
    else:
        assert out == pytest.approx(expected_turn(z_flex, z_circular, -540.0), abs=1e-9)


def test_the_assembly_puts_the_flexspline_where_the_drive_does(doc):
    # the same drive, bodies in the circular spline's frame at the same wave-generator
    # angle: the assembly's placed flexspline must coincide with it
    psi = 40.0
    drive = make_harmonic_drive(doc, ZFlex=80, ZCircular=82, Module=0.5, ShowFlexspline=True)
    drive.WaveGeneratorAngle = -psi
    doc.recompute()
    reference = doc.getObject(drive.FlexsplineBody).Shape.copy()
    asm = assembly.make_assembly(drive)
    assembly.turn(asm, psi)
    link = assembly.member(asm, "FlexsplineLink")
    placed = link.LinkedObject.Shape.copy()
    placed.Placement = link.Placement
    # every vertex of the placed body on a vertex of the reference (a wrong turn
    # moves the teeth by a fraction of a pitch, 0.02 mm and more)
    from scipy.spatial import cKDTree

    ref = np.array([tuple(v.Point) for v in reference.Vertexes])
    got = np.array([tuple(v.Point) for v in placed.Vertexes])
    assert len(ref) == len(got)
    assert cKDTree(ref).query(got)[0].max() < 1e-6


def test_edit_of_tooth_counts_through_the_assembly_survives_reopen(doc, tmp_path):
    drive = make_harmonic_drive(doc, ZFlex=80, ZCircular=82, Module=0.5)
    asm = assembly.make_assembly(drive)
    assembly.turn(asm, 60.0)
    drive.ZFlex = 100
    drive.ZCircular = 104
    doc.recompute()
    assembly.solve(asm)
    fs = assembly.member(asm, "FlexsplineLink")
    assert assembly.signed_turn(fs.Placement) == pytest.approx(expected_turn(100, 104, 60.0), abs=1e-9)
    assert drive.Status.startswith("ok")
    path = str(tmp_path / "assembly.FCStd")
    doc.saveAs(path)
    name, asm_name, drive_name = doc.Name, asm.Name, drive.Name
    App.closeDocument(name)
    again = App.openDocument(path)
    try:
        back = again.getObject(asm_name)
        drive2 = again.getObject(drive_name)
        assert back is not None and drive2.ZFlex == 100
        out = assembly.turn(back, -30.0)
        assert out == pytest.approx(expected_turn(100, 104, -30.0), abs=1e-9)
        assert drive2.Status.startswith("ok")
        if assembly.has_assembly(again):
            assert back.TypeId == "Assembly::AssemblyObject"
            types = {o.Name.rstrip("0123456789"): getattr(o, "JointType", None) for o in again.Objects}
            assert types["WaveGeneratorRevolute"] == "Revolute" and types["FlexsplineRevolute"] == "Revolute"
            assert again.getObject("GroundedCircularSpline").ObjectToGround.Name.startswith("CircularSplineLink")
    finally:
        App.closeDocument(again.Name)


def test_step_export_is_an_assembly_of_three_placed_parts(doc, tmp_path):
    import Part

    drive = make_harmonic_drive(doc, ZFlex=80, ZCircular=82, Module=0.5)
    asm = assembly.make_assembly(drive)
    assembly.turn(asm, 90.0)
    path = str(tmp_path / "assembly.step")
    assembly.export_step(asm, path)
    text = open(path).read()
    assert text.count("NEXT_ASSEMBLY_USAGE_OCCURRENCE") >= 3  # one occurrence per part
    shape = Part.read(path)
    assert len(shape.Solids) == 4  # the circular spline, the flexspline, the wave generator's cam and bearing
    fs = assembly.member(asm, "FlexsplineLink")
    placed = fs.LinkedObject.Shape.copy()
    placed.Placement = fs.Placement
    volumes = sorted(s.Volume for s in shape.Solids)
    assert min(abs(v - placed.Volume) for v in volumes) < 1e-3 * placed.Volume
    centre = placed.BoundBox.Center
    assert any(s.BoundBox.Center.distanceToPoint(centre) < 1e-3 for s in shape.Solids)


def test_the_part_fallback_works_on_every_version(doc):
    drive = make_harmonic_drive(doc, ZFlex=80, ZCircular=82, Module=0.5)
    asm = assembly.make_assembly(drive, joints=False)
    assert asm.TypeId == "App::Part"  # the 0.20 way is there on every version
    out = assembly.turn(asm, 20.0)
    assert wrap(out) == pytest.approx(expected_turn(80, 82, 20.0), abs=1e-9)


def test_a_pancake_drives_dynamic_spline_turns_on_its_own_joint_with_the_flexspline(doc):
    """Drive pancake: the dynamic spline is a fourth link (on its own revolute joint on
    1.0) turning with the flexspline; placed, it coincides vertex by vertex with the
    dynamic spline the drive itself builds at that wave-generator angle."""
    from scipy.spatial import cKDTree

    psi = 30.0
    drive = make_harmonic_drive(doc, Drive="pancake", ZFlex=60, ZCircular=62, Module=0.5)
    drive.WaveGeneratorAngle = -psi
    doc.recompute()
    assert drive.Status.startswith("ok"), drive.Status
    reference = doc.getObject(drive.DynamicSplineBody).Shape.copy()
    asm = assembly.make_assembly(drive)
    out = assembly.turn(asm, psi)
    assert out == pytest.approx(expected_turn(60, 62, psi), abs=1e-9)
    link = assembly.member(asm, "DynamicSplineLink")
    assert wrap(assembly.signed_turn(link.Placement)) == pytest.approx(out, abs=1e-9)
    placed = link.LinkedObject.Shape.copy()
    placed.Placement = link.Placement.multiply(placed.Placement)
    ref = np.array([tuple(v.Point) for v in reference.Vertexes])
    got = np.array([tuple(v.Point) for v in placed.Vertexes])
    assert len(ref) == len(got)
    assert cKDTree(ref).query(got)[0].max() < 1e-6
    if asm.TypeId.startswith("Assembly"):
        joints = [o.Label for o in doc.Objects if o.Label.endswith("revolute (drive axis)")]
        assert sorted(joints) == ["DynamicSpline revolute (drive axis)", "Flexspline revolute (drive axis)",
                                  "WaveGenerator revolute (drive axis)"]
