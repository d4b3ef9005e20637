"""Interference of the real solids: the deformed (and, for a cup or hat, coned and
relieved) flexspline teeth against the circular-spline solid, with OCC's common,
tooth window by tooth window.

The circular-spline solid is a prism whose end face is cut into one sector per
tooth space (:func:`.shapes.sector_prism`): each sector is that space's material,
from the tooth-space curve out to the circle where the plain annulus round them
begins. At each level across the face
width (the engine's sections, or the whole width for a ring), every flexspline
tooth (its fitted outline closed across the root, placed by the kinematics of that
level) whose outline comes within MARGIN of the solid's bore (sampled from the
solid's own edges) is intersected with the sectors its bounding box meets (two or three): OCC's common of
two faces of a few edges each. The shared area A(z) of a level is the sum; the
volume is the integral of A(z) over the face width (trapezoid rule across the
levels; A is constant for a ring, so exact there). Measured on the default design:
the common of the whole 800-face solids takes minutes, one tooth window a few ms.
"""
from collections import namedtuple

import numpy as np
import FreeCAD as App
import Part

from ..core import coning, flexspline
from ..core.flexspline import place_points, tooth_poses
from ..core.kinematics import wave_generator
from .shapes import bspline

#: shared volumes below this are no interference (mm^3, scaled by m^3 / 0.008: the
#: tooth's B-spline sits up to 5e-4 m inside its outline, nothing real is this small)
TOLERANCE = 1e-4

Interference = namedtuple("Interference", "volume angle_deg where levels")
"""volume (mm^3) at the wave-generator angle angle_deg; where: (x, y, z) mm of the
largest shared piece in the drive's frame (None when clear); levels: [(z mm,
area mm^2)]."""


def tolerance(design):
    """The interference tolerance for this module (mm^3)."""
    return TOLERANCE * (design.module / 0.2) ** 3


#: teeth whose outline stays this far (multiples of m) radially inside the circular
#: spline's bore everywhere are skipped before any common (0.4 µm at m = 0.2: a
#: hundred times the bore's sampling error, see :func:`windows`)
MARGIN = 2e-3

Windows = namedtuple("Windows", "angles faces z0 theta r")
"""The end-face sectors sorted by polar angle, their z, and the bore as a polar
graph (theta, r) sampled from the solid's own edges."""


def windows(circular_spline, spacing):
    """The circular spline's end-face sectors at its lowest z (one per tooth space),
    sorted by the engine's polar angle (clockwise from +Y), and its bore sampled
    every ``spacing`` mm along the solid's own tooth-space edges as a periodic polar
    graph (at 0.005 m the chord sag on the smallest radius of curvature of a
    built-in tooth space, about 0.3 m, is 1e-5 m)."""
    bb = circular_spline.BoundBox
    z0 = bb.ZMin
    faces = [f for f in circular_spline.Faces if isinstance(f.Surface, Part.Plane) and len(f.Wires) == 1
             and abs(f.BoundBox.ZMax - z0) < 1e-9 and abs(f.BoundBox.ZMin - z0) < 1e-9]  # not the plain annulus
    angles = np.array([np.arctan2(f.BoundBox.Center.x, f.BoundBox.Center.y) for f in faces])
    order = np.argsort(angles)
    faces = [faces[i] for i in order]
    outer = max(v.Point.Length for v in faces[0].Vertexes)

    def bore_edges(face):
        return [e for e in face.Edges if "Line" not in type(e.Curve).__name__
                and e.Vertexes[0].Point.Length < outer - 1e-6]

    # the sectors are turned copies of one another (checked at their vertices): the
    # first is sampled densely, the others are its samples turned; a sector that is no
    # copy is sampled itself
    first = bore_edges(faces[0])
    base = np.array([[p.x, p.y] for e in first for p in e.discretize(Number=max(64, int(e.Length / spacing)))])
    ends = np.array([[v.Point.x, v.Point.y] for e in first for v in e.Vertexes])
    a0 = angles[order][0]
    pts = []
    n = len(faces)
    for f, a in zip(faces, angles[order]):
        step = 2 * np.pi * round((a - a0) * n / (2 * np.pi)) / n  # a whole number of pitches
        c, s_ = np.cos(step), np.sin(step)
        turn = np.array([[c, -s_], [s_, c]])  # clockwise from +Y by a - a0
        edges = bore_edges(f)
        mine = np.array([[v.Point.x, v.Point.y] for e in edges for v in e.Vertexes])
        if mine.shape == ends.shape and np.abs(np.sort(mine, axis=0) - np.sort(ends @ turn, axis=0)).max() < 1e-9:
            pts.append(base @ turn)
        else:
            pts.append(np.array([[p.x, p.y] for e in edges
                                 for p in e.discretize(Number=max(64, int(e.Length / spacing)))]))
    xy = np.vstack(pts)
    theta = np.arctan2(xy[:, 0], xy[:, 1])
    keep = np.argsort(theta)
    return Windows(angles[order], faces, z0, theta[keep], np.hypot(xy[:, 0], xy[:, 1])[keep])


