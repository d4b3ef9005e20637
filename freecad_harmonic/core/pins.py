"""Dimensions a workshop measures: between two pins of the circular spline and over
two pins of the (undeformed) flexspline, for any tooth outline.

The pin touches the working flank at the middle of its height, found exactly on the
curves that are built (the circular spline's fitted profile, the flexspline's
outline): at the contact point P with unit normal n into the tooth space, the pin's
centre is C = P + (d_p / 2) n, and its diameter d_p is the one for which C lies
d_p / 2 from the facing flank too (brentq; asymmetric teeth alike). With |C| the
centre's distance from the gear axis and Z the tooth count (ISO 21771, DIN 3960 for
the dimension over and between balls or pins):

    flexspline (external):     M = 2 |C| c + d_p
    circular spline (internal): M = 2 |C| c - d_p
    c = 1 for an even Z, cos(pi / (2 Z)) for an odd one (the pins half a pitch off
    the diameter).

Sensitivity (µm of M per µm of profile offset along the normal, both flanks): the pin
moves along its radius by delta / |n . u_C| (u_C the unit radius through C), both pins,
so dM / d delta = 2 c / |n . u_C|; a thicker flexspline tooth raises M over pins, a
wider circular-spline space (thinner teeth) raises M between pins.

The ideal d_p is rarely a pin the workshop holds: "standard" gives the same figures for
the gauge pin nearest it (PIN_STEP), seated where it touches both flanks (its centre
found along the working flank by brentq), with the radius of its contact.
"""
import numpy as np
from scipy.optimize import brentq

from .clearance import WORKING

#: where the pin touches: this share of the working flank's height above its lower end
CONTACT = 0.5
#: the step of the gauge pins a workshop holds (mm): metric pin-gauge sets come in
#: 0.01 mm steps; the standard pin is the ideal diameter rounded to it
PIN_STEP = 0.01
#: radii tried along the flank for the standard pin's seat before brentq refines it
SEAT_STEPS = 400


def _at_radius(poly, radius, r=None):
    """(point, unit tangent) of the polyline where its distance from the origin first
    reaches ``radius`` (the polyline runs across that radius); ``r``: the vertices'
    distances, when known. ``radius`` an array (m,): (points (m, 2), tangents (m, 2))."""
    r = np.hypot(*poly.T) if r is None else r
    many = np.atleast_1d(np.asarray(radius, dtype=float))
    k = _first_crossing(r, many)
    t = (many - r[k]) / (r[k + 1] - r[k])
    d = poly[k + 1] - poly[k]
    point, tangent = poly[k] + t[:, None] * d, d / np.hypot(*d.T)[:, None]
    return (point, tangent) if np.ndim(radius) else (point[0], tangent[0])


def _first_crossing(r, radius):
    """For each radius (m,), the first k where sign(r - radius) changes between r[k]
    and r[k + 1]: from r[0] below it, the first vertex at or above it (the running
    largest reaches it); from above, the first at or below it; from r[0] on it, the
    first off it."""
    s0 = np.sign(r[0] - radius)
    up = np.searchsorted(np.maximum.accumulate(r), radius, side="left")  # first r[j] >= radius
    down = np.searchsorted(-np.minimum.accumulate(r), -radius, side="left")  # first r[j] <= radius
    off = np.argmax(r != r[0])
    j = np.where(s0 < 0, up, np.where(s0 > 0, down, off))
    if np.any((j <= 0) | (j >= len(r))):
        raise IndexError("the polyline does not run across that radius")
    return j - 1


def _distances(points, poly):
    """Distance (m,) of each point (m, 2) to the polyline (every segment, in numpy: the
    seat's scan of SEAT_STEPS radii at once; brentq then refines with shapely's own
    distance)."""
    ax, ay = poly[:-1, 0], poly[:-1, 1]
    bx, by = np.diff(poly[:, 0]), np.diff(poly[:, 1])
    inv = 1.0 / np.maximum(bx * bx + by * by, 1e-300)
    out = np.empty(len(points))
    for lo in range(0, len(points), 128):  # 128 points x the segments at a time
        rx = points[lo:lo + 128, 0, None] - ax
        ry = points[lo:lo + 128, 1, None] - ay
        u = np.clip((rx * bx + ry * by) * inv, 0.0, 1.0)
        rx -= u * bx
        ry -= u * by
        out[lo:lo + 128] = np.sqrt((rx * rx + ry * ry).min(axis=1))
    return out


def _pin(contact, normal, facing, low, high):
    """(d_p, centre): the pin through ``contact`` along ``normal`` that touches the
    polyline ``facing`` too, d_p searched in (low, high) mm."""
    from shapely.geometry import LineString, Point

    line = LineString(facing)

    def excess(d):
        return line.distance(Point(contact + d / 2 * normal)) - d / 2

    d = brentq(excess, low, high, xtol=1e-12)
    return d, contact + d / 2 * normal


