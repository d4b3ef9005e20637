"""A smooth curve as a chain of circular arcs within a tolerance (biarcs), for wire EDM.

Wire-EDM and many CNC controllers take lines and arcs only. Each fitted flank curve
C(u) (a B-spline) is replaced by tangent-continuous arcs, built by recursive
subdivision of its parameter range:

- on [u0, u1] take the ends p1 = C(u0), p2 = C(u1) and the unit tangents t1, t2;
- the biarc with equal tangent lengths d from both ends (Bolton 1975; Meek and Walton,
  "Approximating smooth planar curves by arc splines", J. Comput. Appl. Math. 59,
  1995): with v = p2 - p1 and t = t1 + t2,
      d = (-(v.t) + sqrt((v.t)^2 + 2 (1 - t1.t2) v.v)) / (2 (1 - t1.t2)),
  (d = v.v / (4 v.t2) when t1 = t2); the arcs meet at
      q = (p1 + p2 + d (t1 - t2)) / 2
  with a common tangent there. The first arc is tangent to t1 at p1 and passes
  through q; its centre lies on p1's normal n1 at the signed radius
      r1 = |q - p1|^2 / (2 n1.(q - p1)),
  the second likewise from p2 (a radius beyond :data:`STRAIGHT` times the chord is a
  line);
- the deviation is the largest distance of the curve, sampled at :data:`SAMPLES`
  points per knot span of [u0, u1] (at least :data:`SAMPLES`), from the two arcs; over
  the tolerance the range is halved and each half fitted again.

A degree-1 curve (a polyline piece) is its lines. Every chain is G1 inside a curve
and meets the curve's own ends exactly, so corners of the envelope stay corners.
All lengths are in the curve's unit (mm).
"""
from collections import namedtuple

import numpy as np
from scipy.interpolate import BSpline

from .errors import DesignError
from .params import module_share

#: one arc of a chain: centre (x, y), radius > 0, start and end point, ccw (bool)
ArcSeg = namedtuple("ArcSeg", "centre radius start end ccw")
#: a straight segment of a chain
LineSeg = namedtuple("LineSeg", "start end")

#: curve points per knot span where a biarc's deviation is measured
SAMPLES = 48
#: an arc whose radius exceeds this many chords is drawn as a line
STRAIGHT = 1e7
#: halvings of a parameter range before a curve is declared unfit for arcs
MAX_DEPTH = 40
#: the default tolerance is m / EDM_DIVISOR (1 µm at m = 0.2 mm)
EDM_DIVISOR = 200.0
#: the allowed tolerance, in multiples of m
EDM_RANGE = (1e-4, 0.05)


def check_tolerance(tol, module):
    """tol (mm), or the default m / EDM_DIVISOR when it is 0; one line naming the
    range otherwise."""
    return module_share("edm_tolerance", tol, module, EDM_DIVISOR, *EDM_RANGE)


def _unit(v):
    return v / np.hypot(*v)


def _left(t):
    return np.array([-t[1], t[0]])


def _arc(p, t, q):
    """The arc from p, tangent to t there, through q (a LineSeg when straight)."""
    chord = q - p
    n = _left(t)
    h = float(n @ chord)
    length2 = float(chord @ chord)
    if abs(h) * STRAIGHT <= np.sqrt(length2):
        return LineSeg(p, q)
    r = length2 / (2 * h)
    return ArcSeg(p + r * n, abs(r), p, q, r > 0)


def _reverse(seg):
    if isinstance(seg, LineSeg):
        return LineSeg(seg.end, seg.start)
    return ArcSeg(seg.centre, seg.radius, seg.end, seg.start, not seg.ccw)


