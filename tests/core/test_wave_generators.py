"""Real wave generators (cam with a flexible bearing, 3-4-5 cam, rollers, disc) against
independent numerics: the thin-ring Fourier series, each curve rebuilt here from its
definition (dense polylines, numeric arc length and normals), and an independent
brute-force sweep of the envelope."""
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st
from scipy.interpolate import CubicSpline
from scipy.optimize import brentq, minimize_scalar

from freecad_harmonic.core import Design, DesignError, run_design
from freecad_harmonic.core import thinring
from freecad_harmonic.core.kinematics import Pose, rolling_elements, wave_generator
from freecad_harmonic.core.verify import PENETRATION

from . import brute

REAL = ("cam", "cam_polynomial", "two_rollers", "four_rollers", "disc")


# ---- thin-ring theory ------------------------------------------------------------
def fourier(theta, coefficient, terms=3000):
    """sum over even n >= 2 of coefficient(n) cos(n theta) / (n^2 - 1)^2: the inextensible
    ring's displacement under a load whose cos(n theta) coefficient is coefficient(n)
    (w_n = q_n R^4 / (E I (n^2 - 1)^2), Timoshenko & Gere art. 7.4)."""
    n = np.arange(2, 2 * terms + 1, 2)[:, None].astype(float)
    return np.sum(coefficient(n) * np.cos(n * np.asarray(theta, float)[None, :]) / (n ** 2 - 1) ** 2, axis=0)


LOADS = {  # the cos(n theta) coefficient of each generator's load, up to a constant
    "two_rollers": lambda beta: (lambda n: np.ones_like(n)),
    "four_rollers": lambda beta: (lambda n: np.cos(n * beta)),
    # an even pressure p over |theta| < beta and P = p R cot(beta) at its ends
    "disc": lambda beta: (lambda n: np.sin(n * beta) / n + np.cos(n * beta) / np.tan(beta)),
}


@pytest.mark.parametrize("kind", thinring.KINDS)
@pytest.mark.parametrize("beta_deg", [10.0, 30.0, 40.0])
def test_thin_ring_shapes_equal_their_fourier_series(kind, beta_deg):
    beta = np.radians(beta_deg)
    theta = np.linspace(-np.pi, np.pi, 181)
    series = fourier(theta, LOADS[kind](beta))
    series /= fourier(np.array([0.0]), LOADS[kind](beta))[0]
    assert np.max(np.abs(thinring.shape(kind, beta, theta)[0] - series)) < 1e-9


def test_two_rollers_minor_axis_is_the_classic_0918():
    """Timoshenko's ring under two opposite point loads: w(90 deg) / w(0) =
    (1/pi - 1/4) / (1/pi - pi/8) = -0.9183."""
    f = thinring.shape("two_rollers", 0.0, np.array([np.pi / 2]))[0][0]
    assert f == pytest.approx((1 / np.pi - 0.25) / (1 / np.pi - np.pi / 8), rel=1e-12)
    assert f == pytest.approx(-0.9183, abs=1e-4)


@pytest.mark.parametrize("beta_deg", [15.0, 30.0])
def test_disc_ring_follows_a_circle_over_the_contact_arc(beta_deg):
    """Constant curvature change w'' + w over |theta| < beta (the ring lies on the disc),
    from the Fourier series differentiated twice; not constant outside."""
    beta = np.radians(beta_deg)
    load = LOADS["disc"](beta)
    curvature = lambda t: fourier(t, lambda n: load(n) * (1 - n ** 2))  # noqa: E731
    inside = curvature(np.linspace(-0.97 * beta, 0.97 * beta, 15))
    outside = curvature(np.linspace(1.2 * beta, np.pi / 2, 15))
    assert np.ptp(inside) < 2e-3 * np.abs(inside).max()
    assert np.ptp(outside) > 0.3 * np.abs(inside).max()


# ---- each curve rebuilt from its definition ---------------------------------------
def polyline_perimeter(x, y):
    return np.sum(np.hypot(np.diff(x), np.diff(y)))


def _offset(x, y, d):
    """Dense points of a curve running counter-clockwise, offset outward (along
    (t_y, -t_x), the tangent turned clockwise) by d."""
    tx, ty = np.gradient(x), np.gradient(y)
    n = np.hypot(tx, ty)
    return x + d * ty / n, y - d * tx / n


