"""Flexspline tooth forms.

Every form builds the **whole outline that can touch** the circular spline, in the
neutral-layer tooth frame (see :mod:`.geometry`): from the middle of the left root
land, over the left flank, tip and right flank, to the middle of the right root
land, so that the outline spans one flexspline pitch (2 pi / Z_F about the
flexspline centre). The tooth material lies to the right of the direction of
travel; the space to the left.

``FORMS`` maps the JSON name of a form to its module; each module has ``PARAMS``
(the form's own keys, :class:`~freecad_harmonic.core.params.Param`) and
``build(ctx, params) -> (n, 2) array``.
"""
from collections import namedtuple

import numpy as np

from ..errors import DesignError, DesignWarning
from . import custom, double_arc, involute, s_tooth, tri_arc
from .geometry import flex_angle

FORMS = {
    "double_arc": double_arc,
    "tri_arc": tri_arc,
    "involute": involute,
    "s_tooth": s_tooth,
    "custom": custom,
}
#: the tooth form of a design that names none
DEFAULT_FORM = "double_arc"

#: what a tooth form needs to know of the design (lengths in mm); tol: the chord
#: error allowed where a smooth curve is sampled (SAMPLING m)
ToothContext = namedtuple("ToothContext", "module z_flex z_circular r_f r_m e tol")

#: chord error of the sampled outlines, in multiples of m: 5e-5 m = 0.01 µm at
#: m = 0.2, far below the fit tolerance (m / 400), so the polyline is the curve
SAMPLING = 5e-5


def build_outline(ctx, form, params):
    """Build the outline of ``form`` and check it: finite, at least 3 points, not
    self-intersecting, no wider than one flexspline pitch; returned left to right."""
    try:
        outline = np.asarray(FORMS[form].build(ctx, params), dtype=float)
    except ValueError as exc:
        if isinstance(exc, DesignError):
            raise
        raise DesignError("tooth", f"{form}: {exc}") from None
    return check_outline(outline, ctx, "tooth")


class OutlineWarning(DesignWarning):
    """An outline was changed to make it usable (trimmed root lands, merged points)."""


def check_outline(outline, ctx, name):
    """Validate an outline (see :func:`build_outline`); raises DesignError(name).

    Consecutive points closer than 1e-9 m are merged (CAD exports repeat the point
    where two curves meet); root lands that reach past half a pitch about the
    flexspline centre are trimmed at +-pi/Z_F (an OutlineWarning says so); the
    outline must then be a simple curve: shapely's ``is_simple`` catches crossings,
    a vertex touching another segment and collinear overlaps (GEOS, O(n log n)).
    """
    if outline.ndim != 2 or outline.shape[1] != 2:
        raise DesignError(name, "the outline must be a list of [x, y] points")
    if not np.all(np.isfinite(outline)):
        raise DesignError(name, "the outline contains NaN or infinite coordinates")
    if np.abs(outline).max() > 10 * ctx.r_f:
        raise DesignError(name, f"a coordinate of {np.abs(outline).max():.4g} mm lies far outside the tooth "
                          f"(the tooth frame's origin is on the neutral layer; r_F = {ctx.r_f:g} mm)")
    step = np.hypot(*np.diff(outline, axis=0).T)
    outline = outline[np.concatenate([[True], step > 1e-9 * ctx.module])]
    if len(outline) < 3:
        raise DesignError(name, f"the outline has {len(outline)} distinct points: at least 3 are needed")
    t = flex_angle(outline, ctx.r_m)
    if t[0] > t[-1]:
        outline, t = outline[::-1].copy(), t[::-1]
    half = np.pi / ctx.z_flex
    if t.min() < -half * (1 + 1e-9) or t.max() > half * (1 + 1e-9):
        outline = _trim_to_pitch(outline, ctx, half, name)
    _check_simple(outline, name)
    _check_tooth_shape(outline, ctx, name)
    return outline


#: what makes an outline a tooth (multiples of m): it rises at least RISE above both of
#: its ends, it is at most TALLEST tall, and it reaches within REACH of the pitch circle
RISE = 0.1
TALLEST = 6.0
REACH = 1.5


