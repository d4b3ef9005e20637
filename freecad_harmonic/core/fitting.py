"""Fits of one smooth piece of a circular-spline flank: the three methods of the envelope-simulation literature.

Each fit returns a :class:`FitCurve` in B-spline form (degree, clamped knot vector,
poles), ready to become an OCC B-spline without re-interpolation, and its signed
deviation from the target (positive: the curve lies outside the tooth space, in the
circular spline's material).

The deviation is measured **along the curve**, not at the points it was fitted to:
the curve is evaluated at the parameter of every target point and half-way between
them, and each such point is compared with the target polyline at the same polar
angle (the radial gap times r / sqrt(r^2 + r'^2) is its normal distance). A curve
that folds back in polar angle, or leaves the target's angular range, has an
infinite deviation.

- ``bspline``: weighted least-squares cubic B-spline, chord-length parameter, end
  poles on the piece's end points. Interior knots are spread evenly in a measure of
  length plus turning, then moved so that every knot span holds at least
  :data:`MIN_PER_SPAN` target points (no span without data: the least-squares
  problem keeps full rank and no pole can run away). The fewest poles whose
  deviation stays within the band are found by doubling, then bisection.
- ``polynomial``: y'(x') of a given degree in the frame of the piece's chord (the
  classic polynomial, made fair to steep flanks), converted exactly to one Bezier span.
- ``interpolating``: a cubic interpolating spline through every other point; the
  points in between measure how far it strays.
"""
from collections import namedtuple
from math import comb

import numpy as np
from scipy.interpolate import BSpline, make_interp_spline

from .errors import DesignError

FitCurve = namedtuple("FitCurve", "degree knots poles")
FitResult = namedtuple("FitResult", "method curve deviation max_dev rms_dev")

#: target points at least in every knot span of a least-squares B-spline
MIN_PER_SPAN = 4
#: a piece of at most this many points that no cubic fits becomes the polyline of its points
SHORT_PIECE = 64


def evaluate(curve, u):
    """Points of a FitCurve at parameters u in [0, 1]."""
    return BSpline(curve.knots, curve.poles, curve.degree)(u)


def chord_parameter(pts):
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])
    return s / s[-1]


def check_parameters(u):
    """Parameters where a curve fitted to points with chord parameters u is checked:
    each point's own and the middle between neighbours."""
    out = np.empty(2 * len(u) - 1)
    out[0::2] = u
    out[1::2] = 0.5 * (u[:-1] + u[1:])
    return out


def normal_factor(r, slope):
    """r / sqrt(r^2 + r'^2): turns a radial gap of a polar curve r(theta) with slope
    r' = dr/dtheta into its normal distance (first order)."""
    return r / np.sqrt(r ** 2 + slope ** 2)


class PolarTarget:
    """A target polyline as a polar graph r(theta) (theta clockwise from +Y)."""

    def __init__(self, pts):
        theta = np.arctan2(pts[:, 0], pts[:, 1])
        self.sense = 1.0 if theta[-1] >= theta[0] else -1.0
        order = slice(None) if self.sense > 0 else slice(None, None, -1)
        self.theta, self.r = theta[order], np.hypot(pts[:, 0], pts[:, 1])[order]
        if np.any(np.diff(self.theta) <= 0):
            raise DesignError("tooth", "the tooth space is not a graph over the polar angle")
        self.slope = np.gradient(self.r, self.theta) if len(self.theta) > 2 else \
            np.full(len(self.theta), (self.r[-1] - self.r[0]) / (self.theta[-1] - self.theta[0]))

    def deviation(self, points):
        """Signed normal distance (mm) of curve points, in order along the curve, from
        the target; +inf where the curve folds back or leaves the target's range."""
        theta = np.arctan2(points[:, 0], points[:, 1])
        r = np.hypot(points[:, 0], points[:, 1])
        span = 1e-9 * (self.theta[-1] - self.theta[0])
        bad = (theta < self.theta[0] - span) | (theta > self.theta[-1] + span)
        steps = np.diff(theta) * self.sense
        folded = np.concatenate([[False], steps < -span])
        r_t = np.interp(theta, self.theta, self.r)
        slope = np.interp(theta, self.theta, self.slope)
        dev = (r - r_t) * normal_factor(r_t, slope)
        dev[bad | folded] = np.inf
        return dev


