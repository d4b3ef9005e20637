"""The whole flexspline and wave generator at one instant (pure geometry, no CAD).

At the instant described by the wave-generator progress s (rad), tooth k has the
undeformed angle phi_k = 2 pi k / Z_F - s from the major axis. Its pose comes from
the same kinematics as the envelope: with phi_k = phi' + j pi, phi' in [-pi/2, pi/2)
(two waves), its polar angle in the circular-spline frame is
    theta_k = phi1(phi') + j pi + (Z_F / Z_R) s,
its radius rho(phi') and its axis theta_k + mu(phi'). At s = 0 the major axis faces
circular-spline tooth space 0; the major axis itself sits at (Z_F / Z_R) s.
Undeformed, tooth k is at angle 2 pi k / Z_F on the circle r_m.

The wave generator's angle (deg, clockwise from +Y, as the feature's
WaveGeneratorAngle) gives the progress s = angle Z_R / Z_F (:func:`progress`): its major
axis at (Z_F / Z_R) s is then at that angle. With the circular spline fixed, the
flexspline has then turned by angle (Z_R - Z_F) / Z_F (:func:`output_turn`, right hand
about +Z): tooth 0 sits at -s (Z_R - Z_F) / Z_R clockwise.
"""
import math
from collections import namedtuple

import numpy as np

from . import coning

Placed = namedtuple("Placed", "rho theta psi")


def progress(design, angle_deg):
    """Wave-generator progress s (rad) with the major axis at ``angle_deg`` (deg,
    clockwise from +Y): s = angle Z_R / Z_F (the axis sits at (Z_F / Z_R) s)."""
    return math.radians(angle_deg) * design.z_circular / design.z_flex


def output_turn(design, angle_deg):
    """Right-hand turn (deg) of the flexspline about +Z, circular spline fixed, with
    the major axis at ``angle_deg`` (deg, clockwise from +Y, a right-hand turn of
    -angle): angle (Z_R - Z_F) / Z_F, i.e. -(right-hand input) (Z_R - Z_F) / Z_F."""
    return angle_deg * (design.z_circular - design.z_flex) / design.z_flex


def tooth_ring_levels(design, result, rows=None):
    """(zeta mm from the diaphragm, omega*, tooth outline) of the tooth ring's levels,
    rear to open end: the engine's sections (``rows``: figures["sections"]) with their
    own outlines (profile shift, thickness change: coning.section_outline) when it
    computed them, else the ring's two ends (zeta = L - b and L) on the coning law
    omega*(zeta) (a ring: both omega*, the same outline)."""
    if rows:
        return [(r["z"], r["omega_star"], coning.section_outline(result.outline, r)) for r in rows]
    z = np.array([design.length - design.face_width, design.length])
    return [(float(zi), float(w), result.outline) for zi, w in zip(z, coning.omega_at(design, z))]


def tooth_poses(design, wg, progress=0.0, deformed=True, shift=0.0):
    """Poses (arrays of length Z_F) of every flexspline tooth; with ``shift`` (rad)
    the poses of frames that far past each tooth on the neutral layer (shift = pi / Z_F:
    half-way to the next tooth)."""
    k = np.arange(design.z_flex)
    if not deformed:
        theta = 2 * np.pi * k / design.z_flex + shift
        return Placed(np.full(len(k), design.r_m), theta, theta)
    phi = 2 * np.pi * k / design.z_flex + shift - progress
    j = np.floor((phi + np.pi / 2) / np.pi)
    local = phi - j * np.pi
    pose = wg.pose(local)
    mu = pose.psi - pose.gamma
    theta = pose.phi1 + j * np.pi + wg.z_ratio * progress
    return Placed(pose.rho, theta, theta + mu)


def place_points(points, placed):
    """Points (n, 2) of the tooth frame under each pose: arrays X, Y (Z_F, n)."""
    c, s = np.cos(placed.psi)[:, None], np.sin(placed.psi)[:, None]
    x, y = points[None, :, 0], points[None, :, 1]
    return (x * c + y * s + (placed.rho * np.sin(placed.theta))[:, None],
            -x * s + y * c + (placed.rho * np.cos(placed.theta))[:, None])


def neutral_offset_curve(wg, offset, progress=0.0, deformed=True, samples=720):
    """Closed curve (samples, 2) at signed distance ``offset`` from the neutral curve
    (negative: inside), in the circular-spline frame, for the rim and the wave generator."""
    phi = np.linspace(-np.pi / 2, np.pi / 2, samples // 2, endpoint=False)
    if not deformed:
        t = np.linspace(0, 2 * np.pi, samples, endpoint=False)
        r = wg.r_m + offset
        return np.column_stack([r * np.sin(t), r * np.cos(t)])
    pose = wg.pose(phi)
    normal = pose.phi1 + (pose.psi - pose.gamma)
    x = pose.rho * np.sin(pose.phi1) + offset * np.sin(normal)
    y = pose.rho * np.cos(pose.phi1) + offset * np.cos(normal)
    half = np.column_stack([x, y])
    both = np.vstack([half, -half])  # the second wave: point symmetry of the two-wave curve
    axis = wg.z_ratio * progress
    c, s = np.cos(axis), np.sin(axis)
    return np.column_stack([both[:, 0] * c + both[:, 1] * s, -both[:, 0] * s + both[:, 1] * c])