def _seated(flank, orient, facing, diameter):
    """(centre, normal) of the pin of ``diameter`` (mm) that touches the polyline
    ``flank`` and ``facing`` both, or None: along the flank, at its radius rho, the
    point P(rho) with the normal n(rho) = orient(tangent) into the space gives the
    centre C = P + d / 2 n; brentq finds rho where C lies d / 2 from ``facing``
    (the seat nearest the flank's middle when there are several)."""
    from shapely.geometry import LineString, Point

    line = LineString(facing)
    r = np.hypot(*flank.T)
    lo, hi = r.min(), r.max()
    span = hi - lo

    def at(rho):
        point, tangent = _at_radius(flank, rho, r)
        normal = orient(point, tangent)
        return point + diameter / 2 * normal, normal

    def excess(rho):
        return line.distance(Point(at(rho)[0])) - diameter / 2

    rhos = np.linspace(lo + 1e-9 * span, hi - 1e-9 * span, SEAT_STEPS)
    points, tangents = _at_radius(flank, rhos, r)  # the same points as at(), all radii at once
    centres = np.array([p + diameter / 2 * orient(p, t) for p, t in zip(points, tangents)])
    values = _distances(centres, facing) - diameter / 2  # its sign brackets brentq's root
    change = np.nonzero(np.sign(values[:-1]) * np.sign(values[1:]) < 0)[0]
    if not len(change):
        return None
    k = change[np.argmin(np.abs(rhos[change] - (lo + hi) / 2))]
    rho = brentq(excess, rhos[k], rhos[k + 1], xtol=1e-13)
    return at(rho)


def _standard(ideal, flank, orient, facing, z, sign, step=PIN_STEP):
    """The figures (:func:`_figures`) with the gauge pin nearest the ideal diameter,
    seated on both flanks (:func:`_seated`), with its contact radius; None when that
    pin finds no seat on the flanks."""
    diameter = max(step, round(ideal / step) * step)
    seat = _seated(flank, orient, facing, diameter)
    if seat is None:
        return None
    centre, normal = seat
    out = _figures(diameter, centre, normal, z, sign)
    out["contact_radius"] = float(np.hypot(*(centre - diameter / 2 * normal)))
    return out


def _figures(d_pin, centre, normal, z, sign):
    c = 1.0 if z % 2 == 0 else np.cos(np.pi / (2 * z))
    radius = float(np.hypot(*centre))
    u = centre / radius
    return {"pin_diameter": float(d_pin), "centre": [float(centre[0]), float(centre[1])], "centre_radius": radius,
            "dimension": float(2 * radius * c + sign * d_pin),
            "sensitivity": float(2 * c / abs(float(normal @ u)))}


def circular_spline(result):
    """Dimension between two pins of the circular spline (mm; the dict of
    :func:`_figures`), the pins touching the fitted flanks at CONTACT of the working
    height (tip circle to the lifted root)."""
    sp, prof = result.space, result.profile
    theta = np.arctan2(prof[:, 0], prof[:, 1])
    right, left = prof[theta > 0], prof[theta < 0][::-1]  # both from the tip circle outward
    radius = sp.r_tip + CONTACT * (sp.r_working - sp.r_tip)
    point, tangent = _at_radius(right, radius)

    def orient(point, tangent):
        normal = np.array([-tangent[1], tangent[0]])  # outward along the flank: its left is the space
        return -normal if normal[0] > 0 else normal

    normal = orient(point, tangent)
    d, centre = _pin(point, normal, left, 1e-6 * result.design.module, 4 * abs(point[0]) + result.design.module)
    out = _figures(d, centre, normal, result.design.z_circular, -1.0)
    out["standard"] = _standard(d, right, orient, left, result.design.z_circular, -1.0)
    return out


def flexspline(result):
    """Dimension over two pins of the undeformed flexspline (mm), the pins in the
    space between tooth 0 and the next one clockwise, touching the outline's working
    flanks at CONTACT of their height."""
    d = result.design
    gear = result.outline + [0.0, d.r_m]  # about the flexspline's axis, tooth 0 on +Y
    r = np.hypot(*gear.T)
    tip = int(np.argmax(r))
    right = gear[tip:]  # tooth 0's right flank, from its tip down
    a = 2 * np.pi / d.z_flex  # the next tooth clockwise: its left flank, from its tip down
    rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    left = (gear[:tip + 1] @ rot)[::-1]
    low, high = r.min(), r.max()
    base, top = WORKING
    radius = low + (base + CONTACT * (1 - base - top)) * (high - low)  # on the working flank
    point, tangent = _at_radius(right, radius)
    axis = np.array([np.sin(np.pi / d.z_flex), np.cos(np.pi / d.z_flex)])  # the space's axis

    def orient(point, tangent):
        normal = np.array([tangent[1], -tangent[0]])
        return -normal if normal @ (axis * np.hypot(*point) - point) < 0 else normal  # into the space

    normal = orient(point, tangent)
    dia, centre = _pin(point, normal, left, 1e-6 * d.module, 4 * d.module)
    out = _figures(dia, centre, normal, d.z_flex, +1.0)
    out["standard"] = _standard(dia, right, orient, left, d.z_flex, +1.0)
    return out


def figures(result):
    """Both dimensions: {"circular_spline": ..., "flexspline": ...}."""
    return {"circular_spline": circular_spline(result), "flexspline": flexspline(result)}
