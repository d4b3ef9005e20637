"""Optional bodies of the drive: the flexspline and the wave generator, and the 3D
interference check between the deformed flexspline and the circular spline.

The flexspline tooth outline is fitted once with a B-spline (within 5e-4 m inside the
outline) and every tooth
is a rigid copy of it, placed by the same kinematics as the envelope
(:mod:`freecad_harmonic.core.flexspline`). Its rim runs down to ``rim`` below the
lowest point of the tooth outline, along the deformed neutral curve.
"""
import numpy as np
import FreeCAD as App
import Part

from ..core import fitting
from ..core.errors import DesignError
from ..core.teeth.geometry import vertex_normals
from ..core.flexspline import neutral_offset_curve, place_points, tooth_poses
from .shapes import bspline, ring_face

#: fit tolerance of the flexspline tooth outline, in multiples of m (0.1 um at m = 0.2)
TOOTH_FIT = 5e-4
#: common() volumes below this count as no interference (mm^3): the tooth outline's
#: B-spline may sit up to 0.1 um off, which over a contact line of the face width
#: gives at most about 1e-6 mm^3
INTERFERENCE_TOLERANCE = 1e-4


def tooth_curve(outline, trim, r_m, module):
    """FitCurve of the flexspline tooth outline (tooth frame), both root-land ends
    shortened by ``trim`` mm so that neighbouring teeth, which turn against each other
    on the deformed rim, are joined by short lines instead of overlapping.

    One-sided, like the circular spline's flanks: the curve stays within TOOTH_FIT m
    inside the true outline, so fitting never creates interference. It is fitted as a
    polar graph about the flexspline centre (0, -r_m); an outline that is none, or
    that no B-spline follows, is kept as the polyline of its points."""
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(outline, axis=0).T))])
    keep = (s > trim) & (s < s[-1] - trim)
    ends = [np.interp(v, s, outline[:, i]) for v in (trim, s[-1] - trim) for i in (0, 1)]
    pts = np.vstack([ends[:2], outline[keep], ends[2:]])
    tol = TOOTH_FIT * module
    inner = pts - 0.5 * tol * vertex_normals(pts) + [0.0, r_m]  # the normals point into the space
    try:
        curve = fitting.fit_bspline(inner, 0.5 * tol)
        curve = curve.curve
    except DesignError:
        curve = fitting.polyline(inner)
    return curve._replace(poles=curve.poles - [0.0, r_m])


def _closed_curve(points):
    spline = Part.BSplineCurve()
    spline.interpolate([App.Vector(float(x), float(y), 0) for x, y in points], PeriodicFlag=True)
    return Part.Wire(spline.toShape())


def _extrude(face, width):
    return face.extrude(App.Vector(0, 0, width))


def default_rim(design):
    """Rim thickness below the tooth roots: 0.01 m Z_F (Liu et al.'s s), mm."""
    return 0.01 * design.module * design.z_flex


def default_bearing(design):
    """Radial thickness of the wave generator's bearing: 0.05 d_F, mm."""
    return 0.05 * design.module * design.z_flex


def flexspline(design, wg, outline, curve, width, rim=0.0, progress=0.0, deformed=True):
    """Solid flexspline tooth ring on its rim."""
    rim = rim or default_rim(design)
    placed = tooth_poses(design, wg, progress, deformed)
    px, py = place_points(curve.poles, placed)
    edges = []
    for k in range(design.z_flex):
        edges.append(bspline(curve._replace(poles=np.column_stack([px[k], py[k]]))).toShape())
        nxt = (k + 1) % design.z_flex  # the end poles are the curve's end points
        edges.append(Part.LineSegment(App.Vector(px[k, -1], py[k, -1], 0),
                                      App.Vector(px[nxt, 0], py[nxt, 0], 0)).toShape())
    outer = Part.Wire(edges)
    inner = _closed_curve(neutral_offset_curve(wg, outline[:, 1].min() - rim, progress, deformed))
    return _extrude(ring_face(outer, inner), width)


def wave_generator(design, wg, outline, width, rim=0.0, bearing=0.0, progress=0.0):
    """Compound of the bearing envelope and the elliptical cam (bore 0.4 r_m)."""
    rim = rim or default_rim(design)
    bearing = bearing or default_bearing(design)
    race = outline[:, 1].min() - rim
    outer = _closed_curve(neutral_offset_curve(wg, race, progress))
    cam = _closed_curve(neutral_offset_curve(wg, race - bearing, progress))
    bore = Part.Wire(Part.makeCircle(0.4 * design.r_m))
    bearing_ring = _extrude(ring_face(outer, cam), width)
    cam_body = _extrude(ring_face(cam, bore), width)
    return Part.Compound([bearing_ring, cam_body])  # (Part.makeCompound exits FreeCAD 1.0 here)


def _section(solid):
    """The bottom face (z = 0, normal -Z) of a body extruded along +Z."""
    return [f for f in solid.Faces if abs(f.normalAt(0, 0).z + 1) < 1e-9 and abs(f.BoundBox.ZMax) < 1e-9][0]


def interference_volume(circular_spline, design, wg, outline, curve, face_width, progress=0.0):
    """Volume (mm^3) common to the circular spline and the deformed flexspline's teeth
    at wave-generator progress ``progress`` (rad): 0 when they clear.

    Both bodies are prisms along the axis over the same face width, so the common
    solid is the common of their cross-sections times the face width. Only teeth
    whose outline reaches above the circular spline's smallest radius can touch it;
    each of those, closed across its root, is intersected with the circular spline's
    cross-section (OCC's common of the two whole 800-face solids takes minutes when
    flanks touch within a micrometre, as conjugate flanks do).
    """
    section = _section(circular_spline)
    r_min = min(v.Point.Length for v in section.Vertexes)
    placed = tooth_poses(design, wg, progress, True)
    ox, oy = place_points(outline, placed)
    px, py = place_points(curve.poles, placed)
    area = 0.0
    for k in np.flatnonzero(np.hypot(ox, oy).max(axis=1) > r_min):
        edge = bspline(curve._replace(poles=np.column_stack([px[k], py[k]]))).toShape()
        a, b = edge.Vertexes[0].Point, edge.Vertexes[-1].Point
        tooth = Part.Face(Part.Wire([edge, Part.LineSegment(b, a).toShape()]))
        common = section.common(tooth)
        area += 0.0 if common.isNull() else common.Area
    return area * face_width
