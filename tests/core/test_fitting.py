"""Fits and the final profile: data in every knot span, the band along the whole
curve, corners split, the fewest poles, the comparison fits' true clearance."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from freecad_harmonic.core import Design, DesignError, run_design
from freecad_harmonic.core import fitting
from freecad_harmonic.core.profile import Flank
from freecad_harmonic.core.toothspace import split_at_corners

from . import brute


@pytest.fixture(scope="module")
def default():
    """Liu's double-arc tooth on the default gear: one smooth flank per side (the
    default tooth's envelope has real kinks where two branches of contact meet)."""
    from freecad_harmonic.core.teeth.double_arc import LIU
    return run_design(Design(tooth={"form": "double_arc", **LIU}))


def _spans_hold_data(curve, u):
    knots = np.unique(curve.knots)
    counts = np.histogram(u, bins=knots)[0]
    return counts.min()


@settings(max_examples=40, deadline=None, derandomize=True, database=None)
@given(st.integers(12, 400), st.integers(4, 200), st.floats(0.0, 0.95))
def test_every_knot_span_holds_data(count, poles, cluster):
    """However the points cluster (here: a share ``cluster`` of them packed in 1 % of
    the length, which drew knots into empty spans before), every span holds at
    least MIN_PER_SPAN parameters and the fit stays near the points."""
    k = int(cluster * count)
    s = np.sort(np.concatenate([np.linspace(0, 1, count - k), 0.5 + 0.01 * np.linspace(0, 1, k)]))
    s = np.unique(s)
    pts = np.column_stack([s, 0.1 * np.sin(3 * s)]) + [0.0, 20.0]
    curve = fitting.lsq_bspline(pts, poles)
    u = fitting.chord_parameter(pts)
    assert _spans_hold_data(curve, u) >= fitting.MIN_PER_SPAN
    assert np.abs(curve.poles).max() < 25  # no pole runs away from points within |p| < 21


def test_fitted_flank_stays_in_its_band_along_the_whole_curve(default):
    """Between the points that built it too: 400 points per knot span, each against the
    target at its own polar angle (independent evaluation with scipy's BSpline)."""
    from scipy.interpolate import BSpline
    sp, d = default.space, default.design
    for piece in default.pieces:
        if not isinstance(piece, Flank):
            continue
        c = piece.curve
        u = np.linspace(0, 1, 400 * (len(c.poles) - c.degree) + 1)
        p = BSpline(c.knots, c.poles, c.degree)(u)
        th, r = np.arctan2(p[:, 0], p[:, 1]), np.hypot(*p.T)
        target = np.interp(th, sp.theta, sp.r_target)
        slope = np.interp(th, sp.theta, np.gradient(sp.r_target, sp.theta))
        normal_dev = (r - target) * target / np.hypot(target, slope)
        assert np.abs(normal_dev).max() < d.fit_tol / 2 + 2.5e-4 * d.module


def test_fewest_poles(default):
    tol = default.design.fit_tol / 2
    pts = default.space.left[0]
    res = default.fits["bspline"]["left"][0]
    assert res.max_dev <= tol
    fewer = fitting.lsq_bspline(pts, len(res.curve.poles) - 1)
    assert fitting.PolarTarget(pts).deviation(
        fitting.evaluate(fewer, fitting.check_parameters(fitting.chord_parameter(pts)))).__abs__().max() > tol


def test_corner_is_split_at_the_exact_point():
    """Two straight runs meeting at a corner between samples: the split point is where
    the runs' lines meet, and each piece is straight."""
    corner = np.array([0.3, 20.0])
    left = corner + np.outer(np.linspace(-1, 0, 40)[:-1] - 0.013, [1.0, 0.2])
    right = corner + np.outer(np.linspace(0, 1, 40)[1:] + 0.011, [1.0, -0.4])
    pieces = split_at_corners(np.vstack([left, right]))
    assert len(pieces) == 2
    assert np.allclose(pieces[0][-1], corner, atol=1e-12) and np.allclose(pieces[1][0], corner, atol=1e-12)


def test_smooth_bend_is_not_a_corner(default):
    assert len(default.space.left) == 1 and len(default.space.right) == 1


def test_sharp_tooth_flanks_are_split_and_joined_end_to_end():
    res = run_design(Design.from_dict({"tooth": {"form": "custom", "points": [
        [-0.30, -0.18], [-0.20, -0.18], [-0.09, 0.16], [0.09, 0.16], [0.20, -0.18], [0.30, -0.18]]}}))
    assert len(res.space.left) > 1
    ends = []
    for piece in res.pieces[1:-1]:
        c = piece.curve
        a, b = fitting.evaluate(c, 0.0), fitting.evaluate(c, 1.0)
        ends.append((b, a) if piece.reverse else (a, b))
    for (_, end), (start, _) in zip(ends[:-1], ends[1:]):
        assert np.hypot(*(end - start)) < 1e-9


def test_comparison_fits_carry_their_true_clearance(default):
    """The classic polynomial penetrates the default design: its true clearance says
    so, and choosing it for the profile is refused in one line."""
    poly = default.checks["polynomial"]
    assert poly.min_clearance is None or poly.min_clearance < 0
    assert not poly.ok and default.checks["bspline"].ok
    with pytest.raises(DesignError) as info:
        run_design(Design(fit_method="polynomial"))
    assert info.value.parameter == "fit_method" and "\n" not in str(info.value)


def test_interpolating_fit_may_be_chosen_and_is_checked():
    res = run_design(Design(fit_method="interpolating"))
    assert res.checks["interpolating"].ok
    assert brute.penetration(res) < 2.5e-4 * res.design.module


def test_polynomial_bezier_equals_power_form():
    s = np.linspace(0, 1, 50)
    pts = np.column_stack([s, 0.1 * np.sin(3 * s)]) * 0.3 + [0.1, 20.0]
    res = fitting.fit_polynomial(pts, 5)
    ex = (pts[-1] - pts[0]) / np.hypot(*(pts[-1] - pts[0]))
    ey = np.array([-ex[1], ex[0]])
    local = np.column_stack([(pts - pts[0]) @ ex, (pts - pts[0]) @ ey])
    coef = np.polyfit(local[:, 0] / local[-1, 0], local[:, 1], 5)
    u = np.linspace(0, 1, 11)
    direct = pts[0] + np.outer(u * local[-1, 0], ex) + np.outer(np.polyval(coef, u), ey)
    assert np.allclose(fitting.evaluate(res.curve, u), direct, atol=1e-12)


def test_fit_tolerance_follows_the_module():
    for m in (0.05, 0.2, 50):
        assert Design(module=m).fit_tol == pytest.approx(m / 400)
    assert Design(module=0.2, fit_tolerance=0.001).fit_tol == 0.001
    with pytest.raises(DesignError) as info:
        Design(module=0.2, fit_tolerance=1e-6)
    assert info.value.parameter == "fit_tolerance" and "m / 400" in str(info.value)
