"""The drive's bodies as solids: ring flexspline and wave generator at 80 to 400 teeth
(one valid solid each, exact volume against an independent polygon), cup and hat
bodies (valid single solids that survive a STEP round trip, dimensions from the
stated proportions), and the interference check of a coned cup."""
import math
import os

import numpy as np
import pytest

from .conftest import freecad

App = freecad()
import Part  # noqa: E402

from freecad_harmonic.core import Design, run_design  # noqa: E402
from freecad_harmonic.core.kinematics import wave_generator  # noqa: E402
from freecad_harmonic.cad import bodies, flexbody, interference, make_harmonic_drive, shapes  # noqa: E402


def chain_points(wire, deflection):
    """The wire's points in the order of the chain (each edge turned to continue it)."""
    edges = wire.OrderedEdges
    out = []
    for e in edges:
        pts = e.discretize(Deflection=deflection)
        if out:
            if (pts[0] - out[-1]).Length > (pts[-1] - out[-1]).Length:
                pts = pts[::-1]
        elif len(edges) > 1:
            nxt = [v.Point for v in edges[1].Vertexes]
            if min((pts[0] - q).Length for q in nxt) < min((pts[-1] - q).Length for q in nxt):
                pts = pts[::-1]
        out += pts
    return np.array([[p.x, p.y] for p in out])


def polygon_section_area(solid, deflection=1e-6):
    """Area of the solid's bottom end faces from dense polygons of their wires (shapely)."""
    from shapely.geometry import Polygon
    z0 = solid.BoundBox.ZMin
    total = 0.0
    for f in solid.Faces:
        if isinstance(f.Surface, Part.Plane) and abs(f.BoundBox.ZMax - z0) < 1e-9:
            areas = sorted((Polygon(chain_points(w, deflection)).area for w in f.Wires), reverse=True)
            total += areas[0] - sum(areas[1:])
    return total


def tooth(d, outline):
    return bodies.tooth_curve(outline, 0.02 * d.module, d.r_m, d.module)


def test_counter_clockwise_is_the_wires_own_direction_round_z():
    """shapes.counter_clockwise (the edges' exact integrals, signed by their
    orientation in the wire) against the shoelace of the wire's polyline in the order
    OCC runs it (Wire.discretize follows the wire), on every end-face wire of a ring
    flexspline (B-spline teeth, lines, arcs) and a circle and a square, each both ways."""
    d = Design.from_dict({"z_flex": 80, "z_circular": 82, "module": 1.0})
    fs = bodies.flexspline(d, wave_generator(d), tooth(d, run_design(d).outline), 3.0, deformed=True)
    wires = [w for f in fs.Faces if isinstance(f.Surface, Part.Plane) for w in f.Wires]
    wires.append(Part.Wire(Part.Circle(App.Vector(1, 2, 0), App.Vector(0, 0, 1), 2).toShape()))
    corners = [App.Vector(*p) for p in ((0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 0))]
    wires.append(Part.makePolygon(corners))
    assert len(wires) >= 4
    seen = set()
    for wire in wires:
        for w in (wire, wire.reversed()):
            pts = np.array([[p.x, p.y] for p in w.discretize(Deflection=1e-4)])
            shoelace = 0.5 * np.sum(pts[:, 0] * np.roll(pts[:, 1], -1) - np.roll(pts[:, 0], -1) * pts[:, 1])
            assert abs(shoelace) > 1e-3
            assert shapes.counter_clockwise(w) == (shoelace > 0)
            seen.add(shoelace > 0)
    assert seen == {True, False}


# the two large sizes once a suite each (tests/conftest.py, once_on), the two small on both
@pytest.mark.parametrize("z_flex, module", [(80, 1.0), (100, 0.2),
                                            pytest.param(120, 0.2, marks=pytest.mark.once_on("1.0")),
                                            pytest.param(400, 0.2, marks=pytest.mark.once_on("0.20"))])
