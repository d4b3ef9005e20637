"""The animation's scene (gui.meshing_scene, numpy only): a roller or disc wave
generator is drawn as its rollers or discs, where the wave-generator body puts them."""
import numpy as np
import pytest

from freecad_harmonic.core import Design
from freecad_harmonic.core.kinematics import rolling_elements, wave_generator
from freecad_harmonic.gui import meshing_scene as scene


@pytest.mark.parametrize("kind, count", [("two_rollers", 2), ("four_rollers", 4), ("disc", 2), ("cam", None)])
def test_rolling_wave_generators_are_drawn_as_their_circles(kind, count):
    """Each roller or disc: two rings of ROUND_POINTS at the circle of rolling_elements
    turned by the wave generator's own turn (z_ratio x progress, clockwise), at the ends
    of the face width (a disc over its half); its faces index those rings only. A cam
    draws its end rings and its bore, not its outside (the flexspline's bore)."""
    d = Design(module=0.5, z_flex=100, z_circular=102, wave_generator=kind)
    wg = wave_generator(d)
    width = 5.0
    geometry = scene.Geometry(d, _curve(d), d.bore_offset, width)
    angle = 37.0
    points = geometry.wave_generator(angle, 0.5 * d.r_m)
    faces = geometry.round_faces()
    m = scene.ROUND_POINTS
    assert faces.max() < len(points)
    if count is None:
        assert len(points) == 4 * m
        # no face of the cam on the flexspline's bore (rings 0 and 2, the cam's outside):
        # the flexspline draws that surface; a second polygon of it speckles the picture
        quads = faces.reshape(-1, 5)[:, :4]
        on_bore = (quads % (2 * m) < m).all(axis=1)
        assert not on_bore.any() and len(quads) == 3 * m
        # each end-ring quad radial: the bore's point k at the polar angle of the cam's
        for end in (0, 2 * m):
            cam, hole = points[end:end + m], points[end + m:end + 2 * m]
            turn = np.arctan2(cam[:, 0], cam[:, 1]) - np.arctan2(hole[:, 0], hole[:, 1])
            assert np.abs(np.angle(np.exp(1j * turn))).max() < 1e-9
            assert np.allclose(np.hypot(hole[:, 0], hole[:, 1]), 0.5 * d.r_m)
        return
    assert len(points) == 2 * m * count
    progress = np.radians(angle) * d.z_circular / d.z_flex
    turn = wg.z_ratio * progress
    for k, (x, y, r) in enumerate(rolling_elements(d, wg)):
        cx, cy = x * np.cos(turn) + y * np.sin(turn), -x * np.sin(turn) + y * np.cos(turn)
        for end in range(2):
            ring = points[2 * m * k + m * end: 2 * m * k + m * (end + 1)]
            assert np.allclose(np.hypot(ring[:, 0] - cx, ring[:, 1] - cy), r, atol=1e-9)
            z = ring[0, 2]
            assert np.allclose(ring[:, 2], z)
            if kind == "disc":
                assert z == pytest.approx((k + end) * width / 2)
            else:
                assert z == pytest.approx(end * width)


def _curve(design):
    """A stand-in tooth outline (the wave generator's drawing does not use it)."""
    from freecad_harmonic.core.fitting import FitCurve

    m = design.module
    return FitCurve(1, np.array([0.0, 0.0, 1.0, 1.0]), np.array([[-0.7 * m, -m], [0.0, 0.8 * m]]))
