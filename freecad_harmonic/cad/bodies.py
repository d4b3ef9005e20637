"""Optional bodies of the drive: the ring flexspline and the wave generator (the cup
and hat are in :mod:`.flexbody`, the interference check in :mod:`.interference`).

The flexspline tooth outline is fitted once with a B-spline (within 5e-4 m inside the
outline) and every tooth
is a rigid copy of it, placed by the same kinematics as the envelope
(:mod:`freecad_harmonic.core.flexspline`). Its rim, the design's s
(``design.rim``, :mod:`freecad_harmonic.core.neutral`), runs down from the lowest
point of the tooth outline to the bore at ``design.bore_offset`` from the neutral
layer, along the deformed neutral curve: the neutral layer the kinematics uses is the
middle of this rim.
"""

import math

import numpy as np
import FreeCAD as App
import Part

from ..core import fitting
from ..core.errors import DesignError
from ..core.teeth.geometry import vertex_normals
from ..core.flexspline import neutral_offset_curve, place_points, tooth_poses
from ..core.kinematics import ROLLING, rolling_elements
from . import shapes
from .shapes import bspline

#: fit tolerance of the flexspline tooth outline, in multiples of m (0.1 µm at m = 0.2)
TOOTH_FIT = 5e-4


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


def _points_curve(points, periodic=False):
    """Part.BSplineCurve interpolating the points (n, 2) in order: open, or closed
    (periodic) through the last point back to the first."""
    spline = Part.BSplineCurve()
    spline.interpolate([App.Vector(float(x), float(y), 0) for x, y in points], PeriodicFlag=periodic)
    return spline


#: bore of the wave generator's cam, in multiples of r_m
CAM_BORE = 0.4


def bearing_thickness(design):
    """The bearing's radial thickness t_b (mm, design.bearing); DesignError
    ("bearing_thickness") unless t_b <= half the radial room between the cam's bore
    (CAM_BORE r_m) and the flexspline's bore at the minor axis, so that the cam keeps
    at least as much as the bearing takes."""
    room = design.b + design.bore_offset - CAM_BORE * design.r_m
    t_b = design.bearing
    if not t_b <= room / 2:
        raise DesignError("bearing_thickness", f"{t_b:g} mm: allowed above 0 up to {room / 2:.4g} mm (half the "
                          "room between the cam's bore and the flexspline's bore at the minor axis; 0: 0.05 d_F)")
    return t_b


#: rim points per tooth pitch of the interpolated inner curve
RIM_POINTS = 4


def tooth_curves(design, wg, curve, progress=0.0, deformed=True):
    """Per flexspline tooth k one exact B-spline: the fitted outline ``curve`` placed by
    the envelope's kinematics, with the halves of the straight root lines to its
    neighbours (the middles of those lines bound the sectors)."""
    z = design.z_flex
    px, py = place_points(curve.poles, tooth_poses(design, wg, progress, deformed))
    teeth = [bspline(curve._replace(poles=np.column_stack([px[k], py[k]]))) for k in range(z)]
    mids = [(teeth[k].EndPoint + teeth[(k + 1) % z].StartPoint) * 0.5 for k in range(z)]
    return [shapes.joined([Part.LineSegment(mids[k - 1], teeth[k].StartPoint), teeth[k],
                           Part.LineSegment(teeth[k].EndPoint, mids[k])]) for k in range(z)]


def rim_curves(design, wg, offset, progress=0.0, deformed=True):
    """Per tooth k the curve at ``offset`` mm from the neutral layer (negative
    inside) from half a pitch before the tooth to half a pitch after, interpolated
    through RIM_POINTS + 1 points on the tooth frames there."""
    z = design.z_flex
    rim_x, rim_y = [], []
    for f in np.linspace(-0.5, 0.5, RIM_POINTS + 1):
        x, y = place_points(np.array([[0.0, offset]]), tooth_poses(design, wg, progress, deformed,
                                                                    2 * np.pi * f / z))
        rim_x.append(x[:, 0])
        rim_y.append(y[:, 0])
    rim_x, rim_y = np.array(rim_x).T, np.array(rim_y).T  # (Z_F, RIM_POINTS + 1)
    return [_points_curve(np.column_stack([rim_x[k], rim_y[k]])) for k in range(z)]


def flexspline_sectors(design, wg, curve, progress=0.0, deformed=True):
    """Cross-section of the flexspline tooth ring as sectors for shapes.sector_prism,
    one tooth each (shapes.SECTOR): the tooth's curve (:func:`tooth_curves`) over the
    bore curve at design.bore_offset, which follows the deformed neutral layer
    (:func:`rim_curves`)."""
    teeth = tooth_curves(design, wg, curve, progress, deformed)
    rims = rim_curves(design, wg, design.bore_offset, progress, deformed)
    return [([t], [r]) for t, r in zip(teeth, rims)]


def flexspline(design, wg, curve, width, progress=0.0, deformed=True):
    """Solid flexspline tooth ring on its rim (one solid, one face per tooth)."""
    return shapes.sector_prism(flexspline_sectors(design, wg, curve, progress, deformed), width)


def _ring(outer, inner, width):
    """Prism of height ``width`` between two closed edges (one face inside, one outside,
    one seam each, as a turned part has)."""
    face = Part.makeFace([Part.Wire(outer), Part.Wire(inner)], "Part::FaceMakerBullseye")
    return face.extrude(App.Vector(0, 0, width))


def wave_generator_parts(design, count):
    """Names of the ``count`` solids of :func:`wave_generator`, in its order: the cam and
    its bearing, or roller_1 ... / disc_1 ..."""
    if design.wave_generator in ROLLING:
        kind = "disc" if design.wave_generator == "disc" else "roller"
        return [f"{kind}_{k + 1}" for k in range(count)]
    return ["cam", "bearing"][:count] + [f"part_{k + 1}" for k in range(2, count)]


def wave_generator(design, wg, width, progress=0.0):
    """The wave generator as solids in a compound. A cam (every wave generator but
    rollers and discs): the cam (bore CAM_BORE r_m) out to the bearing's inner race,
    and the flexible bearing of radial thickness design.bearing pressed on it, out to
    the flexspline's bore (design.bore_offset); both follow the deformed bore's
    normals, so the bearing is a band of even thickness. Rollers: cylinders over the
    face width; discs: two, each over half of it (they sit on two eccentrics side by
    side); both touch the bore (core.kinematics.rolling_elements)."""
    if design.wave_generator in ROLLING:
        turn = wg.z_ratio * progress
        c, s = math.cos(turn), math.sin(turn)
        parts = []
        circles = rolling_elements(design, wg)
        for k, (x, y, r) in enumerate(circles):
            z, h = (0.0, width) if design.wave_generator != "disc" else (k * width / 2, width / 2)
            centre = App.Vector(x * c + y * s, -x * s + y * c, z)
            parts.append(Part.makeCylinder(r, h, centre, App.Vector(0, 0, 1)))
        return Part.Compound(parts)
    t_b = bearing_thickness(design)
    outer = neutral_offset_curve(wg, design.bore_offset, progress, samples=240)
    inner = neutral_offset_curve(wg, design.bore_offset - t_b, progress, samples=240)
    outer, inner = (_points_curve(c, periodic=True).toShape() for c in (outer, inner))
    bore = Part.Circle(App.Vector(), App.Vector(0, 0, 1), CAM_BORE * design.r_m).toShape()
    return Part.Compound([_ring(inner, bore, width), _ring(outer, inner, width)])