def test_ring_flexspline_and_wave_generator_are_single_valid_solids(z_flex, module):
    d = Design.from_dict({"z_flex": z_flex, "z_circular": z_flex + 2, "module": module})
    r = run_design(d)
    wg = wave_generator(d)
    width = 3.0
    for deformed in (True, False):
        fs = bodies.flexspline(d, wg, tooth(d, r.outline), width, deformed=deformed)
        assert fs.isValid() and len(fs.Solids) == 1 and fs.isClosed()
        exact = shapes.prism_volume(fs, width)
        assert exact == pytest.approx(polygon_section_area(fs) * width, rel=1e-4)
    gen = bodies.wave_generator(d, wg, width)
    assert gen.isValid() and len(gen.Solids) == 2
    cam, bearing = gen.Solids
    for part in (cam, bearing):
        assert part.isValid() and part.isClosed()
        assert shapes.prism_volume(part, width) == pytest.approx(polygon_section_area(part) * width, rel=1e-4)
        assert part.Volume == pytest.approx(shapes.prism_volume(part, width), rel=1e-4)  # smooth: OCC agrees
        # turned parts look turned: two end faces, one face inside, one outside (no seams)
        assert len(part.Faces) == 4 and len([f for f in part.Faces if isinstance(f.Surface, Part.Plane)]) == 2
    # the bearing is the band between two parallel curves t_b apart: area = L_outer t_b - pi t_b^2
    # (Steiner), L_outer the perimeter of the flexspline's bore, measured here on a fine polyline
    from freecad_harmonic.core.flexspline import neutral_offset_curve

    t_b = d.bearing
    bore = neutral_offset_curve(wg, d.bore_offset, 0.0, samples=20000)
    perimeter = np.hypot(*np.diff(np.vstack([bore, bore[:1]]), axis=0).T).sum()
    assert bearing.Volume / width == pytest.approx(perimeter * t_b - math.pi * t_b ** 2, rel=1e-3)
    # together they fill the ring from the cam's bore to the flexspline's bore: no overlap, no gap
    x, y = bore.T
    inside = 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))) - math.pi * (bodies.CAM_BORE * d.r_m) ** 2
    assert (cam.Volume + bearing.Volume) / width == pytest.approx(inside, rel=1e-5)
    with pytest.raises(Exception, match="bearing_thickness"):
        bodies.wave_generator(d.replace(bearing_thickness=d.r_m), wg, width)


@pytest.mark.parametrize("kind", ["cam", "cam_polynomial", "two_rollers", "four_rollers", "disc"])
def test_real_wave_generators_are_drawn_as_built(kind):
    """A cam: cam and bearing, the cam's outline the cam the neutral curve was made from
    (semi-axes a - d and b - d on the axes, d = t_b + the bore's depth below the neutral
    layer). Rollers and discs: one cylinder each (pi r^2 x its width), touching the
    flexspline's bore and never crossing it (shapely on a dense bore polygon)."""
    from shapely.geometry import Point, Polygon
    from freecad_harmonic.core.flexspline import neutral_offset_curve
    from freecad_harmonic.core.kinematics import rolling_elements

    d = Design(wave_generator=kind)
    wg = wave_generator(d)
    width = 2.0
    gen = bodies.wave_generator(d, wg, width)
    assert gen.isValid()
    if kind.startswith("cam"):
        cam, bearing = gen.Solids
        off = d.bearing - d.bore_offset
        box = cam.optimalBoundingBox(False)  # the curves' extent (BoundBox holds the poles)
        assert box.YMax == pytest.approx(d.a - off, abs=1e-5) and box.XMax == pytest.approx(d.b - off, abs=1e-4)
        return
    circles = rolling_elements(d, wg)
    assert len(gen.Solids) == len(circles)
    share = 0.5 if kind == "disc" else 1.0
    for solid, (x, y, r) in zip(gen.Solids, circles):
        assert solid.Volume == pytest.approx(math.pi * r * r * width * share, rel=1e-9)
        assert solid.BoundBox.Center.x == pytest.approx(x, abs=1e-9)
    bore = Polygon(neutral_offset_curve(wg, d.bore_offset, samples=20000))
    for x, y, r in circles:
        disc = Point(x, y).buffer(r, 2048)
        assert disc.difference(bore).area < 1e-6 * disc.area  # inside the bore
        assert bore.exterior.distance(Point(x, y)) == pytest.approx(r, abs=1e-4 * d.module)  # touching it


