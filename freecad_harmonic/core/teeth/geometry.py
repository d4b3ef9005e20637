"""Plane-curve helpers for building tooth outlines as dense polylines.

Conventions: points are ``(x, y)`` rows of an ``(n, 2)`` array, in mm, in the
flexspline tooth frame (origin on the neutral layer, +y along the tooth axis).
The flexspline centre is at ``(0, -r_m)``; a "flexspline polar" angle ``t`` is
measured clockwise from +y about that centre, so ``x = R sin t``.
"""
import numpy as np

def sample_curve(f, t0, t1, tol, n0=16, max_depth=14):
    """Sample the parametric curve ``f(t) -> (n, 2)`` on [t0, t1] adaptively.

    Segments are split until the curve's midpoint lies within ``tol`` (mm) of the chord.
    Returns the points in order of t, ends included.
    """
    t = np.linspace(t0, t1, n0 + 1)
    for _ in range(max_depth):
        p = f(t)
        tm = 0.5 * (t[:-1] + t[1:])
        pm = f(tm)
        a, b = p[:-1], p[1:]
        d = b - a
        length = np.hypot(d[:, 0], d[:, 1])
        safe = np.where(length > 0, length, 1.0)
        dev = np.abs(d[:, 0] * (pm - a)[:, 1] - d[:, 1] * (pm - a)[:, 0]) / safe
        bad = dev > tol
        if not bad.any():
            return p
        t = np.sort(np.concatenate([t, tm[bad]]))
        if t0 > t1:
            t = t[::-1]
    return f(t)


def arc(center, radius, a0, a1, tol):
    """Circular arc about ``center`` from math angle a0 to a1 (rad, counter-clockwise from +x)."""
    cx, cy = center
    n = max(2, int(np.ceil(abs(a1 - a0) / (2.0 * np.arccos(max(0.0, 1.0 - tol / radius))))) + 1)
    a = np.linspace(a0, a1, n)
    return np.column_stack([cx + radius * np.cos(a), cy + radius * np.sin(a)])


def flex_polar(radius, t, r_m):
    """Point at flexspline-polar radius ``radius`` and clockwise angle ``t`` (tooth frame)."""
    return np.column_stack([radius * np.sin(t), radius * np.cos(t) - r_m])


def flex_arc(radius, t0, t1, r_m, tol):
    """Arc of the flexspline circle of ``radius`` between clockwise angles t0 and t1."""
    return arc((0.0, -r_m), radius, np.pi / 2 - t0, np.pi / 2 - t1, tol)


def flex_angle(p, r_m):
    """Clockwise angle of points about the flexspline centre."""
    p = np.atleast_2d(p)
    return np.arctan2(p[:, 0], p[:, 1] + r_m)


#: points closer than this (mm) where pieces meet are merged
MERGE = 1e-6


def join(*pieces):
    """Concatenate polylines, merging end points closer than MERGE where pieces meet
    (a fillet's tangent point can land a nanometre from a vertex)."""
    out = [np.asarray(pieces[0], float)]
    for piece in pieces[1:]:
        piece = np.asarray(piece, float)
        while len(piece) and np.hypot(*(piece[0] - out[-1][-1])) < MERGE:
            piece = piece[1:]
        while len(out[-1]) > 1 and len(piece) and np.hypot(*(piece[0] - out[-1][-1])) < MERGE:
            out[-1] = out[-1][:-1]
        out.append(piece)
    return np.vstack([p for p in out if len(p)])


def mirror_half(right):
    """Whole symmetric outline from its right half (tip centre first, root last).

    The result runs from the left root land to the right root land.
    """
    left = right[::-1] * np.array([-1.0, 1.0])
    return join(left, right)


def vertex_normals(p):
    """Unit normals to the left of the direction of travel, one per vertex."""
    d = np.gradient(p, axis=0)
    n = np.column_stack([-d[:, 1], d[:, 0]])
    return n / np.hypot(n[:, 0], n[:, 1])[:, None]


def segment_intersections(p, q):
    """All proper crossings of polylines p and q: list of (i, j, s, t, point).

    Segment i of p is p[i] + s (p[i+1]-p[i]), segment j of q likewise with t.
    """
    a, b = p[:-1], p[1:]
    c, d = q[:-1], q[1:]
    r = (b - a)[:, None, :]
    s_ = (d - c)[None, :, :]
    denom = r[..., 0] * s_[..., 1] - r[..., 1] * s_[..., 0]
    qp = c[None, :, :] - a[:, None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        s = (qp[..., 0] * s_[..., 1] - qp[..., 1] * s_[..., 0]) / denom
        t = (qp[..., 0] * r[..., 1] - qp[..., 1] * r[..., 0]) / denom
    hit = (denom != 0) & (s >= 0) & (s <= 1) & (t >= 0) & (t <= 1)
    out = []
    for i, j in zip(*np.nonzero(hit)):
        out.append((i, j, s[i, j], t[i, j], a[i] + s[i, j] * (b[i] - a[i])))
    return out


def fillet(p, q, radius, side, tol):
    """Round the corner where polyline ``p`` ends and polyline ``q`` starts.

    The fillet circle of ``radius`` lies on the ``side`` (+1 left, -1 right of the
    direction of travel) of both curves. Both curves are offset by the radius, the
    offsets are intersected to find the centre, and the tangent points are the
    feet of the centre on each curve. Returns (p trimmed, arc, q trimmed).
    Raises ValueError when the offsets do not meet (radius too large).
    """
    po = p + side * radius * vertex_normals(p)
    qo = q + side * radius * vertex_normals(q)
    hits = segment_intersections(po, qo)
    if not hits:
        raise ValueError("fillet radius too large for the corner")
    i, j, s, t, c = max(hits, key=lambda h: (h[0] + h[2]) - (h[1] + h[3]))
    ta = p[i] + s * (p[i + 1] - p[i])
    tb = q[j] + t * (q[j + 1] - q[j])
    a0 = np.arctan2(*(ta - c)[::-1])
    a1 = np.arctan2(*(tb - c)[::-1])
    # sweep the short way round, in the sense that keeps the arc on the corner
    da = (a1 - a0 + np.pi) % (2 * np.pi) - np.pi
    rounded = arc(c, radius, a0, a0 + da, tol)
    return join(p[: i + 1], ta[None]), rounded, join(tb[None], q[j + 1:])


def round_corner(p, q, coefficient, module, side, parameter, where, tol):
    """Fillet of radius ``coefficient`` x module between p's end and q's start (none
    when the coefficient is 0); returns (p with the arc appended, q trimmed).
    A fillet that does not fit raises DesignError naming ``parameter``."""
    from ..errors import DesignError

    if coefficient <= 0:
        return p, q
    try:
        p, arc_pts, q = fillet(p, q, coefficient * module, side, tol)
    except ValueError:
        raise DesignError(parameter, f"{coefficient:g} does not fit {where}") from None
    return join(p, arc_pts), q
