"""Wave-generator kinematics against independent numerics."""
import numpy as np
import pytest
from scipy.integrate import quad

from freecad_harmonic.core import Design
from freecad_harmonic.core.kinematics import wave_generator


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
