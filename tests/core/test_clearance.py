"""The sweep's shortcuts change none of its values: the pruned samples
(:func:`clearance.sampled`, :func:`clearance.flank_sampled`) against every vertex
measured at every sample, and the pruned refinement against the refinement of the
whole outline."""
import json
import os

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from freecad_harmonic.core import Design, coning, run_design
from freecad_harmonic.core import clearance, envelope
from freecad_harmonic.core.kinematics import wave_generator

STRAIGHT = [[-0.30, -0.18], [-0.20, -0.18], [-0.09, 0.16], [0.09, 0.16], [0.20, -0.18], [0.30, -0.18]]
DESIGNS = {
    "default": {},
    "s_tooth": {"tooth": {"form": "s_tooth"}},
    "straight, m 0.05, Z_R - Z_F = 4": {"module": 0.05, "z_flex": 200, "z_circular": 204, "omega_star": 1.15,
                                        "tooth": {"form": "custom", "points": [[x / 4, y / 4] for x, y in STRAIGHT]}},
    "band end of the default": {"omega_star": 0.98},
    "double arc m 50": {"module": 50},
    "asymmetric example": "asymmetric.json",
}


def _data(name):
    """The design dict of a case; a string names one of docs/examples."""
    data = DESIGNS[name]
    if isinstance(data, str):
        with open(os.path.join(os.path.dirname(__file__), "..", "..", "docs", "examples", data)) as f:
            data = json.load(f)
    return data


@pytest.fixture(scope="module", params=sorted(DESIGNS))
def case(request):
    """(design, the default's working curves, placed outline (p, n, 2), phi): the
    outline of ``design`` swept against the curves of the design's own result, except
    the band end, swept against the default's (as the band is)."""
    data = _data(request.param)
    own = run_design(Design.from_dict({k: v for k, v in data.items() if k != "omega_star"}
                                      if request.param.startswith("band") else data))
    d = Design.from_dict(data)
    curves = coning.working_curves(own)
    phi = np.linspace(-np.pi / 2, np.pi / 2, d.steps)
    outline = d.outline()
    q, shape = clearance.placed(outline, wave_generator(d), phi)
    return d, curves, q.reshape(shape + (2,)), phi, outline


def _every(curves, q):
    """Every vertex measured at every sample: (p, n)."""
    return curves.signed(q.reshape(-1, 2)).reshape(q.shape[:2])


@pytest.mark.parametrize("every", [2, 4, 7, (16, 4), (9, 3), (32, 8, 2)])
def test_pruned_samples_are_the_exhaustive_minimum(case, every):
    d, curves, q, phi, _ = case
    full = curves.full
    exact = _every(full, q)
    value, k, bound = clearance.sampled(full, q, clearance.SLACK * d.module + full.excess, every)
    assert np.array_equal(value, exact.min(axis=1))
    assert np.array_equal(exact[np.arange(len(phi)), k], value)
    # the bounds are bounds: never above the measured value, equal where measured
    assert np.all(bound <= exact)
    # and they do prune: fewer than two thirds of the pairs were measured
    assert np.count_nonzero(bound == exact) < 2 / 3 * exact.size


def test_levels_cover_every_sample_once():
    """Each sample in exactly one level; each finer sample between its two bounding
    samples, which come from earlier levels."""
    for p, every in ((181, (16, 4)), (37, (32, 8, 2)), (5, (16, 4)), (2, 4), (181, 1)):
        seen = set()
        for rows, below, above in clearance.levels(p, every):
            assert not seen & set(rows.tolist())
            if below is not None:
                assert np.all(below < rows) and np.all(rows < above)
                assert set(below.tolist()) <= seen and set(above.tolist()) <= seen
            seen |= set(rows.tolist())
        assert seen == set(range(p))


@pytest.mark.parametrize("every", [2, 4, 7, (16, 4), (9, 3), (32, 8, 2)])
def test_pruned_flank_samples_are_the_exhaustive_minimum(case, every):
    """The flank figures (distance to the working flanks, signed by the whole profile)
    pruned by flank_sampled's bounds: bitwise those of every flank vertex measured at
    every sample, vertex included."""
    d, curves, q, phi, outline = case
    full = curves.full
    _, _, bound = clearance.sampled(full, q, clearance.SLACK * d.module + full.excess, every)
    sides = [s for s in clearance.flanks(outline, d.r_m) if len(s)]
    for side in sides:
        exact = _every(curves, q[:, side])
        sign = curves.inside(q[:, side].reshape(-1, 2)).reshape(len(phi), len(side))
        assert np.array_equal(sign, exact > 0)  # the sign without a query is the measured one's
        for inside in (sign, bound[:, side] > 0):  # exact, or known from the whole profile's bound
            value, k = clearance.flank_sampled(curves, q[:, side], inside, clearance.SLACK * d.module, every)
            assert np.array_equal(value, exact.min(axis=1))
            assert np.array_equal(k, np.argmin(exact, axis=1))