def test_stl_is_small_closed_and_within_its_tolerance(drive, tmp_path):
    """The circular spline's STL, at the default chord tolerance (m / 50, the finest
    allowed) and at the coarsest (m / 10): one closed, oriented mesh without
    non-manifold edges or self-intersections, its volume within tolerance x perimeter x
    width of the exact one (every chord is within the tolerance of the section's
    boundary), a few MB; the coarse one has fewer facets (chords grow as the square root
    of the tolerance)."""
    import Mesh
    from freecad_harmonic.cad.headless import STL_RANGE, STL_TOLERANCE, export_stl

    m = drive.Proxy.result(drive).design.module
    box = drive.Shape.BoundBox
    bottom = [f for f in drive.Shape.Faces if isinstance(f.Surface, Part.Plane) and abs(f.BoundBox.ZMax - box.ZMin) < 1e-9]
    perimeter = sum(e.Length for f in bottom for e in f.Edges) / 2  # below the boundary's length: a stricter bound
    facets = []
    for tol in (0.0, STL_RANGE[1] * m):
        path = tmp_path / f"cs_{tol:g}.stl"
        export_stl(drive.Shape, str(path), m, tol)
        mesh = Mesh.Mesh(str(path))
        assert mesh.isSolid() and not mesh.hasNonManifolds() and not mesh.hasSelfIntersections()
        assert abs(mesh.Volume - drive.CircularSplineVolume.Value) < (tol or STL_TOLERANCE * m) * perimeter * box.ZLength
        assert path.stat().st_size < 5e6
        facets.append(mesh.CountFacets)
    assert facets[1] < 0.8 * facets[0]


