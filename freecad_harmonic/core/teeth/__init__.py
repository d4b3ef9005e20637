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

from ..errors import DesignError
from . import custom, double_arc, involute, s_tooth, tri_arc
from .geometry import flex_angle, self_intersections

FORMS = {
    "double_arc": double_arc,
    "tri_arc": tri_arc,
    "involute": involute,
    "s_tooth": s_tooth,
    "custom": custom,
}

#: what a tooth form needs to know of the design (lengths in mm); tol: the chord
#: error allowed where a smooth curve is sampled (SAMPLING m)
ToothContext = namedtuple("ToothContext", "module z_flex z_circular r_f r_m e tol")

#: chord error of the sampled outlines, in multiples of m: 5e-5 m = 0.01 um at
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


def check_outline(outline, ctx, name):
    """Validate an outline (see :func:`build_outline`); raises DesignError(name)."""
    if outline.ndim != 2 or outline.shape[1] != 2:
        raise DesignError(name, "the outline must be a list of [x, y] points")
    if len(outline) < 3:
        raise DesignError(name, f"the outline has {len(outline)} points: at least 3 are needed")
    if not np.all(np.isfinite(outline)):
        raise DesignError(name, "the outline contains NaN or infinite coordinates")
    step = np.hypot(*np.diff(outline, axis=0).T)
    if np.any(step == 0):
        raise DesignError(name, "the outline repeats a point: consecutive points must differ")
    t = flex_angle(outline, ctx.r_m)
    if t[0] > t[-1]:
        outline, t = outline[::-1].copy(), t[::-1]
    span = t.max() - t.min()
    pitch = 2 * np.pi / ctx.z_flex
    if span > pitch * (1 + 1e-9):
        raise DesignError(
            name,
            f"the outline spans {np.degrees(span):.4f} deg about the flexspline centre, "
            f"wider than one pitch (360/Z_F = {np.degrees(pitch):.4f} deg)")
    crossings = self_intersections(outline)
    if crossings:
        i, j = crossings[0]
        raise DesignError(name, f"the outline intersects itself (segments {i} and {j})")
    return outline
