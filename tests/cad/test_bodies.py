"""Flexspline and wave-generator bodies, and the 3D interference check."""
import math

import pytest

from .conftest import freecad

App = freecad()

from freecad_harmonic.cad import bodies, interference, make_harmonic_drive


@pytest.fixture
def full(doc):
    return make_harmonic_drive(doc, ShowFlexspline=True, ShowWaveGenerator=True)


def test_bodies_are_valid_concentric_and_follow_the_placement(full):
    doc = full.Document
    fs, wg = doc.getObject(full.FlexsplineBody), doc.getObject(full.WaveGeneratorBody)
    assert fs.Shape.isValid() and wg.Shape.isValid() and len(wg.Shape.Solids) == 2 and len(fs.Shape.Solids) == 1
    for shape in (fs.Shape, wg.Shape, full.Shape):
        c = shape.BoundBox.Center
        assert abs(c.x) < 0.05 and abs(c.y) < 0.05  # about the axis (the WG is elliptical)
    # the flexspline ring sits inside the circular spline's tip circle radius + tooth height
    assert fs.Shape.BoundBox.XMax < full.Shape.BoundBox.XMax
    full.Placement = App.Placement(App.Vector(3, 4, 5), App.Rotation(App.Vector(0, 0, 1), 30))
    for child in (fs, wg):
        assert child.Placement.Base == full.Placement.Base
        assert child.Placement.Rotation.Angle == pytest.approx(full.Placement.Rotation.Angle)


def test_bearing_thickness_draws_the_bearing_and_a_bad_one_keeps_the_shape(full):
    """BearingThickness sets the bearing's band (its area ~ perimeter x t_b: twice the
    thickness, about twice the volume); an impossible one is one line in Status, naming
    the key, and the bodies stay as they were."""
    doc = full.Document
    wg = doc.getObject(full.WaveGeneratorBody)
    d = full.Proxy.result(full).design
    cam, bearing = wg.Shape.Solids
    t_b = d.bearing
    full.BearingThickness = 2 * t_b
    doc.recompute()
    thick = wg.Shape.Solids[1].Volume
    assert full.Status.startswith("ok")
    band = lambda t: 2 * math.pi * d.r_m * t - math.pi * t ** 2  # noqa: E731  (Steiner, bore perimeter ~ 2 pi r_m)
    assert thick / bearing.Volume == pytest.approx(band(2 * t_b) / band(t_b), rel=0.02)
    assert wg.Shape.Solids[0].Volume + thick == pytest.approx(cam.Volume + bearing.Volume, rel=1e-6)
    full.BearingThickness = d.r_m
    doc.recompute()
    assert full.Status.startswith("error") and "bearing_thickness" in full.Status and "\n" not in full.Status
    assert wg.Shape.Solids[1].Volume == pytest.approx(thick)


def test_deformed_flexspline_does_not_interfere(full):
    d = full.Proxy.result(full).design
    # major axis at a tooth space, half a pitch on, far on
    for found in full.Proxy.interference(full, [0.0, 0.9, 45.0]):
        assert found.volume < interference.tolerance(d) and found.where is None


def test_interference_check_sees_a_fat_tooth(full):
    """A flexspline tooth 3% wider than the one the circular spline was cut for
    collides; the volume agrees with an independent polygon computation (shapely) of
    the fat tooth outline against the sampled profile at the same angle."""
    import dataclasses
    import numpy as np
    from shapely.geometry import Polygon
    from shapely.ops import unary_union
    from freecad_harmonic.core.flexspline import place_points, tooth_poses
    from freecad_harmonic.core.kinematics import wave_generator
    result = full.Proxy.result(full)
    d = result.design
    fat = dataclasses.replace(result, outline=result.outline * [1.03, 1.0])
    local = full.Shape.copy()
    local.Placement = App.Placement()
    curve = bodies.tooth_curve(fat.outline, 0.02 * d.module, d.r_m, d.module)
    found = interference.check(local, d, fat, None, lambda o: curve, 0.0)
    assert found.volume > 100 * interference.tolerance(d) and found.where is not None
    # independent: the circular spline's material as a polygon of the engine's profile,
    # patterned, against the fat outline's polygons placed by the same kinematics
    space = result.profile
    cs_bore = []
    for k in range(d.z_circular):
        a = 2 * np.pi * k / d.z_circular  # clockwise, like the profile's own polar order
        c, s = np.cos(a), np.sin(a)
        cs_bore.append(space @ np.array([[c, -s], [s, c]]))
    bore = Polygon(np.vstack(cs_bore))
    ring = Polygon([(30 * np.sin(t), 30 * np.cos(t)) for t in np.linspace(0, 2 * np.pi, 2000)]).difference(bore)
    ox, oy = place_points(fat.outline, tooth_poses(d, wave_generator(d), 0.0, True))
    teeth = unary_union([Polygon(np.column_stack([x, y])) for x, y in zip(ox, oy)])
    expected = ring.intersection(teeth).area * full.Shape.BoundBox.ZLength
    assert found.volume == pytest.approx(expected, rel=0.05)
