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

Sensitivity (um of M per um of profile offset along the normal, both flanks): the pin
moves along its radius by delta / |n . u_C| (u_C the unit radius through C), both pins,
so dM / d delta = 2 c / |n . u_C|; a thicker flexspline tooth raises M over pins, a
wider circular-spline space (thinner teeth) raises M between pins.
"""
import numpy as np
from scipy.optimize import brentq

from .clearance import WORKING

#: where the pin touches: this share of the working flank's height above its lower end
CONTACT = 0.5


def _at_radius(poly, radius):
    """(point, unit tangent) of the polyline where its distance from the origin first
    reaches ``radius`` (the polyline runs across that radius)."""
    r = np.hypot(*poly.T)
    k = int(np.nonzero(np.diff(np.sign(r - radius)))[0][0])
    t = (radius - r[k]) / (r[k + 1] - r[k])
    point = poly[k] + t * (poly[k + 1] - poly[k])
    tangent = poly[k + 1] - poly[k]
    return point, tangent / np.hypot(*tangent)


def _pin(contact, normal, facing, low, high):
    """(d_p, centre): the pin through ``contact`` along ``normal`` that touches the
    polyline ``facing`` too, d_p searched in (low, high) mm."""
    from shapely.geometry import LineString, Point

    line = LineString(facing)

    def excess(d):
        return line.distance(Point(contact + d / 2 * normal)) - d / 2

    d = brentq(excess, low, high, xtol=1e-12)
    return d, contact + d / 2 * normal


def _figures(d_pin, centre, normal, z, sign):
    c = 1.0 if z % 2 == 0 else np.cos(np.pi / (2 * z))
    radius = float(np.hypot(*centre))
    u = centre / radius
    return {"pin_diameter": float(d_pin), "centre_radius": radius,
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
    normal = np.array([-tangent[1], tangent[0]])  # outward along the flank: its left is the space
    if normal[0] > 0:
        normal = -normal
    d, centre = _pin(point, normal, left, 1e-6 * result.design.module, 4 * abs(point[0]) + result.design.module)
    return _figures(d, centre, normal, result.design.z_circular, -1.0)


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
    normal = np.array([tangent[1], -tangent[0]])
    if normal @ (np.array([np.sin(np.pi / d.z_flex), np.cos(np.pi / d.z_flex)]) * radius - point) < 0:
        normal = -normal  # into the space, towards its axis
    dia, centre = _pin(point, normal, left, 1e-6 * d.module, 4 * d.module)
    return _figures(dia, centre, normal, d.z_flex, +1.0)


def figures(result):
    """Both dimensions: {"circular_spline": ..., "flexspline": ...}."""
    return {"circular_spline": circular_spline(result), "flexspline": flexspline(result)}
