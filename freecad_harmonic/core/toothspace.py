"""From the exact envelope to the circular-spline tooth space.

- Backlash: the flanks move out by a normal offset delta. The boundary polyline is
  offset along its outward normals and its outer boundary taken again with the same
  polar extraction, which is the boundary of the swept region dilated by a disc of
  radius delta (loops at notches fall inside and drop out).
- Tip circle (the circular spline's addendum, its smallest radius):
  r_tip = max(largest radius of the flexspline tooth at the minor axis, envelope at
  the middle of the circular-spline tooth, theta = +-pi/Z_R) + c_tip m. The second
  term rules when the flexspline's root lands near the major axis rise above its
  tip at the minor axis (teeth short for the deformation, omega* large).
- Root: the top c_root m / 2 of the (dilated) envelope is lifted smoothly by up to
  c_root m (:func:`lift`), so the root lies c_root m above the flexspline tip at the
  major axis, r_root = r_top + c_root m, and the envelope below r_top - c_root m / 2,
  the working flank, is kept exactly.
- Each flank runs from where the lifted envelope rises above the tip circle to the
  apex, the middle of the top of the lifted envelope, where the two flanks meet.
- Corners: where the envelope's tangent jumps (two branches of the swept boundary
  cross, or a tooth corner's path takes over from a flank's envelope) a flank is
  split, with the corner point found by intersecting the two branches, so that each
  piece is smooth and is fitted on its own (see :mod:`.fitting`).

The target is kept at every ray of the envelope (``theta``, ``r_target``); the flank
polylines that the fit sees take every other ray (:data:`FIT_EVERY`), so that the
rays in between check the fitted curves where they were not fitted.
"""
from collections import namedtuple

import numpy as np

from .envelope import polar_hits
from .errors import Refusal

ToothSpace = namedtuple(
    "ToothSpace",
    "r_tip r_root tip_major tip_minor theta_centre left right theta r_target r_working flank_range")
"""left/right: lists of flank polylines (k, 2), each a smooth piece, in order from the
tip circle to the apex; theta, r_target: the dilated and lifted envelope at every ray;
r_working: the radius below which the flank is the (dilated) envelope itself;
flank_range: (theta_left_tip, theta_right_tip), the polar angles where the flanks
leave the tip circle."""

#: the fit takes every FIT_EVERY-th ray; the others are kept for the check
FIT_EVERY = 2
#: a turn of the target polyline by more than this at one place is a corner (rad)
CORNER_TURN = np.radians(4.0)
#: ... and by more than this many times as much as the polyline two vertices away
CORNER_CONTRAST = 5.0


def tooth_radius(outline, wg, phi):
    """Largest radius of the tooth outline placed at wave-generator angle phi (mm)."""
    X, Y = wg.transform(outline, np.atleast_1d(phi))
    return float(np.hypot(X, Y).max())


def minor_axis_tip(outline, wg):
    """Largest radius of the flexspline tooth at the minor axis (either side), mm."""
    return max(tooth_radius(outline, wg, np.pi / 2), tooth_radius(outline, wg, -np.pi / 2))


def tip_circle(design, tip_minor, r_ends):
    """The circular spline's tip circle (mm): it must clear the flexspline tip at the
    minor axis and whatever passes under the middle of the circular-spline tooth (the
    boundary at the pitch ends, ``r_ends``: the root lands near the major axis), by
    c_tip m."""
    return max(tip_minor, *r_ends) + design.tip_clearance * design.module


def outward_normals(x, y):
    """Outward unit normals of a boundary traversed with theta increasing (clockwise)."""
    tx, ty = np.gradient(x), np.gradient(y)
    length = np.hypot(tx, ty)
    return -ty / length, tx / length


def dilate(theta, r, delta, period):
    """Boundary r(theta) of the region dilated by a disc of radius delta (mm)."""
    if delta <= 0:
        return r.copy()
    x, y = r * np.sin(theta), r * np.cos(theta)
    nx, ny = outward_normals(x, y)
    hits = polar_hits((x + delta * nx)[None], (y + delta * ny)[None], theta, period)
    out = hits[0]
    missing = ~np.isfinite(out)
    out[missing] = r[missing] + delta  # ends of the pitch, where the offset curve ends
    return out


def _crossing(theta, r, level, i, step):
    """Walk from index i by ``step`` until r drops to ``level``: (last index above,
    polar angle of the crossing)."""
    j = i
    while 0 <= j + step < len(r) and r[j + step] > level:
        j += step
    k = j + step
    if not 0 <= k < len(r):
        raise Refusal("tip_clearance", "the tooth space never drops to the tip circle inside one pitch: "
                      "the flexspline tooth is too wide for this circular-spline pitch (try a smaller "
                      "omega_star, or a thinner tooth)", "interference")
    w = (r[j] - level) / (r[j] - r[k])
    return j, theta[j] + w * (theta[k] - theta[j])


#: height of the lifted band at the top of the envelope, as a fraction of c_root m
LIFT_BAND = 0.5


def lift(r, r_top, clearance):
    """Root clearance as a smooth radial lift of the top of the envelope (mm).

    r + c S((r - r_k) / h), h = LIFT_BAND c, r_k = r_top - h, S(u) = u^2 (3 - 2u) on
    [0, 1]: zero below r_k, c at the top, C1, and increasing in r (slope at most
    1 + 1.5 c / h = 4), so the lifted curve stays a graph over theta and never comes
    closer to the flexspline than the envelope.
    """
    if clearance <= 0:
        return r.copy()
    band = LIFT_BAND * clearance
    u = np.clip((r - (r_top - band)) / band, 0.0, 1.0)
    return r + clearance * u * u * (3 - 2 * u)


