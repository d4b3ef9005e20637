"""Double-circular-arc common-tangent flexspline tooth (Liu et al., Machines 2025,
13, 535), every length scaled by the module m.

In the tooth frame (pitch line at height e above the neutral layer) the right flank
is, from the tip down:
- the tip circle, radius r_F + h_a m about the flexspline centre, rounded into the
  convex arc by a tip fillet;
- the convex arc, radius r1, centre O1 = (-c1, e - e1);
- the common tangent T1 T2 of both arcs (material on one side of it, so the
  internal tangent): with d = O2 - O1 and its direction beta0, the unit normal
  n = (cos a, sin a), a = beta0 + arccos((r1 + r2) / |d|), T1 = O1 + r1 n,
  T2 = O2 - r2 n. The inclination a is 16.44 deg for Liu's values;
- the concave arc, radius r2, centre O2 = (pi m / 2 + c2, e + e2);
- a root fillet and the root circle r_F - h_f m up to the half pitch.
Liu's published values (m = 0.5: r1 = 0.685, c1 = 0.332, e1 = 0.155, r2 = 0.785,
c2 = 0.330, e2 = 0.134 mm) divided by m are ``LIU`` (docs/examples/liu.json). Liu does
not publish the addendum and dedendum; 0.8 m and 1.0 m are this project's choice.

The defaults are not Liu's: at e = 0 and omega* = 1 his tooth forms the envelope
over 1.3 deg of wave-generator angle only (1.4 tooth pairs in contact at Z_F = 200).
They come from this project's optimiser (``optimize``, goal: most tooth pairs,
Liu's values as the start, 2026-12-15), with r1 and r2 then reduced by 0.5 % so that
the common tangent keeps an inclination margin (the optimum lies where it
degenerates): 33 tooth pairs at omega* = 1, 69 at 0.9, 64 at 0.8, every one with a
verdict of good, on the default gear.
"""
import numpy as np

from ..errors import DesignError
from ..params import Param
from .geometry import arc, flex_arc, flex_angle, join, mirror_half, round_corner

#: Liu's published arcs (Machines 2025, 13, 535) in multiples of m
LIU = {"r1": 1.37, "c1": 0.664, "e1": 0.31, "r2": 1.57, "c2": 0.66, "e2": 0.268}

PARAMS = [
    Param("r1", 1.464, "m", "convex (addendum) arc radius / m", low=0.05, high=10.0),
    Param("c1", 0.872, "m", "convex arc centre: distance left of the tooth axis / m", low=-5.0, high=5.0),
    Param("e1", 0.091, "m", "convex arc centre: distance below the pitch line / m", low=-5.0, high=5.0),
    Param("r2", 1.786, "m", "concave (dedendum) arc radius / m", low=0.05, high=10.0),
    Param("c2", 0.816, "m", "concave arc centre: distance right of the half pitch / m", low=-5.0, high=5.0),
    Param("e2", 0.113, "m", "concave arc centre: distance above the pitch line / m", low=-5.0, high=5.0),
    Param("addendum", 0.8, "m", "addendum coefficient h_a", low=0.1, high=2.0),
    Param("dedendum", 1.0, "m", "dedendum coefficient h_f", low=0.1, high=3.0),
    Param("root_fillet", 0.2, "m", "root fillet radius coefficient", low=0.0, high=1.0),
    Param("tip_fillet", 0.1, "m", "tip rounding radius coefficient (tip circle to convex arc)", low=0.0, high=1.0),
]


def _circle_circle(c0, r0, c1, r1):
    """Both intersection points of two circles, or None."""
    d = np.subtract(c1, c0)
    dist = np.hypot(*d)
    if dist == 0 or dist > r0 + r1 or dist < abs(r0 - r1):
        return None
    a = (r0 ** 2 - r1 ** 2 + dist ** 2) / (2 * dist)
    h = np.sqrt(max(r0 ** 2 - a ** 2, 0.0))
    mid = np.asarray(c0) + a * d / dist
    perp = np.array([-d[1], d[0]]) / dist
    return mid + h * perp, mid - h * perp


def _angle(v):
    return np.arctan2(v[1], v[0])


