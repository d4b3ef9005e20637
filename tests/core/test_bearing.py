"""The wave generator's flexible bearing (core.bearing): the Hertz point contact
against Hertz's sphere and a brute-force contact solver, the ring's series against
Roark's thin ring, the ball loads against their own contact conditions and a stiff
ring's even share, and the ratcheting torque that uses them."""
import math

import numpy as np
import pytest
from hypothesis import example, given, settings, strategies as st

from freecad_harmonic.core import bearing, ratings
from freecad_harmonic.core.design import Design
from freecad_harmonic.core.errors import DesignError
from freecad_harmonic.core.material import STEEL

E_STAR = STEEL[0] / (2 * (1 - STEEL[1] ** 2))


def test_a_sphere_on_a_flat_is_hertz():
    """delta = (9 Q^2 / (16 E*^2 R))^(1/3) for a sphere of radius R on a flat."""
    for radius in (0.5, 3.0, 40.0):
        expected = (9 / (16 * E_STAR ** 2 * radius)) ** (1 / 3)
        assert bearing.hertz(1 / radius, 1 / radius)[0] == pytest.approx(expected, rel=1e-9)


def test_a_spheres_pressure_is_hertz():
    """p0 = (6 Q E*^2 / (pi^3 R^2))^(1/3) for a sphere of radius R on a flat."""
    for radius in (0.5, 3.0):
        expected = (6 * E_STAR ** 2 / (math.pi ** 3 * radius ** 2)) ** (1 / 3)
        assert bearing.hertz(1 / radius, 1 / radius)[1] == pytest.approx(expected, rel=1e-9)


def _log_plus(u, v):
    """ln(u + hypot(u, v)), without the cancellation of u < 0."""
    r = np.hypot(u, v)
    return np.where(u > 0, np.log(np.abs(u) + r), np.log(v ** 2 / (r - u)))


def _love(x, y, a, b):
    """Surface approach (x E*) at (x, y) under a unit pressure on the rectangle
    |x| <= a, |y| <= b of a half-space: (1 / pi) of the integral of 1 / r over it
    (Love 1929), from the primitive x ln(y + r) + y ln(x + r)."""
    def term(u, v):
        return u * _log_plus(v, u) + v * _log_plus(u, v)
    return (term(x + a, y + b) - term(x + a, y - b) - term(x - a, y + b) + term(x - a, y - b)) / math.pi


def _brute_force(kx, ky, delta, cells=16):
    """The load (N) at an approach delta of two bodies whose gap is kx x^2 / 2 + ky y^2 / 2,
    from a grid of pressure cells and the half-space's influence (no Hertz theory); the
    grid grows until the contact stays inside it."""
    half = [math.sqrt(2 * delta / k) for k in (kx, ky)]
    for _ in range(6):
        hx, hy = half[0] / cells, half[1] / cells
        xs = (np.arange(2 * cells) - cells + 0.5) * hx
        ys = (np.arange(2 * cells) - cells + 0.5) * hy
        x, y = (v.ravel() for v in np.meshgrid(xs, ys, indexing="ij"))
        influence = _love(x[:, None] - x[None, :], y[:, None] - y[None, :], hx / 2, hy / 2) / E_STAR
        gap = kx * x ** 2 / 2 + ky * y ** 2 / 2 - delta
        active = gap < 0
        for _ in range(60):
            p = np.zeros(x.size)
            p[active] = np.linalg.solve(influence[np.ix_(active, active)], -gap[active])
            opened = gap + influence @ p
            now = (active & (p > 0)) | (~active & (opened < 0))
            if np.array_equal(now, active):
                break
            active = now
        edge_x = np.abs(x) > (cells - 1) * hx
        edge_y = np.abs(y) > (cells - 1) * hy
        grow = [bool(np.any(active & edge_x)), bool(np.any(active & edge_y))]
        if not any(grow):
            return float(p.sum() * hx * hy)
        half = [h * (1.5 if g else 1.0) for h, g in zip(half, grow)]
    raise AssertionError("the contact does not fit the grid")


