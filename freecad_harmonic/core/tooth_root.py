"""The flexspline tooth's root stress per newton of a pair force (closed form).

A normal force F presses on the tooth's right flank at the height y_c above its root
(alpha: the force's angle to the tooth's tangential direction; its radial share pushes
towards the root), over the face width b. On the tooth outline as built (mm):

- the root section, at ROOT_SECTION of the tooth height above the root (y_s): its
  width t (the outline's own, :func:`.load.widths`) and its right end P, in the root
  fillet of the loaded side, where the tension peaks;
- the moment about the section's middle, M = F (cos alpha (y_c - y_s) - sin alpha x_c),
  x_c the contact's distance from the tooth's axis (half the width at y_c);
- d, the distance from the contact to P (at least NEAR_MIN m);
- rho_f, the root fillet's smallest radius of curvature on the loaded side below half
  the tooth height (:func:`fillet_radius`);
- s_R, the rim under the root (taken as at least RIM_MIN m, the thinnest of the fit),
  and the module m.

The largest principal stress in the root fillet, per newton (MPa/N):

    sigma / F = (w_b 6 M / (F b t^2) - w_c sin(alpha) / (b t) + w_n / (b d))
                x (t / rho_f)^w_f x (1 - w_r m / s_R)

- the cantilever's bending at the root section (Lewis's beam, with the lever of the
  radial share as ISO 6336-3 takes it);
- the radial share's compression of that section;
- the contact's own near field reaching the fillet: a line load on an elastic body
  spreads as 2 F / (pi b r) at a distance r from it (Flamant; Johnson, Contact
  Mechanics, 2.2), which is most of the root stress when the contact is low on the
  flank;
- the fillet's stress concentration, a power of t / rho_f as in the fillet factor of
  Dolan and Broghamer (1942; in Shigley's Mechanical Engineering Design);
- the rim's give: a thin rim held below turns with the root and takes some of its
  tension.

The weights ROOT_FIT are fitted to the project's CalculiX tooth model
(:mod:`freecad_harmonic.cad.fem_checks`, the same runs as the tooth compliance's fit)
by ``tools/fit_root.py``, which also prints how the formula carries over to designs
kept out of the fit; docs/load.md gives its range and its errors.
"""
import numpy as np

from .load import widths

#: the root section's height above the root, as a share of the tooth height
ROOT_SECTION = 0.02
#: fillet_radius: the outline resampled every FILLET_STEP m, its curvature taken over
#: arcs of FILLET_WINDOW m
FILLET_STEP = 1 / 400
FILLET_WINDOW = 0.04
#: t / rho_f is taken within these (a sharp corner: no finite radius; no fillet at all)
FILLET_RATIO = (1.0, 50.0)
#: the near field's distance d is taken at least this (x m): a contact at the root section
NEAR_MIN = 0.05
#: a rim thinner than this (x m, the thinnest of the fit) gives the rim's share of this one
RIM_MIN = 0.6
ROOT_TERMS = ("bending", "compression", "near field", "fillet exponent", "rim")
ROOT_FIT = (0.8963, 1.0020, 0.5647, 0.3278, 0.1046)


def fillet_radius(outline, module):
    """rho_f (mm): the smallest radius of curvature of the outline's right side (from
    the tip to the root end) where it is concave, below half the tooth height; the side
    resampled every FILLET_STEP m, the curvature the turn of its direction over arcs of
    FILLET_WINDOW m. inf where that stretch has no concave part."""
    o = np.asarray(outline, dtype=float)
    side = o[int(np.argmax(o[:, 1])):]
    root, height = o[:, 1].min(), np.ptp(o[:, 1])
    step = FILLET_STEP * module
    arc = np.r_[0.0, np.cumsum(np.hypot(*np.diff(side, axis=0).T))]
    s = np.arange(0.0, arc[-1], step)
    q = np.column_stack([np.interp(s, arc, side[:, 0]), np.interp(s, arc, side[:, 1])])
    d = np.diff(q, axis=0)
    theta = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
    w = max(1, int(round(FILLET_WINDOW / FILLET_STEP)))
    kappa = (theta[w:] - theta[:-w]) / (w * step)  # > 0: turning left, concave seen from outside
    mid = q[w // 2 + 1: w // 2 + 1 + len(kappa)]
    low = (mid[:, 1] - root < 0.5 * height) & (kappa * module > 1e-9)  # above rounding
    return float(1.0 / kappa[low].max()) if low.any() else np.inf


def root_terms(design, alpha, height, outline, width=None):
    """The formula's parts at each pair (last axis: bending 6 M / (F b t^2), compression
    sin(alpha) / (b t), near field 1 / (b d) (all 1/mm^2, so MPa/N), t / rho_f and
    m / s_R), for forces at ``alpha`` (rad) and ``height`` (mm above the root) on
    ``outline``, face width ``width`` (mm, default the design's)."""
    o = np.asarray(outline, dtype=float)
    b = width if width is not None else design.face_width
    m = design.module
    y = np.maximum(np.asarray(height, dtype=float), 0.05 * m)
    alpha = np.asarray(alpha, dtype=float)
    y_s = ROOT_SECTION * np.ptp(o[:, 1])
    t = float(widths(o, y_s))
    x_c = 0.5 * widths(o, y)
    ca, sa = np.cos(alpha), np.sin(alpha)
    moment = ca * (y - y_s) - sa * x_c
    d = np.maximum(np.hypot(x_c - t / 2, y - y_s), NEAR_MIN * m)
    ratio = np.clip(t / fillet_radius(o, m), *FILLET_RATIO)
    b = np.asarray(b, dtype=float)
    parts = np.broadcast_arrays(6 * moment / (b * t ** 2), sa / (b * t), 1.0 / (b * d), ratio,
                                np.minimum(m / design.rim, 1 / RIM_MIN))
    return np.stack(parts, axis=-1)


def root_stress(design, alpha, height, outline, width=None, fit=ROOT_FIT):
    """sigma / F (MPa/N): the largest principal stress in the loaded side's root fillet
    per newton of the pair force (module docstring), the weights ``fit``."""
    return combined(root_terms(design, alpha, height, outline, width), fit)


def combined(parts, fit=ROOT_FIT):
    """sigma / F (MPa/N) from :func:`root_terms`'s parts (last axis) and the weights
    ``fit`` (w_b, w_c, w_n, w_f, w_r; module docstring)."""
    w_b, w_c, w_n, w_f, w_r = fit
    bending, compression, near, ratio, rim = np.moveaxis(np.asarray(parts), -1, 0)
    sigma = (w_b * bending - w_c * compression + w_n * near) * ratio ** w_f * (1 - w_r * rim)
    return np.maximum(sigma, 0.0)  # the fillet's tension: none where the radial share outweighs the rest
