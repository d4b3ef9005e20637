"""The Harmonic Drive feature in a headless FreeCAD: shape, sketch, cache, errors,
persistence, expressions, undo, App::Part and App::Link."""
import math

import numpy as np
import pytest

from .conftest import freecad

App = freecad()

import Part  # noqa: E402
from freecad_harmonic.cad import feature, shapes, toothsketch  # noqa: E402


def polygon_area(points):
    x, y = points[:, 0], points[:, 1]
    return 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def bore_polygon(profile, z):
    """The toothed bore from one tooth space's points, patterned (independent of OCC)."""
    out = []
    for k in range(z):
        a = -2 * math.pi * k / z  # clockwise pattern, as the engine's theta
        c, s = math.cos(a), math.sin(a)
        pts = profile[:-1]
        out.append(np.column_stack([pts[:, 0] * c - pts[:, 1] * s, pts[:, 0] * s + pts[:, 1] * c]))
    return np.vstack(out)


def test_the_outside_is_one_cylinder(drive):
    """The circular spline's outside looks turned: one cylindrical face at the outer
    radius (not one per tooth space); each end face is the tooth spaces' sectors inside a
    plain annulus out to the outer circle (Z_R + 1 faces at each end, Z_R + 2 wires)."""
    shape = drive.Shape
    outer = shape.BoundBox.XMax
    outside = [f for f in shape.Faces if isinstance(f.Surface, Part.Cylinder)
               and abs(f.Surface.Radius - outer) < 1e-9]
    assert len(outside) == 1 and outside[0].Area == pytest.approx(2 * math.pi * outer * shape.BoundBox.ZLength)
    z = drive.ZCircular
    for level in (shape.BoundBox.ZMin, shape.BoundBox.ZMax):
        ends = shapes.faces_at(shape, level)
        assert len(ends) == z + 1 and sum(len(f.Wires) for f in ends) == z + 2


def test_solid_is_valid_closed_and_has_the_right_volume(drive):
    """One valid solid of few faces (one per tooth space, sector end faces); its exact
    volume (CircularSplineVolume, Gauss-Legendre on every knot span) agrees with an
    independent polygon of the engine's profile to 1e-5 (the polygon's own chord error)."""
    shape = drive.Shape
    assert shape.isValid() and shape.isClosed() and len(shape.Solids) == 1
    result = drive.Proxy.result(drive)
    d = result.design
    assert len(shape.Faces) <= 4 * d.z_circular + 2
    area_bore = polygon_area(bore_polygon(result.profile, d.z_circular))
    outer = drive.Shape.BoundBox.XMax
    expected = (math.pi * outer ** 2 - area_bore) * drive.Shape.BoundBox.ZLength
    if not drive.FaceWidth.Value:  # 0: the README's 0.25 d for a ring, 0.1 d for a cup or hat
        assert drive.Shape.BoundBox.ZLength == pytest.approx({"ring": 0.25}.get(d.body_type, 0.1) * d.module * d.z_flex)
    assert drive.CircularSplineVolume.Value == pytest.approx(expected, rel=1e-5)


def test_the_edges_integral_is_occs_point_by_point(drive):
    """The volume's B-spline edges, evaluated all at once from their poles (scipy), give
    the integral OCC's own point evaluation gives, edge by edge, to 1e-12 of the largest."""
    import numpy as np
    from freecad_harmonic.cad import shapes

    xg, wg = np.polynomial.legendre.leggauss(16)
    edges = [e for f in shapes.faces_at(drive.Shape, drive.Shape.BoundBox.ZMin) for w in f.Wires
             for e in w.OrderedEdges]
    splines = [e for e in edges if e.Curve.TypeId == "Part::GeomBSplineCurve"]
    assert len(splines) > 100
    fast = np.array([shapes._edge_green(e, xg, wg) for e in splines])
    slow = []
    for e in splines:
        u0, u1 = e.ParameterRange
        knots = sorted({u0, u1, *[k for k in e.Curve.getKnots() if u0 < k < u1]})
        total = 0.0
        for a, b in zip(knots, knots[1:]):
            for x, w in zip(xg, wg):
                u = a + (b - a) / 2 * (x + 1)
                p, d = e.valueAt(u), e.derivative1At(u)
                total += w * (b - a) / 2 * (p.x * d.y - p.y * d.x)
        slow.append(total)
    assert np.max(np.abs(fast - np.array(slow))) < 1e-12 * np.max(np.abs(slow))


