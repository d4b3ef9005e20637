"""The final circular-spline tooth space as pieces (for CAD) and as points.

One tooth space over one pitch, in polar order from theta = -pi/Z_R to pi/Z_R:
tip arc, the left flank's curves (tip to apex), the right flank's curves (apex to
tip), tip arc. Arcs are about the circular-spline centre; a flank has one curve per
smooth piece (it is split where the envelope has a corner), joined end to end.
"""
from collections import namedtuple

import numpy as np

from .fitting import evaluate

Arc = namedtuple("Arc", "radius theta0 theta1")
Flank = namedtuple("Flank", "curve reverse")

#: points per knot span where a flank curve is sampled
PER_SPAN = 64


def pieces(space, left_curves, right_curves, period):
    """Tip arc, left flank curves, right flank curves, tip arc (polar order)."""
    def angle(p):
        return float(np.arctan2(p[0], p[1]))

    l0 = evaluate(left_curves[0], 0.0)
    r0 = evaluate(right_curves[0], 0.0)
    return ([Arc(space.r_tip, -period / 2, angle(l0))]
            + [Flank(c, False) for c in left_curves]
            + [Flank(c, True) for c in reversed(right_curves)]
            + [Arc(space.r_tip, angle(r0), period / 2)])


def spans(curve):
    """Number of non-empty knot spans of a curve."""
    return max(1, int(np.count_nonzero(np.diff(np.unique(curve.knots)))))


def sample_piece(piece, per_span=PER_SPAN, arc_sagitta=None):
    """Points (k, 2) along one piece, in polar order: flanks at ``per_span`` points per
    knot span, arcs with a chord error below ``arc_sagitta`` (mm; default 1e-6 r)."""
    if isinstance(piece, Arc):
        sag = arc_sagitta or 1e-6 * piece.radius
        step = 2 * np.arccos(max(0.0, 1 - sag / piece.radius))
        count = max(2, int(np.ceil(abs(piece.theta1 - piece.theta0) / step)) + 1)
        th = np.linspace(piece.theta0, piece.theta1, count)
        return np.column_stack([piece.radius * np.sin(th), piece.radius * np.cos(th)])
    knots = np.unique(piece.curve.knots)
    u = (knots[:-1, None] + np.diff(knots)[:, None] * (np.arange(per_span) / per_span)[None, :]).ravel()
    u = np.append(u, knots[-1])
    return evaluate(piece.curve, u[::-1] if piece.reverse else u)


def sample(parts, per_span=PER_SPAN, arc_sagitta=None):
    """Points (n, 2) along all pieces in polar order, each junction once."""
    out = []
    for piece in parts:
        pts = sample_piece(piece, per_span, arc_sagitta)
        out.append(pts if not out else pts[1:])
    return np.vstack(out)


def polar(points):
    """(theta, r) of points (clockwise polar angle from +Y)."""
    return np.arctan2(points[:, 0], points[:, 1]), np.hypot(points[:, 0], points[:, 1])


def junctions(parts):
    """Polar angles where two pieces meet (tip arc to flank, flank piece to piece)."""
    out = []
    for piece in parts[1:]:
        if isinstance(piece, Arc):
            out.append(piece.theta0)
        else:
            p = evaluate(piece.curve, 1.0 if piece.reverse else 0.0)
            out.append(float(np.arctan2(p[0], p[1])))
    return np.array(out)
