"""The check that vouches for a tooth space before anything is written.

The final curves (tip arcs and fitted flank curves, sampled at 64 points per knot
span, see :mod:`.profile`) are compared with the **exact** envelope, the largest
radius the flexspline tooth reaches at any wave-generator angle (continuous phi,
:func:`.envelope.refine`), on every ray of the envelope and at every junction of two
pieces. Half of those rays were never seen by the fit (it takes every other ray),
so the check measures the curves between the points that built them.

- clearance(theta) = (r_CS(theta) - r_env(theta)) r_CS / sqrt(r_CS^2 + r_CS'^2): the
  radial gap turned into a normal distance by the profile's slope r_CS' = dr/dtheta;
  negative = interference. Its minimum is the design's true minimum clearance.
- band: on the working flanks, the same normal distance between the curves and their
  target (the envelope offset by the backlash and half the fit tolerance); the bound
  is fit_tolerance / 2. In the lifted band at the root (above r_working, no contact)
  the curves only have to stay between the envelope (the clearance above) and the
  lifted target + fit_tolerance / 2.

A result passes when the clearance is at least -PENETRATION m and the band
deviation at most fit_tolerance / 2 + PENETRATION m (2.5e-4 m: 0.05 µm at m = 0.2).
"""
from collections import namedtuple

import numpy as np

from .fitting import normal_factor
from .profile import polar, sample

#: the largest penetration or band excess the engine accepts, in multiples of m
PENETRATION = 2.5e-4

Check = namedtuple("Check", "min_clearance theta phi band_deviation band_limit penetration_limit ok reason")
"""min_clearance (mm), at polar angle theta and wave-generator angle phi (rad);
band_deviation (mm) against band_limit; ok and, when not, the reason (one line)."""


def profile_radius(parts):
    """The tooth space as a polar graph: (theta, r, dr/dtheta) of dense points, or
    None when the curves fold back in polar angle (not a tooth space)."""
    theta, r = polar(sample(parts))
    if np.any(np.diff(theta) <= 0):
        return None
    return theta, r, np.gradient(r, theta)


def check(design, parts, rays, r_env, phi_env, r_target, flank_range, tolerance, r_working=np.inf):
    """Check the pieces of a tooth space (see the module docstring).

    rays (n,) sorted polar angles with the exact envelope r_env and its forming angle
    phi_env; r_target (n,) the flank target on them; flank_range (theta_left_tip,
    theta_right_tip) where the band applies; r_working: where the lifted root begins.
    """
    m = design.module
    limit = PENETRATION * m
    band_limit = tolerance / 2 + limit
    graph = profile_radius(parts)
    if graph is None:
        return Check(None, None, None, None, band_limit, limit, False,
                     "the fitted flank folds back on itself: it is no tooth space")
    theta_p, r_p, slope_p = graph
    r_cs = np.interp(rays, theta_p, r_p)
    slope = np.interp(rays, theta_p, slope_p)
    normal = normal_factor(r_cs, slope)
    gap = (r_cs - r_env) * normal
    worst = int(np.argmin(gap))
    on_flank = (rays > flank_range[0]) & (rays < flank_range[1])
    dev = (r_cs - r_target) * normal
    lifted = r_target > r_working
    dev[lifted] = np.maximum(dev[lifted] - tolerance / 2, 0.0)  # only the upper side counts there
    band = np.abs(dev)[on_flank]
    band_dev = float(band.max()) if band.size else 0.0
    clearance = float(gap[worst])
    reasons = []
    if clearance < -limit:
        reasons.append(f"the flexspline tooth penetrates the fitted profile by {-clearance * 1e3:.4g} µm "
                       f"at phi = {np.degrees(phi_env[worst]):.3f} deg (allowed {limit * 1e3:.3g} µm)")
    if band_dev > band_limit:
        reasons.append(f"the fitted flank leaves its band by {(band_dev - tolerance / 2) * 1e3:.4g} µm "
                       f"(allowed {limit * 1e3:.3g} µm beyond fit_tolerance / 2)")
    return Check(clearance, float(rays[worst]), float(phi_env[worst]), band_dev, band_limit, limit,
                 not reasons, "; ".join(reasons))