def reference_curve(design, samples=400001):
    """The neutral curve (x along the major axis, y toward the minor) over a quarter,
    rebuilt from the README's definition with this test's own perimeter solve."""
    kind = design.wave_generator
    a, r_m = design.a, design.r_m
    target = np.pi * r_m / 2
    t = np.linspace(0.0, np.pi / 2, samples)
    if kind in thinring.KINDS:
        beta = np.radians(design.contact_angle)
        load = LOADS[kind](beta)
        coarse = np.linspace(0, np.pi / 2, 4001)
        f = fourier(coarse, load)
        f = CubicSpline(coarse, f / f[0])(t)

        def points(lam):
            rho = a - lam * (1 - f)
            return rho * np.cos(t), rho * np.sin(t)
    else:
        d = design.bearing - design.bore_offset
        a_c = a - d

        def points(b_c):
            if kind == "cam":
                x, y = a_c * np.cos(t), b_c * np.sin(t)
            else:
                u = 1 - 2 * t / np.pi
                r = b_c + (a_c - b_c) * (10 * u ** 3 - 15 * u ** 4 + 6 * u ** 5)
                x, y = r * np.cos(t), r * np.sin(t)
            # mirror a little past the axes so that the numeric normals are centred there
            xx = np.concatenate([x[1:50][::-1], x, -x[-50:-1][::-1]])
            yy = np.concatenate([-y[1:50][::-1], y, y[-50:-1][::-1]])
            ox, oy = _offset(xx, yy, d)
            return ox[49:-49], oy[49:-49]
    lo, hi = (0.5 * design.w0, 1.5 * design.w0) if kind in thinring.KINDS else (0.5 * (a - d), a - d)
    x0 = brentq(lambda v: polyline_perimeter(*points(v)) - target, lo, hi, xtol=1e-13)
    return points(x0)


class ReferenceWG:
    """A pose from the rebuilt curve: numeric arc length, numeric normal."""

    def __init__(self, design):
        x, y = reference_curve(design)
        s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))])
        self.x, self.y, self.s = x, y, s
        self.r_m = design.r_m
        self.z_ratio = design.z_flex / design.z_circular

    def pose(self, phi):
        phi = np.asarray(phi, float)
        sign = np.where(phi < 0, -1.0, 1.0)
        s = np.abs(phi) * self.r_m
        x, y = np.interp(s, self.s, self.x), np.interp(s, self.s, self.y)
        h = 1e-4 * self.r_m
        tx = np.interp(s + h, self.s, self.x) - np.interp(s - h, self.s, self.x)
        ty = np.interp(s + h, self.s, self.y) - np.interp(s - h, self.s, self.y)
        phi1 = np.arctan2(y, x)
        normal = np.arctan2(-tx, ty)  # outward: the tangent turned clockwise
        mu = np.where(s < h, 0.0, normal - phi1)
        phi1, mu = sign * phi1, sign * mu
        gamma = phi1 - self.z_ratio * phi
        return Pose(np.hypot(x, y), gamma, gamma + mu, phi1)


@pytest.mark.parametrize("kind", REAL)
def test_each_curve_is_inextensible_symmetric_and_widest_on_the_major_axis(kind):
    d = Design(wave_generator=kind)
    wg = wave_generator(d)
    phi = np.linspace(0.0, 2 * np.pi, 200001)
    p = wg.pose(phi)
    x, y = p.rho * np.cos(p.phi1), p.rho * np.sin(p.phi1)
    assert polyline_perimeter(x, y) == pytest.approx(2 * np.pi * d.r_m, rel=1e-9)
    # every step of phi is the same length of curve: the tooth spacing is kept
    assert np.ptp(np.hypot(np.diff(x), np.diff(y))) < 1e-9 * d.r_m
    q = np.linspace(-1.5, 1.5, 61)
    for mirror in (wg.pose(-q), wg.pose(np.pi - q), wg.pose(q + np.pi)):
        assert np.max(np.abs(mirror.rho - wg.pose(q).rho)) < 1e-12 * d.r_m
    assert p.rho.max() == pytest.approx(d.a, rel=1e-13) and p.rho[0] == pytest.approx(d.a, rel=1e-13)
    assert d.b == pytest.approx(wg.pose(np.array([np.pi / 2])).rho[0], rel=1e-13)


@pytest.mark.parametrize("kind", REAL)
def test_each_curve_matches_its_definition_rebuilt_independently(kind):
    d = Design(wave_generator=kind)
    ref = ReferenceWG(d)
    phi = np.linspace(-1.5, 1.5, 41)
    mine, theirs = wave_generator(d).pose(phi), ref.pose(phi)
    assert np.max(np.abs(mine.rho - theirs.rho)) < 2e-8 * d.r_m
    assert np.max(np.abs(mine.phi1 - theirs.phi1)) < 2e-8
    assert np.max(np.abs(mine.psi - theirs.psi)) < 2e-6  # numeric normals