def biarc(p1, t1, p2, t2):
    """The two segments of the equal-tangent biarc from (p1, t1) to (p2, t2)."""
    v = p2 - p1
    c = float(t1 @ t2)
    vt = float(v @ (t1 + t2))
    vv = float(v @ v)
    if 1 - c < 1e-12:
        vt2 = float(v @ t2)
        if abs(vt2) < 1e-300:
            raise DesignError("edm_tolerance", "a curve turns back on itself: no biarc joins its ends")
        d = vv / (4 * vt2)
    else:
        d = (-vt + np.sqrt(vt * vt + 2 * (1 - c) * vv)) / (2 * (1 - c))
    q = 0.5 * (p1 + p2 + d * (t1 - t2))
    return [_arc(p1, t1, q), _reverse(_arc(p2, -t2, q))]


def _sweep(seg):
    """The arc's angle (rad, >= 0) from start to end in its own direction."""
    a0 = np.arctan2(*(seg.start - seg.centre)[::-1])
    a1 = np.arctan2(*(seg.end - seg.centre)[::-1])
    return (a1 - a0) % (2 * np.pi) if seg.ccw else (a0 - a1) % (2 * np.pi)


def distance(seg, points):
    """Distance (n,) of points from one segment."""
    if isinstance(seg, LineSeg):
        d = seg.end - seg.start
        t = np.clip((points - seg.start) @ d / max(float(d @ d), 1e-300), 0.0, 1.0)
        return np.hypot(*(points - seg.start - t[:, None] * d).T)
    rel = points - seg.centre
    a0 = np.arctan2(*(seg.start - seg.centre)[::-1])
    a = np.arctan2(rel[:, 1], rel[:, 0])
    along = (a - a0) % (2 * np.pi) if seg.ccw else (a0 - a) % (2 * np.pi)
    radial = np.abs(np.hypot(rel[:, 0], rel[:, 1]) - seg.radius)
    ends = np.minimum(np.hypot(*(points - seg.start).T), np.hypot(*(points - seg.end).T))
    return np.where(along <= _sweep(seg), radial, ends)


def segment_points(seg, sagitta):
    """Points along a segment, chords within ``sagitta`` of it."""
    if isinstance(seg, LineSeg):
        return np.array([seg.start, seg.end])
    step = 2 * np.arccos(max(0.0, 1 - sagitta / seg.radius))
    sweep = _sweep(seg)
    count = max(2, int(np.ceil(sweep / max(step, 1e-9))) + 1)
    a0 = np.arctan2(*(seg.start - seg.centre)[::-1])
    a = a0 + (1 if seg.ccw else -1) * np.linspace(0.0, sweep, count)
    return seg.centre + seg.radius * np.column_stack([np.cos(a), np.sin(a)])


def arc_chain(curve, tol):
    """Segments (ArcSeg / LineSeg) from C(0) to C(1) of a FitCurve (degree, knots,
    poles), each within ``tol`` of the curve (see the module)."""
    spline = BSpline(np.asarray(curve.knots, float), np.asarray(curve.poles, float), int(curve.degree))
    knots = np.unique(np.asarray(curve.knots, float))
    if int(curve.degree) == 1:
        pts = spline(knots)
        return [LineSeg(a, b) for a, b in zip(pts[:-1], pts[1:]) if np.hypot(*(b - a)) > 0]
    deriv = spline.derivative()

    def tangent(u):
        return _unit(deriv(u))

    out = []
    stack = [(float(knots[0]), float(knots[-1]), 0)]
    while stack:
        u0, u1, depth = stack.pop()
        inside = np.count_nonzero((knots > u0) & (knots < u1)) + 1
        u = np.linspace(u0, u1, SAMPLES * inside + 1)
        pts = spline(u)
        segs = biarc(pts[0], tangent(u0), pts[-1], tangent(u1))
        dev = np.minimum(distance(segs[0], pts), distance(segs[1], pts)).max()
        if dev <= tol:
            out += segs
        elif depth >= MAX_DEPTH:
            raise DesignError("edm_tolerance", f"{tol:g} mm: the curve is not held by arcs that close")
        else:
            mid = 0.5 * (u0 + u1)
            stack += [(mid, u1, depth + 1), (u0, mid, depth + 1)]
    return out


def reversed_chain(segs):
    """The same chain walked from its end to its start."""
    return [_reverse(s) for s in reversed(segs)]