@settings(max_examples=4, deadline=None)
@given(ratio=st.floats(1.0, 30.0), radius=st.floats(0.3, 30.0))
@example(ratio=1.0000000001, radius=1.0)  # nearly a circle: e^2 of 1e-10
@example(ratio=1.0001, radius=30.0)
def test_the_point_contact_against_a_brute_force_contact_solver(ratio, radius):
    """For any curvature ratio (a bearing's ball in its groove is about 26), the load at
    the approach Hertz gives, solved again on a grid of pressure cells, is Hertz's to 1 %
    (the grid's own error, measured over ratios 1 to 30: under 0.06 %)."""
    kx, ky = 1 / radius, ratio / radius
    c = bearing.hertz(kx, ky)[0]
    load = 10.0
    delta = c * load ** (2 / 3)
    assert _brute_force(kx, ky, delta) == pytest.approx(load, rel=0.01)


def test_the_elliptic_series_are_scipys_integrals():
    """Below m = 0.5 the contact's K, (K - E) / m and B / A come from series; where
    scipy's K and E lose little to cancellation (m from 1e-3 up) they agree to 1e-11, and
    at the series' end the two ways agree to 1e-14."""
    from scipy.special import ellipe, ellipk
    for m in (1e-3, 0.01, 0.1, 0.3, 0.49999, bearing.SERIES_BELOW * (1 - 1e-15)):
        k, e = float(ellipk(m)), float(ellipe(m))
        expected = (k, (k - e) / m, (e / (1 - m) - k) / (k - e))
        assert bearing.elliptic_terms(m) == pytest.approx(expected, rel=1e-11 if m < 0.4 else 1e-14)


def test_a_nearly_circular_contact_is_the_spheres():
    """As the curvature ratio B / A falls to 1 the approach constant C rises steadily to
    the sphere's (the circle's e = 0): never below it, and within (B / A - 1) / 2 of it
    (the first-order growth measured from 1.01: 0.17 (B / A - 1)); no ratio just above 1
    is refused (Brent's bracket once failed at 1.0001, where scipy's K - E was noise)."""
    sphere = bearing.hertz(1.0, 1.0)[0]
    last = sphere
    for k in range(14, 0, -1):
        ratio = 1 + 10.0 ** -k
        c = bearing.hertz(1.0, ratio)[0]
        assert last * (1 - 1e-12) <= c <= sphere * (1 + (ratio - 1) / 2)
        last = c


def test_the_ring_is_roarks_thin_ring():
    """Two opposite inward loads W on a thin ring (no stretch): the loaded diameter
    shortens by (pi/4 - 2/pi) W R^3 / EI, the other lengthens by (2/pi - 1/2) W R^3 / EI
    (Roark, table 9.2 case 1)."""
    ring = bearing.Bearing(40, 1.2, 18.0, 0.4, 19.0, 1e-3, 0.2 * 210000.0, math.inf, 1.0)
    unit = ring.bore ** 3 / ring.ei
    at = lambda phi: float(bearing.green(ring, np.array([phi])).sum() + bearing.green(ring, np.array([phi - math.pi])).sum())  # noqa: E731
    assert at(0.0) == pytest.approx((math.pi / 4 - 2 / math.pi) / 2 * unit, rel=1e-9)
    assert at(math.pi / 2) == pytest.approx(-(2 / math.pi - 0.5) / 2 * unit, rel=1e-9)


def test_the_ball_loads_keep_their_contact_conditions():
    """A ball that carries load is compressed by the ring's displacement there, C Q^(2/3);
    a ball that carries none sees the ring lifted off it."""
    held = bearing.of(Design())
    for load in (5.0, 200.0, 5000.0):
        for offset in (0.0, math.pi / held.balls):
            q, u = bearing.ball_loads(held, load, offset)
            scale = float(np.abs(u).max())
            on = q > 1e-9 * load
            assert on.sum() >= 2
            assert np.allclose(u[on], held.contact * q[on] ** (2 / 3), rtol=1e-5, atol=1e-7 * scale)
            assert np.all(u[~on] <= 1e-7 * scale)