def test_the_pins_dimensions_are_read_only_properties(drive):
    """The drive's pins properties are the engine's figures (core.pins), in mm, read-only."""
    pin = drive.Proxy.result(drive).figures["workshop"]["pins"]
    assert drive.PinsCircularSpline.Value == pytest.approx(pin["circular_spline"]["dimension"], abs=1e-9)
    assert drive.PinDiameterFlexspline.Value == pytest.approx(pin["flexspline"]["pin_diameter"], abs=1e-9)
    d = drive.Proxy.result(drive).design
    assert 2 * d.r_g - 2 * d.module < drive.PinsCircularSpline.Value < 2 * d.r_g + 2 * d.module
    assert 2 * d.r_f < drive.PinsFlexspline.Value < 2 * d.r_f + 4 * d.module
    assert drive.getEditorMode("PinsFlexspline") == ["ReadOnly"]
    gauge = pin["flexspline"]["standard"]
    assert drive.GaugePinsFlexspline.Value == pytest.approx(gauge["dimension"], abs=1e-9)
    assert drive.GaugePinDiameterCircularSpline.Value == pytest.approx(
        round(pin["circular_spline"]["pin_diameter"] / 0.01) * 0.01, abs=1e-9)
    assert drive.getEditorMode("GaugePinsCircularSpline") == ["ReadOnly"]


def test_the_omega_band_is_a_read_only_line_of_both_ends(drive):
    """OmegaBandMesh names each end of the band (omega* (1 -+ OmegaBand)) with its
    clearance against the built circular spline, in µm, and its sign in words; with
    OmegaBand 0 it says that nothing was computed, never a 0 that reads as touching."""
    import re
    result = drive.Proxy.result(drive)
    d, band = result.design, result.figures["band"]
    text = drive.OmegaBandMesh
    assert drive.getEditorMode("OmegaBandMesh") == ["ReadOnly"]
    clauses = text.split("; ")
    assert len(clauses) == 2
    for clause, factor, end in zip(clauses, (1 - d.omega_band, 1 + d.omega_band), band["ends"]):
        omega, microns, words = re.match(r"at ([\d.]+) ([\d.]+) µm (into it|clear)", clause).groups()
        assert float(omega) == pytest.approx(d.omega_star * factor, rel=1e-3)
        assert float(microns) == pytest.approx(abs(end["min_clearance"]) * 1e3, rel=2e-3)
        assert (words == "into it") == (end["min_clearance"] < 0)
    drive.OmegaBand = 0
    drive.recompute()
    assert drive.OmegaBandMesh == "not computed: OmegaBand is 0"


def test_tooth_count_from_faces(drive):
    """Flank faces (neither planar nor cylindrical) fall into Z_R equal groups by angle."""
    z = drive.ZCircular
    flanks = [f for f in drive.Shape.Faces if type(f.Surface).__name__ not in ("Plane", "Cylinder")]
    pitch = 2 * math.pi / z
    groups = {}
    for f in flanks:
        c = f.CenterOfMass
        k = int(round(math.atan2(c.x, c.y) / pitch)) % z
        groups[k] = groups.get(k, 0) + 1
    assert len(groups) == z
    assert len(set(groups.values())) == 1