def _check_tooth_shape(outline, ctx, name):
    """Refuse an outline that is not a tooth (see RISE, TALLEST, REACH); the outline is
    in the pitch frame (origin on the pitch circle r_F)."""
    m = ctx.module
    radius = np.hypot(outline[:, 0], outline[:, 1] + ctx.r_m)
    rise = radius.max() - max(radius[0], radius[-1])
    if rise < RISE * m:
        raise DesignError(name, f"not a tooth: the outline rises {rise * 1e3:.3g} µm above its ends (its points lie "
                          f"on or near one line or curve away from the flexspline centre); a tooth rises by about "
                          f"2 m = {2 * m:g} mm between its root lands")
    height = radius.max() - radius.min()
    if height > TALLEST * m:
        raise DesignError(name, f"the tooth is {height:.4g} mm tall: allowed at most {TALLEST:g} m = {TALLEST * m:g} mm "
                          f"(module {m:g} mm; a strain wave gear's tooth is about 2 m tall)")
    r_f = ctx.r_m  # the pitch frame: the outline's centre distance is the pitch radius
    if radius.max() < r_f - REACH * m or radius.min() > r_f + REACH * m:
        where = "below" if radius.max() < r_f else "above"
        gap = (r_f - radius.max()) if where == "below" else (radius.min() - r_f)
        raise DesignError(name, f"the tooth lies wholly {gap:.4g} mm {where} the pitch circle: its points are in the "
                          f"pitch frame (origin on the pitch circle r_F = {r_f:g} mm, +y along the tooth axis), "
                          f"and the tooth must reach within {REACH:g} m of it")


def _trim_to_pitch(outline, ctx, half, name):
    """Cut the ends of the outline at +-half (rad) about the flexspline centre; what is
    cut must be root land (the lowest quarter of the tooth's height) and the part
    between must lie inside that wedge (it is the tooth)."""
    import warnings

    t = flex_angle(outline, ctx.r_m)
    inside = np.abs(t) <= half
    idx = np.flatnonzero(inside)
    radius = np.hypot(outline[:, 0], outline[:, 1] + ctx.r_m)
    low = radius.min() + 0.25 * (radius.max() - radius.min())  # root lands lie in the lowest quarter
    if not idx.size or not inside[idx[0]:idx[-1] + 1].all() or np.any(radius[~inside] > low):
        raise DesignError(name, f"the outline spans {np.degrees(t.max() - t.min()):.4f} deg about the flexspline "
                          f"centre and leaves the pitch (360/Z_F = {np.degrees(2 * half):.4f} deg) between its "
                          "ends: the tooth is wider than one pitch")
    centre = np.array([0.0, -ctx.r_m])

    def cut(a, b, limit):
        """Where segment a-b crosses the ray at clockwise angle ``limit``."""
        u = np.array([np.sin(limit), np.cos(limit)])
        d = b - a
        den = u[0] * d[1] - u[1] * d[0]
        s = ((a - centre)[0] * u[1] - (a - centre)[1] * u[0]) / den
        return a + s * d

    pts = list(outline[idx[0]:idx[-1] + 1])
    if idx[0] > 0:
        a, b = outline[idx[0] - 1], outline[idx[0]]
        pts.insert(0, cut(a, b, np.sign(t[idx[0] - 1]) * half))
    if idx[-1] < len(outline) - 1:
        a, b = outline[idx[-1]], outline[idx[-1] + 1]
        pts.append(cut(a, b, np.sign(t[idx[-1] + 1]) * half))
    warnings.warn(f"{name}: the root lands reach past half a pitch about the flexspline centre: trimmed at "
                  f"+-180/Z_F = +-{np.degrees(half):.4f} deg", OutlineWarning, stacklevel=4)
    out = np.array(pts)
    step = np.hypot(*np.diff(out, axis=0).T)
    return out[np.concatenate([[True], step > 0])]


def _check_simple(outline, name):
    from shapely.geometry import LineString

    if not LineString(outline).is_simple:
        raise DesignError(name, "the outline crosses, touches or runs back over itself: it must be one simple "
                          "curve from one root land to the other")
