"""The envelope's vectorised kernels against plain loops (core.envelope): the rays'
ragged windows at many poses, the range minimum of the floor test, and the floor's
pruning of the sampled family, each on hypothesis-drawn inputs."""
from collections import namedtuple

import numpy as np
from hypothesis import assume, given, settings, strategies as st

from freecad_harmonic.core import envelope

Pose = namedtuple("Pose", "rho gamma psi phi1")


def _world(points, rho, gamma, psi):
    """Tooth-frame points placed as the engine places them (clearance.placed):
    x = p_x cos psi + p_y sin psi + rho sin gamma, y = -p_x sin psi + p_y cos psi + rho cos gamma."""
    c, s = np.cos(psi), np.sin(psi)
    return np.column_stack([points[:, 0] * c + points[:, 1] * s + rho * np.sin(gamma),
                            -points[:, 0] * s + points[:, 1] * c + rho * np.cos(gamma)])


def _largest_hit(a, b, ux, uy):
    """The largest lam > 0 with lam u on segment a b (world frame), solved as a 2 x 2
    system, and how near the crossing comes to a segment end or to parallel (for
    ``assume``)."""
    best, margin = -np.inf, np.inf
    for p, q in zip(a, b):
        m = np.array([[ux, p[0] - q[0]], [uy, p[1] - q[1]]])  # lam u - t (q - p) = p
        det = np.linalg.det(m)
        scale = np.hypot(*(q - p))
        margin = min(margin, abs(det) / scale)
        if abs(det) < 1e-12:
            continue
        lam, t = np.linalg.solve(m, p)
        margin = min(margin, abs(t), abs(1 - t), abs(lam))
        if 0 <= t <= 1 and lam > 0:
            best = max(best, lam)
    return best, margin


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), rays=st.integers(1, 12), poses=st.integers(1, 5),
       vertices=st.integers(3, 30))
def test_the_rays_windows_are_the_plain_loops_largest_hit(seed, rays, poses, vertices):
    """RayWindows (all rays' windows in one flat array, blocks of poses in place) gives
    each ray's largest crossing of its window's segments at each pose, as a loop over
    rays, poses and segments solving lam u = A + t (B - A) gives it."""
    rng = np.random.default_rng(seed)
    x = np.sort(rng.uniform(-1.0, 1.0, vertices))
    outline = np.column_stack([x, rng.uniform(-0.3, 0.3, vertices)])
    lo = rng.integers(0, vertices - 1, rays)
    hi = np.minimum(lo + rng.integers(0, 6, rays), vertices - 2)
    theta = rng.uniform(-0.05, 0.05, rays)
    shift = rng.choice([-0.03, 0.0, 0.03], rays)
    pose = Pose(rng.uniform(19.5, 20.5, (poses, rays)), rng.uniform(-0.04, 0.04, (poses, rays)),
                rng.uniform(-0.05, 0.05, (poses, rays)), np.zeros((poses, rays)))
    got = envelope.RayWindows(outline, theta, lo, hi, shift)(pose)
    assert got.shape == (poses, rays)
    for k in range(poses):
        for i in range(rays):
            seg = np.arange(lo[i], hi[i] + 1)
            world = _world(outline, pose.rho[k, i], pose.gamma[k, i], pose.psi[k, i])
            want, margin = _largest_hit(world[seg], world[seg + 1], np.sin(theta[i] - shift[i]),
                                        np.cos(theta[i] - shift[i]))
            assume(margin > 1e-9)
            if np.isfinite(want):
                assert abs(got[k, i] - want) <= 1e-9 * want
            else:
                assert got[k, i] == -np.inf