def test_a_bad_stl_tolerance_is_one_line_before_anything_is_built(tmp_path):
    import subprocess
    import sys

    out = tmp_path / "o"
    repo = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    proc = subprocess.run([sys.executable, "-m", "freecad_harmonic", "build", "--stl", "--stl-tolerance", "5",
                           "--out", str(out)], cwd=repo, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "stl_tolerance" in lines[0] and "0.004 to 0.02 mm" in lines[0]  # m / 50 to m / 10
    assert not out.exists()


def test_circular_spline_step_round_trip(drive, tmp_path):
    """Read back as one valid solid of the same few faces (the end faces in sectors)."""
    path = str(tmp_path / "cs.step")
    drive.Shape.exportStep(path)
    back = Part.read(path)
    assert len(back.Solids) == 1 and back.isValid()
    assert len(back.Faces) == len(drive.Shape.Faces) <= 4 * drive.ZCircular + 2
    assert shapes.prism_volume(back, drive.Shape.BoundBox.ZLength) == pytest.approx(drive.CircularSplineVolume.Value, rel=1e-9)


SMALL = {"z_flex": 60, "z_circular": 62, "module": 0.3, "face_width": 3.0, "sections": 3}


@pytest.fixture(scope="module", params=["cup", "hat"])
def body_design(request):
    d = Design.from_dict(dict(SMALL, body_type=request.param))
    return d, run_design(d)


# a cup and a hat through STEP on each FreeCAD version, one round and one deformed
# (tests/conftest.py, once_on)
@pytest.mark.parametrize("body_design, deformed", [
    pytest.param(kind, deformed, marks=pytest.mark.once_on(version))
    for kind, deformed, version in (("cup", False, "0.20"), ("hat", True, "0.20"), ("cup", True, "1.0"),
                                    ("hat", False, "1.0"))], indirect=["body_design"])
def test_cup_and_hat_are_valid_single_solids_through_step(body_design, deformed, tmp_path):
    d, r = body_design
    solid = flexbody.flexspline_body(d, r, r.figures["sections"], lambda o: tooth(d, o), deformed=deformed)
    assert solid.isValid() and len(solid.Solids) == 1 and solid.isClosed() and solid.Volume > 0
    path = str(tmp_path / "fs.step")
    solid.exportStep(path)
    back = Part.read(path)
    assert len(back.Solids) == 1 and back.isValid()
    assert back.Volume == pytest.approx(solid.Volume, rel=1e-5)  # (OCC integrates what STEP gives back)
    dims = flexbody.dimensions(d)
    dia = d.module * d.z_flex
    bb = solid.BoundBox
    assert bb.ZMax == pytest.approx(d.face_width)  # the open end is the circular spline's far face
    if d.body_type == "cup":  # diaphragm and hub behind the length L
        assert bb.ZMin == pytest.approx(d.face_width - 0.8 * dia - 0.02 * dia - 0.08 * dia)
    else:  # the flange: 1.4 d across
        assert bb.ZMin == pytest.approx(d.face_width - 0.8 * dia - 0.02 * dia)
        assert bb.XLength == pytest.approx(1.4 * dia, rel=1e-6)
    assert dims.wall_thickness == pytest.approx(0.008 * dia)


def test_coned_body_deforms_at_the_open_end_only(body_design):
    """Deformed, the open end is elliptical (major axis along +Y at angle 0) and the
    diaphragm end round."""
    d, r = body_design
    solid = flexbody.flexspline_body(d, r, r.figures["sections"], lambda o: tooth(d, o), deformed=True)
    z_top = d.face_width
    # the open end's cap, the faces in the plane z = b (a slice just below it took 16 s:
    # OCC cuts each ruled tooth face's polyline slowly)
    top = [f for f in solid.Faces if abs(f.BoundBox.ZMin - z_top) < 1e-9 and abs(f.BoundBox.ZMax - z_top) < 1e-9]
    assert len(top) >= d.z_flex
    bb = Part.Compound(top).BoundBox
    assert bb.YLength > bb.XLength + d.module  # the major axis sits on Y
    rear = solid.slice(App.Vector(0, 0, 1), d.face_width - d.length + 0.05 * d.length)
    rb = Part.Compound(rear).BoundBox
    assert abs(rb.YLength - rb.XLength) < abs(bb.YLength - bb.XLength) / 4


def test_cup_drive_in_the_feature_and_its_interference(doc):
    drive = make_harmonic_drive(doc, BodyType="cup", Sections=3, ShowFlexspline=True, ShowWaveGenerator=True,
                                ZFlex=60, ZCircular=62, Module=0.3, FaceWidth=3.0, CheckInterference=True)
    assert drive.Status == "ok", drive.Status
    fs = doc.getObject(drive.FlexsplineBody)
    assert fs.Shape.isValid() and len(fs.Shape.Solids) == 1 and drive.FlexsplineVolume.Value > 0
    assert drive.InterferenceAt.startswith("none"), drive.InterferenceAt
    # a fat tooth collides somewhere along the coned face width
    import dataclasses
    result = drive.Proxy.result(drive)
    fat = dataclasses.replace(result, outline=result.outline * [1.03, 1.0])
    local = drive.Shape.copy()
    local.Placement = App.Placement()
    found = interference.check(local, result.design, fat, result.figures["sections"],
                               lambda o: tooth(result.design, o), 0.0)
    assert found.volume > 10 * interference.tolerance(result.design)
    assert 0 <= found.where[2] <= drive.Shape.BoundBox.ZLength + 1e-9


def test_freecad_opens_bore_dxf_as_one_object_per_layer(tmp_path):
    """FreeCAD's own DXF importer reads the SPLINE and ARC entities; with its "group
    layers" preference the bore is one object (plus the outer circle), and the bore's
    bounding box is the profile's."""
    import Import
    from freecad_harmonic.report import profile_export
    d = Design.from_dict({"z_flex": 60, "z_circular": 62, "module": 0.5})
    r = run_design(d)
    paths = profile_export.export(r, str(tmp_path), outer_radius=20.0)
    params = App.ParamGet("User parameter:BaseApp/Preferences/Mod/Draft")
    before = params.GetBool("groupLayers", False)
    params.SetBool("groupLayers", True)
    doc = App.newDocument("dxf")
    try:
        try:
            Import.readDXF(paths["dxf"], doc.Name)
        except (RuntimeError, SystemError) as exc:  # FreeCAD 1.0 headless: its importer fails in __import__
            pytest.skip(f"FreeCAD {'.'.join(App.Version()[:2])}'s DXF importer fails without the GUI: {exc}")
        doc.recompute()
        assert 1 <= len(doc.Objects) <= 3
        bore = max(doc.Objects, key=lambda o: len(o.Shape.Edges))
        assert len(bore.Shape.Edges) == d.z_circular * len(r.pieces)
        for x, y in r.profile[::25]:  # tooth space 0 lies on the drawing's curves
            assert bore.Shape.distToShape(Part.Vertex(App.Vector(float(x), float(y), 0)))[0] < 1e-5
    finally:
        params.SetBool("groupLayers", before)
        App.closeDocument(doc.Name)