def test_sketch_bspline_matches_profile(drive):
    result = drive.Proxy.result(drive)
    sketch = toothsketch.tooth_space_sketch(drive)
    import Part
    edges = sketch.Shape.Edges
    splines = sum(type(p).__name__ == "Flank" and p.curve.degree > 1 for p in result.pieces)
    assert splines >= 2 and sum("BSpline" in type(e.Curve).__name__ for e in edges) == splines
    pts = result.profile[:: max(1, len(result.profile) // 60)]
    for x, y in pts:
        v = Part.Vertex(App.Vector(float(x), float(y), 0.0))
        assert v.distToShape(sketch.Shape)[0] < 1e-3  # mm: 1 um


def test_body_only_edits_do_not_rerun_the_engine(drive, monkeypatch):
    calls = []
    real = feature.run_design
    monkeypatch.setattr(feature, "run_design", lambda d: calls.append(d) or real(d))
    drive.FaceWidth = 6.0
    drive.OuterDiameter = 50.0
    drive.Document.recompute()
    assert calls == []
    assert drive.Shape.BoundBox.ZLength == pytest.approx(6.0)
    drive.OmegaStar = 1.1
    drive.Document.recompute()
    assert len(calls) == 1


def test_bad_value_keeps_last_shape_and_document_saves(drive, tmp_path):
    volume = drive.Shape.Volume
    drive.ZCircular = 201
    drive.Document.recompute()
    assert drive.Status.startswith("error") and "z_circular" in drive.Status
    assert drive.Shape.Volume == pytest.approx(volume)
    path = str(tmp_path / "bad.FCStd")
    name = drive.Name
    drive.Document.saveAs(path)
    App.closeDocument(drive.Document.Name)
    doc2 = App.openDocument(path)
    try:
        obj = doc2.getObject(name)
        assert obj.Shape.Volume == pytest.approx(volume)
        assert obj.ZCircular == 201  # the bad value is kept for the user to fix
    finally:
        App.closeDocument(doc2.Name)


def test_save_close_reopen_same_shape(drive, tmp_path):
    volume, box = drive.Shape.Volume, drive.Shape.BoundBox
    path = str(tmp_path / "drive.FCStd")
    drive.Document.saveAs(path)
    name = drive.Name
    App.closeDocument(drive.Document.Name)
    doc = App.openDocument(path)
    try:
        obj = doc.getObject(name)
        assert obj.Proxy is not None  # the feature is live again, not a frozen shape
        assert obj.Shape.Volume == pytest.approx(volume, rel=1e-9)
        assert obj.Shape.BoundBox.isInside(box.Center)
        obj.touch()
        doc.recompute()
        assert obj.Status == "ok" and obj.Shape.Volume == pytest.approx(volume, rel=1e-9)
    finally:
        App.closeDocument(doc.Name)


def test_restore_adds_missing_properties(drive):
    drive.removeProperty("MeshingOutGap")
    drive.Proxy.onDocumentRestored(drive)
    drive.Proxy.onDocumentRestored(drive)  # idempotent
    assert "MeshingOutGap" in drive.PropertiesList


def test_an_older_files_wave_generator_list_gains_the_new_ones(drive):
    """A file saved with two wave generators reopens with every one, its own kept;
    a roller drive then recomputes with its rollers as the wave-generator body."""
    from freecad_harmonic.core.design import PARAMS

    drive.WaveGenerator = ["ellipse", "cosine"]
    drive.WaveGenerator = "cosine"
    drive.Proxy._ensure_properties(drive)
    choices = next(p.choices for p in PARAMS if p.key == "wave_generator")
    assert drive.getEnumerationsOfProperty("WaveGenerator") == list(choices)
    assert drive.WaveGenerator == "cosine"
    drive.WaveGenerator = "four_rollers"
    drive.ContactAngle = 25.0
    drive.ShowWaveGenerator = True
    drive.Document.recompute()
    assert drive.Status.startswith("ok"), drive.Status
    assert len(drive.Document.getObject(drive.WaveGeneratorBody).Shape.Solids) == 4


def test_spreadsheet_expressions_drive_the_solid(drive):
    doc = drive.Document
    sheet = doc.addObject("Spreadsheet::Sheet", "Sheet")
    sheet.set("A1", "1.0")
    sheet.setAlias("A1", "omega")
    sheet.set("A2", "202")
    sheet.setAlias("A2", "zr")
    drive.setExpression("OmegaStar", "Sheet.omega")
    drive.setExpression("ZCircular", "Sheet.zr")
    doc.recompute()
    before = drive.Shape.Volume
    sheet.set("A1", "1.2")
    doc.recompute()
    assert drive.OmegaStar == pytest.approx(1.2)
    assert drive.Shape.Volume != pytest.approx(before, rel=1e-6)


def test_undo_restores_the_earlier_shape(drive):
    doc = drive.Document
    doc.UndoMode = 1
    before = drive.Shape.Volume
    doc.openTransaction("omega")
    drive.OmegaStar = 1.2
    doc.commitTransaction()
    doc.recompute()
    assert drive.Shape.Volume != pytest.approx(before, rel=1e-6)
    doc.undo()
    doc.recompute()
    assert drive.OmegaStar == pytest.approx(1.0)
    assert drive.Shape.Volume == pytest.approx(before, rel=1e-9)
    doc.redo()
    doc.recompute()
    assert drive.OmegaStar == pytest.approx(1.2)


def test_inside_app_part_and_through_a_link(drive, tmp_path):
    doc = drive.Document
    part = doc.addObject("App::Part", "Assembly")
    part.addObject(drive)
    part.Placement = App.Placement(App.Vector(5, 0, 0), App.Rotation())
    doc.recompute()
    doc.saveAs(str(tmp_path / "assembly.FCStd"))  # a link needs a saved document
    assert drive.getGlobalPlacement().Base.x == pytest.approx(5)
    other = App.newDocument("fh_link")
    other.saveAs(str(tmp_path / "uses_drive.FCStd"))
    try:
        link = other.addObject("App::Link", "DriveLink")
        link.LinkedObject = drive
        other.recompute()
        assert link.Shape.Volume == pytest.approx(drive.Shape.Volume, rel=1e-9)
    finally:
        App.closeDocument(other.Name)


def test_custom_tooth_from_a_sketch_matches_the_same_points(doc):
    """A tooth drawn in a sketch gives the same circular spline as its points in JSON."""
    import Part
    from freecad_harmonic.cad import make_harmonic_drive
    from freecad_harmonic.core import Design, run_design
    pts = [(-0.3, -0.2), (-0.2, -0.2), (-0.12, -0.05), (-0.06, 0.12), (0.06, 0.12),
           (0.12, -0.05), (0.2, -0.2), (0.3, -0.2)]
    sk = doc.addObject("Sketcher::SketchObject", "FlexTooth")
    for a, b in zip(pts[:-1], pts[1:]):
        sk.addGeometry(Part.LineSegment(App.Vector(*a, 0), App.Vector(*b, 0)), False)
    doc.recompute()
    drive = make_harmonic_drive(doc, ToothForm="custom", CustomSketch=sk)
    assert drive.Status == "ok", drive.Status
    ref = run_design(Design.from_dict({"tooth": {"form": "custom", "points": [list(p) for p in pts]}}))
    got = drive.Proxy.result(drive)
    assert np.max(np.abs(got.boundary.r - ref.boundary.r)) < 1e-9


def test_a_refused_fit_keeps_the_last_good_shape(drive):
    """The classic polynomial penetrates the default design: the engine refuses it in
    one line, Status says so and the solid stays."""
    volume = drive.Shape.Volume
    drive.FitMethod = "polynomial"
    drive.Document.recompute()
    assert drive.Status.startswith("error: fit_method: polynomial fit refused")
    assert "\n" not in drive.Status
    assert drive.Shape.Volume == pytest.approx(volume, rel=1e-12)
    drive.FitMethod = "bspline"
    drive.Document.recompute()
    assert drive.Status == "ok"


def test_sharp_custom_tooth_gives_a_valid_solid_with_split_flanks(doc, tmp_path):
    from freecad_harmonic.cad import make_harmonic_drive
    pts = tmp_path / "sharp.csv"
    pts.write_text("x,y\n-0.30,-0.18\n-0.20,-0.18\n-0.09,0.16\n0.09,0.16\n0.20,-0.18\n0.30,-0.18\n")
    drive = make_harmonic_drive(doc, ToothForm="custom", CustomPoints=str(pts))
    assert drive.Status == "ok", drive.Status
    assert drive.Shape.isValid() and len(drive.Shape.Solids) == 1
    result = drive.Proxy.result(drive)
    splines = [e for e in toothsketch.tooth_space_sketch(drive).Shape.Edges if "BSpline" in type(e.Curve).__name__]
    assert len(splines) == len(result.pieces) - 2 > 2  # one edge per smooth flank piece
    assert drive.MinClearance.Value == pytest.approx(result.figures["min_clearance"], rel=1e-9)
    assert drive.MinClearance.Value > 0
    # a custom tooth's fatigue is not the closed form's to give: no limit, and the reason
    assert drive.FatigueLimit == 0 and [u for u in drive.LoadUnchecked if u.startswith("fatigue: ")]
    assert drive.RatedTorque > 0


def test_cache_follows_the_points_file_content(doc, tmp_path):
    from freecad_harmonic.cad import make_harmonic_drive
    pts = tmp_path / "t.csv"
    pts.write_text("-0.30,-0.18\n-0.20,-0.18\n-0.09,0.16\n0.09,0.16\n0.20,-0.18\n0.30,-0.18\n")
    drive = make_harmonic_drive(doc, ToothForm="custom", CustomPoints=str(pts))
    before = drive.Shape.Volume
    pts.write_text("-0.30,-0.18\n-0.20,-0.18\n-0.08,0.16\n0.08,0.16\n0.20,-0.18\n0.30,-0.18\n")  # thinner tip
    drive.touch()
    doc.recompute()
    assert drive.Status == "ok" and drive.Shape.Volume != pytest.approx(before, rel=1e-9)


def test_children_live_in_the_drives_part_and_move_with_it(doc):
    part = doc.addObject("App::Part", "Part")
    drive = feature.make_harmonic_drive(doc, ZFlex=60, ZCircular=62, Module=0.5, FaceWidth=3.0, ShowFlexspline=True,
                                ShowWaveGenerator=True)
    part.addObject(drive)
    drive.touch()
    doc.recompute()
    children = [doc.getObject(getattr(drive, p)) for p in ("FlexsplineBody", "WaveGeneratorBody", "ToothSpaceSketch")]
    assert all(c in part.Group for c in children)
    part.Placement = App.Placement(App.Vector(10, -4, 7), App.Rotation(App.Vector(1, 0, 0), 90))
    doc.recompute()
    want = drive.getGlobalPlacement()
    assert want.Base == part.Placement.Base
    for c in children:
        got = c.getGlobalPlacement()
        assert (got.Base - want.Base).Length < 1e-9 and got.Rotation.isSame(want.Rotation, 1e-12)


def test_generated_sketch_is_marked_and_edits_are_reported(drive):
    import Part
    sketch = toothsketch.tooth_space_sketch(drive)
    assert "generated" in sketch.Label2 and sketch.getEditorMode("Geometry") == ["ReadOnly"]
    sketch.addGeometry(Part.LineSegment(App.Vector(0, 0, 0), App.Vector(1, 1, 0)), False)
    sketch.recompute()
    drive.touch()
    drive.Document.recompute()
    assert drive.Status.startswith("ok; the edits to the generated sketch")
    result = drive.Proxy.result(drive)
    assert len(sketch.Geometry) == len(result.pieces)  # the edit is gone
    drive.touch()
    drive.Document.recompute()
    assert drive.Status == "ok"  # nothing edited since


def test_a_pancake_drive_builds_its_dynamic_spline_beside_the_fixed_one(doc):
    """Drive pancake: a dynamic spline of Z_F teeth from its own envelope, one valid solid
    from z = b to 2 b, the flexspline as wide as both; the teeth of neither spline meet
    the flexspline's (CheckInterference covers both); back to standard, it is gone."""
    from freecad_harmonic.cad import make_harmonic_drive

    drive = make_harmonic_drive(doc, Drive="pancake", Module=0.5, ZFlex=100, ZCircular=102, ShowFlexspline=True,
                                CheckInterference=True)
    doc.recompute()
    assert drive.Status.startswith("ok"), drive.Status
    ds, fs = doc.getObject(drive.DynamicSplineBody), doc.getObject(drive.FlexsplineBody)
    b = drive.Shape.BoundBox.ZLength
    assert ds.Shape.isValid() and len(ds.Shape.Solids) == 1
    assert (ds.Shape.BoundBox.ZMin, ds.Shape.BoundBox.ZMax) == pytest.approx((b, 2 * b), abs=1e-9)
    assert fs.Shape.BoundBox.ZLength == pytest.approx(2 * b, abs=1e-9)
    assert drive.InterferenceAt.startswith("none of both splines"), drive.InterferenceAt
    # its tips (the ends of its tip arcs are vertices): the dynamic profile's smallest radius, not the fixed one's
    result = drive.Proxy.result(drive)
    tip = np.hypot(*np.asarray(result.dynamic.profile).T).min()
    assert min(math.hypot(v.X, v.Y) for v in ds.Shape.Vertexes) == pytest.approx(tip, abs=1e-6)
    assert abs(tip - np.hypot(*np.asarray(result.profile).T).min()) > 1e-3
    name = ds.Name
    drive.Drive = "standard"
    doc.recompute()
    assert drive.DynamicSplineBody == "" and doc.getObject(name) is None
