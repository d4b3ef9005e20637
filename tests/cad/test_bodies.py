"""Flexspline and wave-generator bodies, and the 3D interference check."""
import pytest

from .conftest import freecad

App = freecad()

from freecad_harmonic.cad import bodies, make_harmonic_drive


@pytest.fixture
def full(doc):
    return make_harmonic_drive(doc, ShowFlexspline=True, ShowWaveGenerator=True)


def test_bodies_are_valid_concentric_and_follow_the_placement(full):
    doc = full.Document
    fs, wg = doc.getObject(full.FlexsplineBody), doc.getObject(full.WaveGeneratorBody)
    assert fs.Shape.isValid() and wg.Shape.isValid() and len(wg.Shape.Solids) == 2
    for shape in (fs.Shape, wg.Shape, full.Shape):
        c = shape.BoundBox.Center
        assert abs(c.x) < 0.05 and abs(c.y) < 0.05  # about the axis (the WG is elliptical)
    # the flexspline ring sits inside the circular spline's tip circle radius + tooth height
    assert fs.Shape.BoundBox.XMax < full.Shape.BoundBox.XMax
    full.Placement = App.Placement(App.Vector(3, 4, 5), App.Rotation(App.Vector(0, 0, 1), 30))
    for child in (fs, wg):
        assert child.Placement.Base == full.Placement.Base
        assert child.Placement.Rotation.Angle == pytest.approx(full.Placement.Rotation.Angle)


def test_deformed_flexspline_does_not_interfere(full):
    for angle in (0.0, 0.9, 45.0):  # major axis at a tooth space, half a pitch on, far on
        assert full.Proxy.interference(full, angle) < bodies.INTERFERENCE_TOLERANCE


def test_interference_check_sees_a_fat_tooth(full):
    """A flexspline tooth 3% wider than the one the circular spline was cut for collides."""
    result = full.Proxy.result(full)
    d = result.design
    fat = result.outline * [1.03, 1.0]
    local = full.Shape.copy()
    local.Placement = App.Placement()
    from freecad_harmonic.core.kinematics import wave_generator
    volume = bodies.interference_volume(local, d, wave_generator(d), fat,
                                        bodies.tooth_curve(fat, 0.02 * d.module, d.r_m, d.module),
                                        full.FaceWidth.Value)
    assert volume > 100 * bodies.INTERFERENCE_TOLERANCE