def test_the_flank_distance_bounds_hold(case):
    """Curves.measure's bounds against a brute force: the distance to every segment of
    the working polyline (bridges over the lands included) lies between lower and the
    measured |c|, and |c| under upper; upper moves by no more than the point does."""
    d, curves, q, phi, _ = case
    pts = q.reshape(-1, 2)[np.random.default_rng(7).choice(q.shape[0] * q.shape[1], 600, replace=False)]
    c, lower, upper = curves.measure(pts)
    a, ab = curves.p[:-1], np.diff(curves.p, axis=0)
    rel = pts[:, None, :] - a[None]
    u = np.clip(np.einsum("nsk,sk->ns", rel, ab) / np.einsum("sk,sk->s", ab, ab), 0.0, 1.0)
    brute = np.hypot(*np.moveaxis(rel - u[..., None] * ab[None], -1, 0)).min(axis=1)
    assert np.all(lower <= brute + 1e-12) and np.all(brute <= np.abs(c) + 1e-12)
    assert np.all(np.abs(c) <= upper + 1e-12)  # equal where the nearest point is the vertex, to rounding
    _, _, up = curves.measure(q.reshape(-1, 2))
    up = up.reshape(q.shape[:2])
    moved = np.hypot(*np.moveaxis(q[1:] - q[:-1], -1, 0))
    assert np.all(np.abs(up[1:] - up[:-1]) <= moved + 1e-12)


def test_the_distance_is_lipschitz_within_its_stated_excess(case):
    """What the pruning rests on, measured: between any two samples up to three steps
    apart, no vertex's signed distance changes by more than its displacement plus
    Curves.excess and the sign's slack."""
    d, curves, q, phi, _ = case
    full = curves.full
    c = _every(full, q)
    for lag in (1, 2, 3):
        moved = np.hypot(*np.moveaxis(q[lag:] - q[:-lag], -1, 0))
        assert np.all(np.abs(c[lag:] - c[:-lag]) <= moved + full.excess + clearance.SLACK * d.module)


def test_the_speed_bound_holds_between_samples(case):
    """The vertices' largest speed, measured on ten times finer samples, stays under the
    bound taken from the sweep's own samples (what the refinement's pruning rests on)."""
    d, _, q, phi, outline = case
    bound = clearance.speed_bound(q, phi[1] - phi[0])
    fine = np.linspace(-np.pi / 2, np.pi / 2, 10 * (len(phi) - 1) + 1)
    qf, shape = clearance.placed(outline, wave_generator(d), fine)
    qf = qf.reshape(shape + (2,))
    fastest = np.hypot(*np.moveaxis(np.diff(qf, axis=0), -1, 0)).max() / (fine[1] - fine[0])
    assert fastest < bound / 1.5


def test_pruned_refinement_equals_the_whole_outlines(case):
    """The refinement with its pruned vertices and brackets gives what the scan and
    golden section of every bracket over the whole outline give (envelope.scan_max,
    the refinement as it was before the pruning)."""
    d, curves, q, phi, outline = case
    full, step = curves.full, phi[1] - phi[0]
    each = _every(full, q)
    centre = np.argsort(each.min(axis=1))[:clearance.REFINED]
    speed, slack = clearance.speed_bound(q, step), clearance.SLACK * d.module + full.excess
    keep = clearance.candidates(each, centre, speed * step / 2 + slack)
    assert keep.any(axis=0).sum() < len(outline) and keep.sum(axis=1).max() < len(outline)
    wg = wave_generator(d)
    lo = np.maximum(phi[centre] - step, -np.pi / 2)
    hi = np.minimum(phi[centre] + step, np.pi / 2)
    f, x = envelope.scan_max(lambda p: -clearance.smallest(full, outline, wg, p), lo, hi,
                             clearance.SCAN, clearance.REFINE_ITERATIONS)
    value, where = clearance._refined(full, outline, wg, phi[centre], step, speed, slack, keep)
    assert value == -f.max() and where == pytest.approx(x[np.argmax(f)], abs=1e-12)


@settings(max_examples=25, deadline=None)
@given(start=st.integers(0, 150), length=st.integers(3, 40),
       every=st.one_of(st.integers(1, 9), st.lists(st.integers(2, 20), min_size=1, max_size=3)), data=st.data())
def test_pruned_samples_on_any_stretch_and_any_vertices(start, length, every, data):
    """Any run of samples, any subset of the vertices, any coarse spacing or levels of
    them: the pruned minimum is the exhaustive one."""
    if isinstance(every, list):
        every = tuple(sorted(every, reverse=True))
    d, curves, q, phi, outline = _default_case()
    picked = data.draw(st.lists(st.integers(0, len(outline) - 1), min_size=1, max_size=len(outline), unique=True))
    sub = q[start:start + length][:, sorted(picked)]
    value, _, bound = clearance.sampled(curves.full, sub, clearance.SLACK * d.module + curves.full.excess, every)
    assert np.array_equal(value, _every(curves.full, sub).min(axis=1))
    inside = curves.inside(sub.reshape(-1, 2)).reshape(sub.shape[:2])
    flank, _ = clearance.flank_sampled(curves, sub, inside, clearance.SLACK * d.module, every)
    assert np.array_equal(flank, _every(curves, sub).min(axis=1))


_CACHE = {}


def _default_case():
    if not _CACHE:
        d = Design()
        phi = np.linspace(-np.pi / 2, np.pi / 2, d.steps)
        q, shape = clearance.placed(d.outline(), wave_generator(d), phi)
        _CACHE["c"] = (d, coning.working_curves(run_design(d)), q.reshape(shape + (2,)), phi, d.outline())
    return _CACHE["c"]