@pytest.mark.parametrize("kind", ("cam", "cam_polynomial"))
def test_cam_curve_lies_the_bearing_and_half_wall_away_from_the_cam(kind):
    """Every neutral point is at distance d = t_b + (bore to neutral layer) from the cam
    (the closest point found by scalar minimisation on the cam's own formula)."""
    d = Design(wave_generator=kind, bearing_thickness=1.5)
    wg = wave_generator(d)
    off = d.bearing - d.bore_offset
    a_c, b_c = d.a - off, d.b - off
    if kind == "cam":
        cam = lambda t: (a_c * np.cos(t), b_c * np.sin(t))  # noqa: E731
    else:
        def cam(t):
            u = 1 - 2 * abs(t) / np.pi
            r = b_c + (a_c - b_c) * (10 * u ** 3 - 15 * u ** 4 + 6 * u ** 5)
            return r * np.cos(t), r * np.sin(t)
    p = wg.pose(np.linspace(0.02, 1.55, 23))
    for rho, phi1 in zip(p.rho, p.phi1):
        px, py = rho * np.cos(phi1), rho * np.sin(phi1)
        best = minimize_scalar(lambda t: np.hypot(*(np.subtract(cam(t), (px, py)))), bounds=(0, np.pi / 2),
                               method="bounded", options={"xatol": 1e-12})
        assert best.fun == pytest.approx(off, abs=1e-8 * d.r_m)


@settings(max_examples=25, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(kind=st.sampled_from(REAL), module=st.floats(0.05, 50.0), z_flex=st.integers(80, 1200),
       omega=st.floats(0.8, 1.2), beta=st.floats(5.0, 40.0), bearing=st.floats(0.01, 0.08))
def test_perimeter_and_axes_over_the_documented_range(kind, module, z_flex, omega, beta, bearing):
    d = Design(module=module, z_flex=z_flex, z_circular=z_flex + 2, omega_star=omega, wave_generator=kind,
               contact_angle=beta, bearing_thickness=bearing * module * z_flex)
    wg = wave_generator(d)
    phi = np.linspace(0.0, np.pi / 2, 50001)
    p = wg.pose(phi)
    x, y = p.rho * np.cos(p.phi1), p.rho * np.sin(p.phi1)
    assert polyline_perimeter(x, y) == pytest.approx(np.pi * d.r_m / 2, rel=1e-8)
    assert p.rho[0] == pytest.approx(d.a, rel=1e-12) and p.rho.max() <= d.a * (1 + 1e-12)
    assert p.phi1[-1] == pytest.approx(np.pi / 2, abs=1e-12)


def test_bad_wave_generators_are_refused_in_one_line():
    with pytest.raises(DesignError, match="^contact_angle: .*out of range"):
        Design(wave_generator="four_rollers", contact_angle=50.0)
    with pytest.raises(DesignError, match="^bearing_thickness: "):
        Design(wave_generator="cam", bearing_thickness=30.0)


# ---- the envelope of each against an independent sweep ----------------------------
@pytest.mark.parametrize("kind", REAL)
def test_envelope_of_each_wave_generator_against_an_independent_sweep(kind):
    """The engine's envelope lies on the brute force of the independently rebuilt curve
    within the guarantee's limit (PENETRATION m, as for the ellipse in test_guarantee:
    isolated rays where two forming branches cross were measured 2.2e-5 m below it,
    the cam's ray at 0.78 deg), and the profile as written does not penetrate it."""
    d = Design(module=0.5, z_flex=100, z_circular=102, wave_generator=kind, rays=1000, contact_angle=25.0)
    res = run_design(d)
    rng = np.random.default_rng(3)
    idx = np.sort(rng.choice(len(res.boundary.theta), 40, replace=False))
    ref = ReferenceWG(d)
    env = brute.envelope(res.outline, ref, res.boundary.theta[idx], d.pitch_angle, 4001)
    diff = res.boundary.r[idx] - env
    assert diff.min() > -PENETRATION * d.module and diff.max() < PENETRATION * d.module
    assert np.median(np.abs(diff)) < 1e-5 * d.module
    rays = brute.check_rays(res, 48)
    mine = brute.envelope(res.outline, ref, rays, d.pitch_angle, 4001)
    assert np.max(mine - brute.profile_radius(res, rays)) < PENETRATION * d.module


@pytest.mark.parametrize("kind", thinring.KINDS)
def test_rollers_and_discs_touch_the_bore_and_stay_inside_it(kind):
    d = Design(wave_generator=kind)
    wg = wave_generator(d)
    from freecad_harmonic.core.flexspline import neutral_offset_curve

    bore = neutral_offset_curve(wg, d.bore_offset, samples=40000)
    circles = rolling_elements(d, wg)
    assert len(circles) == {"two_rollers": 2, "four_rollers": 4, "disc": 2}[kind]
    for x, y, r in circles:
        gap = np.hypot(bore[:, 0] - x, bore[:, 1] - y) - r
        assert abs(gap.min()) < 1e-4 * d.module  # touches
    if kind == "four_rollers":
        (x0, y0, r0), (x1, y1, r1) = circles[0], circles[2]
        assert np.hypot(x1 - x0, y1 - y0) > r0 + r1  # the two rollers at one end clear each other
    if kind == "disc":  # the disc lies on the bore over the contact arc
        x, y, r = circles[0]
        theta = np.arctan2(bore[:, 0], bore[:, 1])
        arc = np.abs(theta) < 0.95 * np.radians(d.contact_angle)
        assert np.max(np.abs(np.hypot(bore[arc, 0] - x, bore[arc, 1] - y) - r)) < 2e-3 * d.module