@settings(max_examples=100, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), n=st.integers(1, 70), queries=st.integers(1, 40))
def test_the_range_minimum_is_the_minimum_of_each_slice(seed, n, queries):
    """_range_min from the sparse table is min(values[i0:i1]), +inf for an empty range,
    for any ranges of 0 .. n."""
    rng = np.random.default_rng(seed)
    values = rng.normal(size=n)
    i0, i1 = rng.integers(0, n + 1, queries), rng.integers(0, n + 1, queries)
    got = envelope._range_min(envelope._min_table(values), i0, i1)
    want = [values[a:b].min() if b > a else np.inf for a, b in zip(i0, i1)]
    assert np.array_equal(got, want)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), positions=st.integers(2, 12), vertices=st.integers(4, 25),
       drop=st.floats(0.0, 0.3))
def test_the_floor_prunes_only_what_stays_below_it(seed, positions, vertices, drop):
    """polar_hits with a floor (a lower bound of each ray's largest hit, here that
    maximum less a random share of its spread) keeps every ray's largest hit and the
    segment that made it, as the search without a floor finds them."""
    rng = np.random.default_rng(seed)
    x = np.r_[-0.7, np.sort(rng.uniform(-0.7, 0.7, vertices - 2)), 0.7]  # a pitch and more wide
    tooth = np.column_stack([x, 20.0 + rng.uniform(-0.3, 0.3, vertices)])
    X, Y = [], []
    for psi in np.linspace(-0.02, 0.02, positions):
        w = _world(tooth - [0.0, 20.0], 20.0, rng.uniform(-0.01, 0.01), psi)
        X.append(w[:, 0])
        Y.append(w[:, 1])
    X, Y = np.array(X), np.array(Y)
    period = 0.06
    rays = np.linspace(-period / 2, period / 2, 41)
    hits, who = envelope.polar_hits(X, Y, rays, period, with_segments=True)
    best = hits.max(axis=0)
    assume(np.all(np.isfinite(best)))
    floor = best - drop * (best.max() - best.min() + 1e-3)
    pruned, owner = envelope.polar_hits(X, Y, rays, period, floor, slack=0.0, with_segments=True)
    assert np.array_equal(pruned.max(axis=0), best)
    k = np.argmax(hits, axis=0)
    assert np.array_equal(owner[k, np.arange(len(rays))], who[k, np.arange(len(rays))])


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2 ** 32 - 1), vertices=st.integers(3, 25), n_phi=st.integers(1, 20),
       omega=st.floats(0.8, 1.2), count=st.integers(1, 12))
def test_the_brute_forces_span_pruning_keeps_every_hit(seed, vertices, n_phi, omega, count):
    """The tests' brute force (tests/core/brute.envelope) intersects each placed segment
    with the rays its angular span covers only; here against every ray with every
    segment, each pair solved as a 2 x 2 system (_largest_hit), on a random polyline
    tooth and random rays, unsorted: the same largest radius on every ray."""
    from freecad_harmonic.core import Design
    from freecad_harmonic.core.kinematics import wave_generator

    from . import brute

    rng = np.random.default_rng(seed)
    d = Design(omega_star=omega)
    m = d.module
    outline = np.column_stack([rng.uniform(-2, 2, vertices) * m, rng.uniform(-1.5, 1.5, vertices) * m])
    rays = rng.uniform(-2.5, 2.5, count) * d.pitch_angle
    got = brute.envelope(outline, wave_generator(d), rays, d.pitch_angle, n_phi)
    X, Y = brute.tooth_in_cs_frame(outline, wave_generator(d), np.linspace(-np.pi / 2, np.pi / 2, n_phi))
    for k, ray in enumerate(rays):
        want, margin = -np.inf, np.inf
        for x, y in zip(X, Y):
            pts = np.column_stack([x, y])
            for shift in (-1, 0, 1):
                hit, near = _largest_hit(pts[:-1], pts[1:], np.sin(ray - shift * d.pitch_angle),
                                         np.cos(ray - shift * d.pitch_angle))
                want, margin = max(want, hit), min(margin, near)
        assume(margin > 1e-9)
        assert got[k] == want or abs(got[k] - want) <= 1e-9 * abs(want), (k, got[k], want)