def _teeth(design, omega, outline, curve, progress):
    """Tooth poses, placed outlines and placed B-spline poles (arrays (Z_F, n))."""
    d = coning.section_design(design, omega) if omega != design.omega_star else design
    wg = wave_generator(d)
    placed = tooth_poses(d, wg, progress, True)
    ox, oy = place_points(outline, placed)
    px, py = place_points(curve.poles, placed)
    return placed, ox, oy, px, py


def level_area(design, circular_spline, win, omega, outline, curve, progress):
    """(shared area mm^2, centre of the largest shared piece or None) at one level."""
    angles, faces, z0 = win.angles, win.faces, win.z0
    placed, ox, oy, px, py = _teeth(design, omega, outline, curve, progress)
    bore = np.interp(np.arctan2(ox, oy), win.theta, win.r, period=2 * np.pi)
    near = (bore - np.hypot(ox, oy)).min(axis=1) < MARGIN * design.module
    area, best = 0.0, (0.0, None)
    lift = App.Vector(0, 0, z0)
    for k in np.flatnonzero(near):
        edge = bspline(curve._replace(poles=np.column_stack([px[k], py[k]]))).toShape()
        a, b = edge.Vertexes[0].Point, edge.Vertexes[-1].Point
        tooth = Part.Face(Part.Wire([edge, Part.LineSegment(b, a).toShape()]))
        tooth.translate(lift)
        theta = np.arctan2(np.sin(placed.theta[k]), np.cos(placed.theta[k]))
        j = int(np.searchsorted(angles, theta))
        box = tooth.BoundBox
        for i in {(j - 1) % len(faces), j % len(faces), (j + 1) % len(faces)}:
            if not box.intersect(faces[i].BoundBox):
                continue
            common = faces[i].common(tooth)
            if common.isNull() or not common.Faces:
                continue
            piece = common.Area
            area += piece
            if piece > best[0]:
                best = (piece, common.BoundBox.Center)
    return area, best[1]


def check(circular_spline, design, result, rows, tooth_curve, angle_deg, win=None):
    """Interference of the flexspline teeth with the circular-spline solid (in its
    own frame, axis Z, teeth over its z range) with the wave generator's major axis at
    ``angle_deg``. ``rows``: the engine's sections (figures["sections"]) or None;
    ``tooth_curve(outline)`` the fitted tooth B-spline (cached by the caller);
    ``win``: :func:`windows` of the solid, when the caller checks several angles."""
    progress = flexspline.progress(design, angle_deg)
    win = win or windows(circular_spline, 0.005 * design.module)
    width = circular_spline.BoundBox.ZLength
    rear = design.length - design.face_width  # z of the levels from the ring's rear end
    levels = [(zeta - rear, omega, outline)
              for zeta, omega, outline in flexspline.tooth_ring_levels(design, result, rows)]
    if not rows and design.body_type not in coning.CONED:
        levels = levels[:1]  # a ring: the same section all along its width
    out, best = [], (0.0, None, 0.0)
    for z, omega, outline in levels:
        curve = tooth_curve(outline)
        area, where = level_area(design, circular_spline, win, omega, outline, curve, progress)
        out.append((z, area))
        if where is not None and area > best[0]:
            best = (area, where, z)
    if len(out) == 1:
        volume = out[0][1] * width
    else:
        z, a = np.array(out).T
        volume = float(np.sum((a[1:] + a[:-1]) / 2 * np.diff(z)))
    where = None
    if best[1] is not None:
        where = (best[1].x, best[1].y, win.z0 + best[2] if len(out) > 1 else win.z0 + width / 2)
    return Interference(float(volume), float(angle_deg), where, out)