def common_tangent(o1, r1, o2, r2):
    """Tangent points T1, T2 and inclination (rad) of the internal common tangent.

    Raises ValueError when r1 + r2 exceeds the centre distance (the arccos argument
    leaves its domain: the arcs overlap and have no common tangent).
    """
    d = np.subtract(o2, o1)
    dist = np.hypot(*d)
    ratio = (r1 + r2) / dist
    if ratio > 1:
        raise DesignError(
            "tooth.r1", f"no common tangent: r1 + r2 = {r1 + r2:.5f} mm exceeds the centre distance "
            f"|O1 O2| = {dist:.5f} mm (the arccos argument {ratio:.5f} must be <= 1); "
            "reduce r1 or r2, or move the centres apart with c1, c2")
    a = _angle(d) + np.arccos(ratio)
    n = np.array([np.cos(a), np.sin(a)])
    return np.asarray(o1) + r1 * n, np.asarray(o2) - r2 * n, a


def build(ctx, p):
    return build_arcs(ctx, p)


def build_arcs(ctx, p, middle=None):
    """The whole outline: convex arc, ``middle`` (None: the common tangent; else a
    function (o1, r1, o2, r2, t1, t2) -> (polyline from T1 to T2, T1, T2)), concave arc."""
    m, r_m, e = ctx.module, ctx.r_m, ctx.e
    half = np.pi / ctx.z_flex
    r1, r2 = p["r1"] * m, p["r2"] * m
    o1 = np.array([-p["c1"] * m, e - p["e1"] * m])
    o2 = np.array([np.pi * m / 2 + p["c2"] * m, e + p["e2"] * m])
    t1, t2, _ = common_tangent(o1, r1, o2, r2)
    link = np.vstack([t1, t2])
    if middle is not None:
        link, t1, t2 = middle(o1, r1, o2, r2, t1, t2)
    centre = (0.0, -r_m)
    r_tip = ctx.r_f + p["addendum"] * m
    r_root = ctx.r_f - p["dedendum"] * m

    hits = _circle_circle(centre, r_tip, o1, r1)
    if hits is None:
        raise DesignError("tooth.addendum", f"{p['addendum']:g}: the tip circle misses the convex arc")
    tip_pt = max(hits, key=lambda q: q[0])
    if tip_pt[0] <= 0:
        raise DesignError("tooth.addendum", f"{p['addendum']:g} too large: the tooth is pointed below the tip circle")
    if tip_pt[1] <= t1[1]:
        raise DesignError("tooth.addendum", f"{p['addendum']:g} too small: the tip circle cuts the tooth "
                         "below the convex arc's tangent point")
    hits = _circle_circle(centre, r_root, o2, r2)
    if hits is None:
        raise DesignError("tooth.dedendum", f"{p['dedendum']:g}: the root circle misses the concave arc")
    root_pt = min(hits, key=lambda q: q[0])
    if root_pt[1] >= t2[1]:
        raise DesignError("tooth.dedendum", f"{p['dedendum']:g} too small: the root circle cuts the concave arc "
                         "above its tangent point")
    t_root = flex_angle(root_pt, r_m)[0]
    if t_root >= half:
        raise DesignError("tooth.dedendum", f"{p['dedendum']:g} too deep: the concave arcs of neighbouring "
                         "teeth meet above the root circle")

    tol = ctx.tol
    tip = flex_arc(r_tip, 0.0, flex_angle(tip_pt, r_m)[0], r_m, tol)
    a_tip, a_t1 = _angle(tip_pt - o1), _angle(t1 - o1)
    convex = arc(o1, r1, a_tip, a_t1, tol)
    tip, convex = round_corner(tip, convex, p["tip_fillet"], m, -1, "tooth.tip_fillet", "on the tip land", tol)
    a_t2, a_root = _angle(t2 - o2), _angle(root_pt - o2)
    if a_root < a_t2:
        a_root += 2 * np.pi
    concave = arc(o2, r2, a_t2, a_root, tol)
    root = flex_arc(r_root, t_root, half, r_m, tol)
    lower = join(link, concave)
    lower, root = round_corner(lower, root, p["root_fillet"], m, +1, "tooth.root_fillet",
                               "between the concave arc and the root land", tol)
    right = join(tip, convex, lower, root)
    return mirror_half(right)