def polar_points(theta, r):
    return np.column_stack([r * np.sin(theta), r * np.cos(theta)])


def _line_cross(p0, p1, q0, q1):
    """Intersection of the lines p0 p1 and q0 q1, or None when parallel."""
    d1, d2 = p1 - p0, q1 - q0
    den = d1[0] * d2[1] - d1[1] * d2[0]
    if abs(den) < 1e-300:
        return None
    t = ((q0 - p0)[0] * d2[1] - (q0 - p0)[1] * d2[0]) / den
    return p0 + t * d1


def split_at_corners(points, turn=CORNER_TURN, contrast=CORNER_CONTRAST, on_target=None):
    """Split a polyline at its corners: list of pieces sharing their end points.

    A corner is a vertex where the polyline turns by more than ``turn`` and by more
    than ``contrast`` times as much as two vertices before and after it (a smooth bend
    sampled coarsely turns about as much at its neighbours), or a chord whose two
    ends together turn so (the corner lies inside the chord: the two neighbouring
    chords are extended to meet there, and that point joins both pieces, when
    ``on_target(q)`` accepts it; else the piece ends on the chord's first point).
    """
    if len(points) < 8:
        return [points]
    d = np.diff(points, axis=0)
    heading = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
    bend = np.abs(np.diff(heading))  # bend[j]: at vertex j + 1
    padded = np.concatenate([np.zeros(2), bend, np.zeros(2)])

    def quiet(j0, j1, amount):
        """The bends two places outside vertices j0..j1 are small against ``amount``."""
        return contrast * max(padded[j0], padded[j1 + 4]) < amount

    cuts = []  # (index of the last point of the piece, corner point or None)
    j = 1
    while j < len(bend) - 1:
        pair = bend[j] + bend[j + 1]
        if pair > turn and j + 3 < len(points) and quiet(j, j + 1, pair) and \
                min(bend[j], bend[j + 1]) > 0.2 * pair:
            q = _line_cross(points[j], points[j + 1], points[j + 2], points[j + 3])
            if q is not None and np.hypot(*(q - points[j + 1])) < np.hypot(*(points[j + 2] - points[j + 1])):
                if on_target is None or on_target(q):
                    cuts.append((j + 1, q))
                else:
                    cuts.append((j + 1, None))
                j += 4
                continue
        if bend[j] > turn and quiet(j, j, bend[j]):
            cuts.append((j + 1, None))
            j += 3
            continue
        j += 1
    pieces, first, lead = [], 0, None
    for end, q in cuts:
        body = points[first:end + 1] if lead is None else np.vstack([lead, points[first:end + 1]])
        if q is None:
            pieces.append(body)
            first, lead = end, None
        else:
            pieces.append(np.vstack([body, q]))
            first, lead = end + 1, q
    tail = points[first:] if lead is None else np.vstack([lead, points[first:]])
    pieces.append(tail)
    return [p for p in pieces if len(p) >= 2]


def tooth_space(design, boundary, outline, wg, band=0.0):
    """The completed tooth space (see the module docstring).

    The flanks are built on the envelope dilated by ``design.backlash + band``: the
    fit then straddles that curve by +-band, so the fitted flank lies between the
    backlash-offset envelope and 2 band outside it, and ends exactly on the circles.
    """
    m = design.module
    tip_major = tooth_radius(outline, wg, 0.0)
    tip_minor = minor_axis_tip(outline, wg)
    clearance = design.root_clearance * m
    theta = boundary.theta
    dilated = dilate(theta, boundary.r, design.backlash + band, design.pitch_angle)
    r_tip = tip_circle(design, tip_minor, (dilated[0], dilated[-1]))
    n = len(dilated)
    mid = slice(n // 4, n - n // 4)
    top = np.flatnonzero(dilated[mid] >= dilated[mid].max() - 1e-6 * m)
    i_centre = n // 4 + int(round(0.5 * (top[0] + top[-1])))  # middle of the top land
    i_centre -= i_centre % FIT_EVERY  # on a ray the fit sees
    r_top = dilated[i_centre]
    r_target = lift(dilated, max(r_top, tip_major + design.backlash + band), clearance)
    r_root = r_target[i_centre]
    if r_root <= r_tip:
        raise Refusal("tip_clearance", f"the tooth space is {(r_tip - r_root) * 1e3:.3f} µm shallower than "
                      "the tip circle: the teeth do not mesh (raise omega_star, or lower tip_clearance)", "no_mesh")
    def on_target(q):
        """A corner point lies on the target at every ray (the fit sees every other)."""
        th, r = np.arctan2(q[0], q[1]), np.hypot(q[0], q[1])
        return abs(r - np.interp(th, theta, r_target)) <= band / 2

    flanks = {}
    ends = {}
    for side, step in (("left", -1), ("right", +1)):
        j, th_tip = _crossing(theta, r_target, r_tip, i_centre, step)
        # fitted rays: every FIT_EVERY-th, from the first one past the tip circle to the apex
        idx = np.arange(i_centre, j + step, step)
        idx = idx[(idx % FIT_EVERY == 0)]
        pts = np.vstack([polar_points(np.array([th_tip]), np.array([r_tip])),
                         polar_points(theta[idx[::-1]], r_target[idx[::-1]])])
        flanks[side] = split_at_corners(pts, on_target=on_target)
        ends[side] = th_tip
    return ToothSpace(r_tip, r_root, tip_major, tip_minor, theta[i_centre], flanks["left"], flanks["right"],
                      theta, r_target, r_root - (1 + LIFT_BAND) * clearance, (ends["left"], ends["right"]))
