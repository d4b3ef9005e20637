"""Tri-arc flexspline tooth: three tangent-continuous circular arcs per flank.

The double-circular-arc tooth (:mod:`.double_arc`, Liu et al., Machines 2025, 13, 535)
joins its convex addendum arc (radius r1, centre O1) and concave dedendum arc (r2,
O2) by their common tangent. Replacing that straight piece by a third, convex arc of
radius r3 gives the tri-arc (three-circular-arc) tooth named beside the double arc
in the envelope-simulation literature; r3 -> infinity gives the double arc back.

The middle arc's circle holds the convex arc's circle inside it (internally tangent)
and touches the concave arc's circle from outside: its centre O3 is inside the tooth with
    |O3 - O1| = r3 - r1   (arc 1 lies inside circle 3, internally tangent),
    |O3 - O2| = r3 + r2   (externally tangent),
the intersection of two circles, taken on the side where the common tangent's
normal points (the branch that tends to the double arc). The tangent points are
    T1 = O3 + r3 (O1 - O3) / |O1 - O3|,   T2 = O3 + r3 (O2 - O3) / |O2 - O3|.
Such an O3 exists when 2 r3 >= |O1 O2| + r1 - r2.

Defaults: arcs 1 and 2, addendum, dedendum and fillets are the double arc's (Liu's
published values over m); r3 = 2 m is this project's choice: the middle arc then
runs from 0.24 m above to 0.10 m below the pitch line (chord 0.35 m, rise 0.008 m),
where the double arc's straight piece spans 0.08 m above to 0.18 m below it.
"""
import numpy as np

from ..errors import DesignError
from ..params import Param
from .double_arc import PARAMS as DOUBLE_ARC_PARAMS
from .double_arc import _circle_circle, build_arcs
from .geometry import arc

PARAMS = DOUBLE_ARC_PARAMS + [
    Param("r3", 2.0, "m", "middle (transition) arc radius / m, convex; large values approach the double arc",
          low=0.5, high=1000.0),
]


def middle_arc(r3, tol):
    """The tri-arc's middle piece for :func:`.double_arc.build_arcs`."""
    def make(o1, r1, o2, r2, t1, t2):
        d = np.hypot(*(o2 - o1))
        if 2 * r3 < d + r1 - r2:
            raise DesignError("tooth.r3", f"{r3:.5g} mm is too small: the middle arc cannot touch both arcs "
                              f"(allowed r3 >= (|O1 O2| + r1 - r2) / 2 = {(d + r1 - r2) / 2:.5g} mm)")
        hits = _circle_circle(o1, r3 - r1, o2, r3 + r2)
        if hits is None:
            raise DesignError("tooth.r3", f"{r3:.5g} mm: no middle arc touches both arcs")
        normal = (t1 - o1) / r1  # the common tangent's normal at T1: O3 tends to O1 - (r3 - r1) n
        o3 = min(hits, key=lambda c: np.hypot(*(c - (o1 - (r3 - r1) * normal))))
        a1 = (o1 - o3) / np.hypot(*(o1 - o3))
        a2 = (o2 - o3) / np.hypot(*(o2 - o3))
        p1, p2 = o3 + r3 * a1, o3 + r3 * a2
        ang1, ang2 = np.arctan2(a1[1], a1[0]), np.arctan2(a2[1], a2[0])
        sweep = (ang2 - ang1 + np.pi) % (2 * np.pi) - np.pi
        return arc(o3, r3, ang1, ang1 + sweep, tol), p1, p2
    return make


def build(ctx, p):
    return build_arcs(ctx, p, middle_arc(p["r3"] * ctx.module, ctx.tol))