def _result(method, curve, pts, target=None):
    target = target or PolarTarget(pts)
    dev = target.deviation(evaluate(curve, check_parameters(chord_parameter(pts))))
    finite = np.isfinite(dev).all()
    return FitResult(method, curve, dev, float(np.abs(dev).max()),
                     float(np.sqrt(np.mean(dev ** 2))) if finite else float("inf"))


def knot_measure(pts):
    """Cumulative (length + turning) measure along the points, 0..1: interior knots
    are spread evenly in it, so bends get more knots than straight runs."""
    d = np.diff(pts, axis=0)
    seg = np.hypot(d[:, 0], d[:, 1])
    heading = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
    turn = np.abs(np.diff(heading, prepend=heading[0]))
    total_turn = turn.sum()
    measure = seg / seg.sum() + (turn / total_turn if total_turn > 0 else 0)
    cum = np.concatenate([[0.0], np.cumsum(measure)])
    return cum / cum[-1]


def max_poles(count, degree=3):
    """Most poles a least-squares fit of ``count`` points may have: MIN_PER_SPAN
    points in every span."""
    return max(degree + 1, (count - 1) // MIN_PER_SPAN + degree)


def interior_knots(u, measure, spans):
    """``spans - 1`` interior knots, even in ``measure``, each span holding at least
    MIN_PER_SPAN of the parameters u (forward and backward passes on the indices)."""
    count = len(u)
    want = np.searchsorted(measure, np.arange(1, spans) / spans)
    idx = want.copy()
    for t in range(len(idx)):  # at least MIN_PER_SPAN points before each knot
        low = (idx[t - 1] if t else 0) + MIN_PER_SPAN
        idx[t] = max(idx[t], low)
    for t in range(len(idx) - 1, -1, -1):  # and after it
        high = (idx[t + 1] if t + 1 < len(idx) else count) - MIN_PER_SPAN
        idx[t] = min(idx[t], high)
    idx = np.clip(idx, 1, count - 1)
    return 0.5 * (u[idx - 1] + u[idx])


def lsq_bspline(pts, n_poles, degree=3):
    """Weighted least-squares B-spline with the end poles on the end points."""
    u = chord_parameter(pts)
    n_poles = min(n_poles, max_poles(len(pts), degree))
    inner = interior_knots(u, knot_measure(pts), n_poles - degree)
    knots = np.concatenate([np.zeros(degree + 1), inner, np.ones(degree + 1)])
    basis = BSpline.design_matrix(u, knots, degree).toarray()
    seg = np.hypot(*np.diff(pts, axis=0).T)
    w = np.sqrt(np.concatenate([[seg[0]], seg[:-1] + seg[1:], [seg[-1]]]) / 2)
    rhs = pts - np.outer(basis[:, 0], pts[0]) - np.outer(basis[:, -1], pts[-1])
    inner_poles, *_ = np.linalg.lstsq(basis[:, 1:-1] * w[:, None], rhs * w[:, None], rcond=None)
    return FitCurve(degree, knots, np.vstack([pts[0], inner_poles, pts[-1]]))


def polyline(pts):
    """The target itself as a degree-1 B-spline (for pieces too short for a cubic)."""
    u = chord_parameter(pts)
    return FitCurve(1, np.concatenate([[0.0], u, [1.0]]), pts.copy())


def fit_bspline(pts, tol, degree=3):
    """The B-spline with the fewest poles whose deviation stays within +-tol, checked
    along the whole curve. A piece of fewer than 2 MIN_PER_SPAN + 1 points, or of at
    most SHORT_PIECE points that no cubic fits (a short run between two corners), is
    the polyline of its points. Raises DesignError (``fit_tolerance``) when no
    B-spline meets the tolerance."""
    target = PolarTarget(pts)
    if len(pts) < 2 * MIN_PER_SPAN + 1:
        return _result("bspline", polyline(pts), pts, target)
    cap = max_poles(len(pts), degree)
    cache = {}

    def trial(k):
        if k not in cache:
            cache[k] = _result("bspline", lsq_bspline(pts, k, degree), pts, target)
        return cache[k]

    lo, n, hi = degree, degree + 1, None  # lo: known to fail (or too few), hi: known to pass
    while hi is None:
        if trial(n).max_dev <= tol:
            hi = n
        elif n >= cap:
            break
        else:
            lo, n = n, min(2 * n, cap)
    if hi is None and len(pts) <= SHORT_PIECE:  # a short run between corners: its points, joined
        return _result("bspline", polyline(pts), pts, target)
    if hi is None:
        best = min(cache.values(), key=lambda r: r.max_dev)
        error = DesignError("fit_tolerance", f"no B-spline with up to {cap} poles keeps a flank piece within "
                            f"+-{tol * 1e3:.4g} µm of the envelope (best {best.max_dev * 1e3:.4g} µm): "
                            "raise fit_tolerance or rays")
        dev = np.where(np.isfinite(best.deviation), np.abs(best.deviation), np.inf)
        error.worst = int(np.argmax(dev)) // 2  # check points: the targets and the middles between
        raise error
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if trial(mid).max_dev <= tol:
            hi = mid
        else:
            lo = mid
    return trial(hi)


#: how many times a flank piece that no B-spline fits may be halved
SPLIT_DEPTH = 4


def fit_bspline_pieces(pts, tol, degree=3, depth=SPLIT_DEPTH):
    """B-splines of a flank piece (list of FitResult, joined end to end): one when one
    fits (:func:`fit_bspline`); else the piece is cut at the target point nearest its
    worst deviation (a bend too sharp or a corner too small to have been split) and
    each half fitted the same way, at most ``depth`` times."""
    try:
        return [fit_bspline(pts, tol, degree)]
    except DesignError as exc:
        if depth <= 0 or len(pts) < 2 * (2 * MIN_PER_SPAN + 1):
            raise
        worst = exc.worst if getattr(exc, "worst", None) is not None else len(pts) // 2
        cut = int(np.clip(worst, 2 * MIN_PER_SPAN, len(pts) - 1 - 2 * MIN_PER_SPAN))
        return (fit_bspline_pieces(pts[:cut + 1], tol, degree, depth - 1)
                + fit_bspline_pieces(pts[cut:], tol, degree, depth - 1))


def fit_polynomial(pts, degree):
    """Polynomial y'(x') in the chord frame, returned as one Bezier span."""
    origin, chord = pts[0], pts[-1] - pts[0]
    length = np.hypot(*chord)
    ex = chord / length
    ey = np.array([-ex[1], ex[0]])
    local = np.column_stack([(pts - origin) @ ex, (pts - origin) @ ey])
    s = local[:, 0] / length
    degree = min(degree, len(pts) - 1)
    coef = np.polynomial.polynomial.polyfit(s, local[:, 1], degree)
    power = np.zeros((degree + 1, 2))
    power[:, 1] = coef
    power[1, 0] = length
    bern = np.array([sum(comb(j, k) / comb(degree, k) * power[k] for k in range(j + 1))
                     for j in range(degree + 1)])
    poles = origin + bern[:, :1] * ex + bern[:, 1:] * ey
    knots = np.concatenate([np.zeros(degree + 1), np.ones(degree + 1)])
    return _result("polynomial", FitCurve(degree, knots, poles), pts)


def fit_interpolating(pts):
    """Cubic interpolating spline through every other point (chord-length knots)."""
    keep = np.arange(0, len(pts), 2)
    if keep[-1] != len(pts) - 1:
        keep = np.append(keep, len(pts) - 1)
    if len(keep) < 4:
        return _result("interpolating", polyline(pts), pts)
    u = chord_parameter(pts[keep])
    spl = make_interp_spline(u, pts[keep], k=3)
    return _result("interpolating", FitCurve(3, spl.t, spl.c), pts)
