"""Wave-generator kinematics against independent numerics."""
import numpy as np
import pytest
from scipy.integrate import quad

from freecad_harmonic.core import Design
from freecad_harmonic.core import flexspline
from freecad_harmonic.core.kinematics import wave_generator
from hypothesis import given, settings, strategies as st


def test_minor_axis_from_numeric_perimeter():
    d = Design.from_dict({"neutral_offset": 0.0})  # r_m = r_F = 20 mm, the example's
    a, b = d.a, d.b
    t = np.linspace(0, 2 * np.pi, 400001)
    pts = np.column_stack([a * np.cos(t), b * np.sin(t)])
    perimeter = np.hypot(*np.diff(pts, axis=0).T).sum()
    assert perimeter == pytest.approx(2 * np.pi * d.r_m, rel=1e-9)
    assert abs(b - (d.r_m - d.w0)) > 1e-3  # not the naive r_m - w0
    assert b == pytest.approx(19.798995, abs=1e-6)  # the worked example: a = 20.2 mm, perimeter 2 pi 20 mm


@pytest.mark.parametrize("phi_deg", [5, 30, 45, 60, 89])
def test_ellipse_arc_length_by_quadrature(phi_deg):
    d = Design()
    wg = wave_generator(d)
    phi = np.radians(phi_deg)
    pose = wg.pose(np.array([phi]))
    a, b = d.a, d.b

    def rho(p1):
        return a * b / np.sqrt(b * b + (a * a - b * b) * np.sin(p1) ** 2)

    def speed(p1, h=1e-6):
        return np.hypot(rho(p1), (rho(p1 + h) - rho(p1 - h)) / (2 * h))

    s, _ = quad(speed, 0.0, pose.phi1[0], epsabs=1e-13, epsrel=1e-13)
    assert s == pytest.approx(d.r_m * phi, rel=1e-9)
    assert pose.rho[0] == pytest.approx(rho(pose.phi1[0]), rel=1e-13)


@pytest.mark.parametrize("model,tol", [("ellipse", 1e-9), ("cosine", 3e-4)])
def test_tooth_axis_is_normal_to_neutral_curve(model, tol):
    """The tooth axis psi + phi2 equals the direction of the numeric outward normal."""
    d = Design(wave_generator=model)
    wg = wave_generator(d)
    phi = np.radians(np.linspace(-85, 85, 35))
    h = 1e-6

    def point(p):
        pose = wg.pose(p)
        return np.column_stack([pose.rho * np.sin(pose.phi1), pose.rho * np.cos(pose.phi1)])

    tangent = (point(phi + h) - point(phi - h)) / (2 * h)  # clockwise travel
    normal = np.column_stack([-tangent[:, 1], tangent[:, 0]])  # left of clockwise = outward
    normal_angle = np.arctan2(normal[:, 0], normal[:, 1])
    pose = wg.pose(phi)
    axis_angle = pose.psi + wg.z_ratio * phi  # back from the circular-spline frame
    # the cosine model's mu is first-order thin-ring theory: it agrees to O((w0/r)^2)
    assert np.max(np.abs(axis_angle - normal_angle)) < tol
    inside = (phi > 0) & (phi < np.pi / 2)
    assert np.all(pose.psi[inside] - pose.gamma[inside] > 0)  # mu > 0 for 0 < phi < 90 deg


@settings(max_examples=25, deadline=None)
@given(angle=st.floats(-720.0, 720.0), z_flex=st.integers(40, 400), diff=st.sampled_from([2, 4]),
       wave=st.sampled_from(["ellipse", "cosine"]))
def test_the_instant_of_a_wave_generator_angle(angle, z_flex, diff, wave):
    """core.flexspline.progress puts the major axis (the neutral curve's farthest point,
    found by sampling it) at the angle; the mean displacement of the deformed teeth from
    their undeformed places (the wave's own part averages out over the whole ring) is
    the flexspline's turn, -output_turn clockwise, the textbook ratio
    -(Z_R - Z_F) / Z_F of the input with the circular spline fixed."""
    d = Design.from_dict({"z_flex": z_flex, "z_circular": z_flex + diff, "wave_generator": wave})
    wg = wave_generator(d)
    s = flexspline.progress(d, angle)
    curve = flexspline.neutral_offset_curve(wg, 0.0, s, samples=20000)
    far = curve[np.argmax(np.hypot(*curve.T))]
    axis = np.degrees(np.arctan2(far[0], far[1]))  # clockwise from +Y
    assert (axis - angle + 90.0) % 180.0 - 90.0 == pytest.approx(0.0, abs=0.05)
    placed = flexspline.tooth_poses(d, wg, s, True)
    home = 2 * np.pi * np.arange(d.z_flex) / d.z_flex
    shift = np.angle(np.exp(1j * (placed.theta - home)))  # each tooth's displacement in (-pi, pi]
    turn = np.angle(np.mean(np.exp(1j * shift)))
    right_hand_input = -angle
    expected = np.radians(-(right_hand_input * -(d.z_circular - d.z_flex) / d.z_flex))  # clockwise
    assert np.angle(np.exp(1j * (turn - expected))) == pytest.approx(0.0, abs=1e-6)
    assert flexspline.output_turn(d, angle) == pytest.approx(right_hand_input * -(d.z_circular - d.z_flex) / d.z_flex)


def test_tooth_ring_levels_of_a_ring_and_a_cup():
    """A ring: its two ends at omega*; a cup: the ends at L - b and L, omega* growing in
    proportion to the distance from the diaphragm (the coning law)."""
    from freecad_harmonic.core import run_design

    ring = run_design(Design())
    levels = flexspline.tooth_ring_levels(ring.design, ring)
    assert [w for _, w, _ in levels] == [ring.design.omega_star] * 2
    cup = Design.from_dict({"body_type": "cup"})
    (z0, w0, _), (z1, w1, _) = flexspline.tooth_ring_levels(cup, ring)
    assert (z0, z1) == pytest.approx((cup.length - cup.face_width, cup.length))
    assert w1 / w0 == pytest.approx(z1 / z0)
