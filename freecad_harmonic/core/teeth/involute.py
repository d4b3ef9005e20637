"""Involute flexspline tooth (standard basic rack, no profile shift).

Radii about the flexspline centre: pitch r_F = m Z_F / 2, base r_b = r_F cos(alpha),
tip r_a = r_F + h_a m, root r_f = r_F - h_f m (the pitch circle sits at height e above
the neutral layer). Half tooth angle at radius R >= r_b:
    theta(R) = pi / (2 Z_F) + inv(alpha) - inv(alpha_R),  alpha_R = acos(r_b / R),
    inv(x) = tan x - x.
Below the base circle the flank runs radially to the root circle; a root fillet of
radius rho_f m joins flank and root land; a tip fillet rounds the tip corner.
"""
import numpy as np

from ..errors import DesignError
from ..params import Param
from .geometry import flex_arc, flex_polar, join, mirror_half, round_corner, sample_curve

PARAMS = [
    Param("pressure_angle", 20.0, "deg", "pressure angle alpha at the pitch circle", low=5, high=45),
    Param("addendum", 1.0, "m", "addendum coefficient h_a (tip radius r_F + h_a m)", low=0.1, high=2.0),
    Param("dedendum", 1.25, "m", "dedendum coefficient h_f (root radius r_F - h_f m)", low=0.1, high=3.0),
    Param("root_fillet", 0.2, "m", "root fillet radius coefficient rho_f", low=0.0, high=1.0),
    Param("tip_fillet", 0.1, "m", "tip rounding radius coefficient", low=0.0, high=1.0),
]


def _inv(x):
    return np.tan(x) - x


def build(ctx, p):
    m, z = ctx.module, ctx.z_flex
    alpha = np.radians(p["pressure_angle"])
    r_pitch = ctx.r_f  # = r_m + e
    r_b = r_pitch * np.cos(alpha)
    r_a = r_pitch + p["addendum"] * m
    r_root = r_pitch - p["dedendum"] * m
    half = np.pi / z

    def theta(radius):
        return np.pi / (2 * z) + _inv(alpha) - _inv(np.arccos(np.minimum(1.0, r_b / radius)))

    if theta(r_a) <= 0:
        raise DesignError("tooth.addendum", "too large: the involute tooth is pointed below the tip circle "
                         f"(allowed: tip radius below {r_a:.4f} mm)")
    tol = ctx.tol
    tip = flex_arc(r_a, 0.0, theta(r_a), ctx.r_m, tol)
    r_low = max(r_b, r_root)
    flank = sample_curve(lambda rr: flex_polar(rr, theta(rr), ctx.r_m), r_a, r_low, tol)
    tip, flank = round_corner(tip, flank, p["tip_fillet"], m, -1, "tooth.tip_fillet", "on the tip land", tol)
    if r_b > r_root:
        flank = join(flank, flex_polar(np.array([r_b, r_root]), np.full(2, theta(r_b)), ctx.r_m))
    t_end = theta(r_low)
    if t_end >= half:
        raise DesignError("tooth.dedendum", "too deep: the flanks of neighbouring teeth meet above the root circle")
    root = flex_arc(r_root, t_end, half, ctx.r_m, tol)
    flank, root = round_corner(flank, root, p["root_fillet"], m, +1, "tooth.root_fillet",
                               "between flank and root land", tol)
    right = join(tip, flank, root)
    return mirror_half(right)