def test_the_ball_loads_minimise_the_complementary_energy():
    """A second method: the ball loads that minimise Q.G.Q / 2 - (w + W g).Q + 3/5 C sum
    Q^(5/3) over Q >= 0 (scipy's L-BFGS-B) are Newton's, to 1e-4 of the largest, the
    cam's preload alone (W = 0) included."""
    held = bearing.of(Design(module=0.5, z_flex=120, z_circular=122))
    for load in (0.0, 20.0, 2000.0):
        for offset in (0.0, math.pi / held.balls):
            q = bearing.ball_loads(held, load, offset)[0]
            assert np.abs(bearing.ball_loads_by_energy(held, load, offset) - q).max() < 1e-4 * q.max()


def test_the_cam_shape_is_the_wave_generators_displacement():
    """The cam's Fourier terms give back w(psi) less its mean, sampled directly at angles
    none of the series' samples hit, for each wave generator that runs on a bearing."""
    from freecad_harmonic.core.stress import radial_displacement
    psi = np.linspace(-math.pi, math.pi, 1001) + 1e-3
    for kind in bearing.WITH_BEARING:
        d = Design(wave_generator=kind)
        held = bearing.of(d)
        mean = float(np.mean(radial_displacement(d, np.linspace(-math.pi / 2, math.pi / 2, 20000, endpoint=False))))
        assert np.abs(bearing.imposed(held, psi) - (radial_displacement(d, psi) - mean)).max() < 1e-9 * d.module, kind
        assert all(n % 2 == 0 and n >= 2 for n, _, _ in held.shape)


