"""Ishikawa's S-tooth (US 4,823,638) for a two-wave drive, Z_R - Z_F = 2 (n = 1).

In the rack limit the wave generator moves a flexspline tooth point along
    P(eta) = (m n eta / 2 - w_s sin(eta) / 2,  w_s cos eta),   eta = 2 phi,
with w_s = kappa m n the deflection the form is designed for. Ishikawa's flexspline
addendum is the locus scaled by 1/2 about P(0):
    F(eta) = (P(0) - P(eta)) / 2,  eta in [0, pi],
which, swept along P, touches the circular-spline addendum
    Q(eta) = ((m n / 4)(eta - sin eta), (m n / 2)(1 + cos eta))   (kappa = 1).
Centred on the tooth axis the addendum runs from the pitch point (pi m n / 4, 0) to
the tip (0, w_s); the dedendum is its point reflection through the pitch point, down
to (pi m n / 2, -w_s) with a horizontal tangent, so the whole flank is one smooth S
and neighbouring teeth meet at the half pitch. The rack shape (x along the pitch
line, y above it) is wrapped onto the flexspline: radius r_F + y, angle x / r_F.
"""
import numpy as np

from ..errors import DesignError
from ..params import Param
from .geometry import flex_polar, join, mirror_half, sample_curve

PARAMS = [
    Param("kappa", 1.0, "1", "deflection coefficient the form is designed for (w_s = kappa m n)",
          low=0.5, high=1.0),
]


def rack_addendum(eta, m, n, w_s):
    """Right-flank addendum in the rack frame centred on the tooth axis, eta in [0, pi]."""
    eta = np.asarray(eta, float)
    x = np.pi * m * n / 4 - (m * n / 4) * eta + (w_s / 4) * np.sin(eta)
    y = (w_s / 2) * (1 - np.cos(eta))
    return np.column_stack([x, y])


def build(ctx, p):
    n2 = ctx.z_circular - ctx.z_flex
    if n2 != 2:
        raise DesignError("z_circular", f"the S-tooth is defined here for z_circular - z_flex = 2 (got {n2})")
    m, n = ctx.module, 1
    w_s = p["kappa"] * m * n
    pitch_pt = np.array([np.pi * m * n / 4, 0.0])

    def wrap(q):
        return flex_polar(ctx.r_f + q[:, 1], q[:, 0] / ctx.r_f, ctx.r_m)

    addendum = sample_curve(lambda eta: wrap(rack_addendum(eta, m, n, w_s)), np.pi, 0.0, ctx.tol)
    dedendum = sample_curve(lambda eta: wrap(2 * pitch_pt - rack_addendum(eta, m, n, w_s)), 0.0, np.pi, ctx.tol)
    return mirror_half(join(addendum, dedendum))