def test_the_preload_bends_the_ring_into_the_cams_shape():
    """Under the cam alone (W = 0) a loaded ball is compressed by C Q^(2/3), the cam's
    displacement less the ring's outward one, sum_k g(psi_j - psi_k) Q_k; the ring lifts
    off the balls about the minor axes (it cannot be pulled in); both major axes carry
    the same share; a round cam (no shape) loads no ball."""
    held = bearing.of(Design(body_type="cup"))
    z = held.balls
    psi = 2 * math.pi * np.arange(z) / z
    q = bearing.preload(held)
    ring = bearing.green(held, psi[:, None] - psi[None, :]) @ q
    on = q > 1e-9 * q.max()
    compression = bearing.imposed(held, psi) - ring
    assert np.allclose(compression[on], held.contact * q[on] ** (2 / 3), rtol=1e-5, atol=1e-9)
    assert np.all(compression[~on] <= 1e-9)
    minor = np.abs(np.cos(psi)) < 0.3  # within about 17 deg of the minor axes
    assert on[psi < 0.2].all() and not on[minor].any()
    assert np.allclose(q, np.roll(q, z // 2), rtol=1e-9, atol=1e-12 * q.max())
    assert not bearing.preload(held._replace(shape=())).any()


def test_the_preload_lessens_the_give():
    """Hertz contacts stiffen with load: from the cam's preload the same W gives less
    than from a round cam's zero, and the difference falls as W outgrows the preload."""
    held = bearing.of(Design())
    round_cam = held._replace(shape=())
    small, large = 5.0 * bearing.preload(held).max(), 5000.0
    short = [1 - bearing.give(held, w) / bearing.give(round_cam, w) for w in (small, large)]
    assert 0 < short[1] < short[0] < 1


def test_a_ring_that_only_stretches_shares_the_load_evenly():
    """A ring that does not bend (EI -> infinity) is squeezed evenly: every ball carries
    the same Q, and u = R (2 W - Z_b Q) / (2 pi EA) = C Q^(2/3) (one equation, solved
    here by bisection) is the give."""
    from scipy.optimize import brentq
    held = bearing.of(Design())._replace(ei=1e30, shape=())  # a round cam: no preload
    load, z = 300.0, held.balls
    hoop = lambda q: held.bore * (2 * load - z * q) / (2 * math.pi * held.ea)  # noqa: E731
    q = brentq(lambda q: hoop(q) - held.contact * q ** (2 / 3), 0.0, 2 * load / z, xtol=1e-14)
    assert bearing.give(held, load) == pytest.approx(hoop(q), rel=1e-6)
    assert np.allclose(bearing.ball_loads(held, load)[0], q, rtol=1e-6)


def test_the_give_grows_slower_than_the_load():
    """Hertz contacts stiffen with load: twice the load gives less than twice the give,
    but more than 2^(2/3) of it (the ring's bending is linear)."""
    held = bearing.of(Design())
    one, two = bearing.give(held, 100.0), bearing.give(held, 200.0)
    assert 2 ** (2 / 3) * one < two < 2 * one


def test_the_ratcheting_torque_closes_the_meshing_depth():
    """At the ratcheting torque the rim's and the bearing's gives add up to the meshing
    depth, below the torque of a rigid bearing; rollers are taken as rigid."""
    from freecad_harmonic.core.pipeline import run_design
    result = run_design(Design())
    mesh = ratings.mesh_of(result)
    torque = mesh.ratcheting_torque()
    rigid = mesh.ratcheting_torque(rigid_bearing=True)
    assert 0 < torque < rigid
    w = mesh.radial(torque)
    assert sum(mesh.gives(w)) == pytest.approx(mesh.depth, rel=1e-4)
    assert mesh.c_r * mesh.radial(rigid) == pytest.approx(mesh.depth, rel=1e-4)


def test_the_bearing_limit_holds_the_balls_to_their_static_pressure():
    """At the bearing's limit torque the most loaded ball's Hertz pressure is ISO 76's
    4200 MPa; a drive on rollers has no bearing, its ratcheting that of a rigid one."""
    from freecad_harmonic.core.pipeline import run_design
    mesh = ratings.mesh_of(run_design(Design()))
    torque = mesh.rating()["limits"]["bearing"]
    assert bearing.pressure(mesh.bearing, mesh.radial(torque)) == pytest.approx(bearing.STATIC_LIMIT, rel=1e-4)
    rollers = ratings.mesh_of(run_design(Design(wave_generator="two_rollers")))
    assert rollers.bearing is None and "bearing" not in rollers.rating()["limits"]
    assert rollers.ratcheting_torque() == rollers.ratcheting_torque(rigid_bearing=True)


def test_bad_balls_are_refused_in_one_line():
    """Balls as thick as the bearing, or more than fit on its pitch circle."""
    with pytest.raises(DesignError, match=r"^ball_diameter: 2.5 mm: allowed") as err:
        Design(ball_diameter=2.5)
    assert "\n" not in str(err.value)
    with pytest.raises(DesignError, match=r"^bearing_balls: 500: allowed 0 \(the default\) or 4 <="):
        Design(bearing_balls=500)
    assert bearing.geometry(Design(bearing_balls=12, ball_diameter=1.5))[:2] == (12, 1.5)
    assert Design(wave_generator="two_rollers", bearing_balls=500).bearing_balls == 500  # no bearing: not checked


def test_a_preload_past_the_static_limit_leaves_no_torque():
    """A rim of 5 m bends into the wave generator's shape only under ball loads whose
    Hertz pressure passes ISO 76's limit before any torque: the bearing allows 0 N m.
    The same rim over a round cam (no preload) would allow some."""
    from freecad_harmonic.core.pipeline import run_design
    design = Design(module=0.5, z_flex=100, z_circular=102, rim_thickness=2.5)
    held = bearing.of(design)
    assert bearing.pressure(held, 0.0) > bearing.STATIC_LIMIT > bearing.pressure(held._replace(shape=()), 1.0)
    mesh = ratings.mesh_of(run_design(design))
    assert mesh.bearing_torque() == 0.0
    mesh.bearing = held._replace(shape=())
    assert mesh.bearing_torque() > 0.0
