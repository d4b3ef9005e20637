"""What the workshop makes of the exact mesh: a profile tolerance, the tooth pairs that
share load once the teeth deflect, and contact made by a tooth corner apart.

Profile tolerance. The design's ``profile_tolerance`` (mm), or 0: the profile form
tolerance of ISO 1328-1:1995 (6.3, the grade-5 value scaled by sqrt(2) per grade),

    f_f_alpha = (2.5 sqrt(m) + 0.17 sqrt(d) + 0.5) 2^((Q - 5) / 2)  µm,

m the module, d = m Z_F the flexspline's pitch diameter (mm), Q the design's
``accuracy_grade`` (default 5, the grade precision strain wave gears are cut to). The
standard covers m >= 0.5 mm; below it the formula is extrapolated (2.7 µm at the
default m = 0.2, d = 40 mm, grade 5).

Load sharing. From the exact sweep of :mod:`.clearance` (the smallest distance of
each working flank to the circular spline's working flanks at every wave-generator
angle), a tooth at phi counts on a flank when its clearance, less the backlash, is
within k tolerances (k = 1, 2, 5): those are the pairs that carry load once the teeth
deflect by that much. Pairs "in contact" are those within the fit band.

Edge contact. Where the flank point nearest the circular spline is a corner of the
tooth outline (the outline turns by more than CORNER_DEG there: a sharp tip or root
corner tracing a trochoid), the contact is reported apart and not counted as flank
contact.
"""
import math

import numpy as np

from . import clearance

#: ISO 1328-1 grades accepted
GRADES = (1, 12)
#: multiples of the tolerance within which tooth pairs are counted
WITHIN = (1, 2, 5)
#: an outline vertex turning by more than this is a corner (deg)
CORNER_DEG = 10.0


def iso1328_profile_form(module, diameter, grade):
    """f_f_alpha (µm) of ISO 1328-1:1995 for module m and pitch diameter d (mm)."""
    return (2.5 * math.sqrt(module) + 0.17 * math.sqrt(diameter) + 0.5) * 2.0 ** ((grade - 5) / 2)


def tolerance(design):
    """The profile tolerance (mm): the design's, or ISO 1328-1's for its grade."""
    if design.profile_tolerance:
        return design.profile_tolerance
    return 1e-3 * iso1328_profile_form(design.module, design.module * design.z_flex, design.accuracy_grade)


def corners(outline):
    """Boolean (n,): the outline's vertices where it turns by more than CORNER_DEG."""
    d = np.diff(outline, axis=0)
    a = np.arctan2(d[:, 1], d[:, 0])
    turn = np.abs((np.diff(a) + np.pi) % (2 * np.pi) - np.pi)
    out = np.zeros(len(outline), dtype=bool)
    out[1:-1] = turn > math.radians(CORNER_DEG)
    return out


def within_tolerances(design, sweep):
    """Tooth pairs (weaker flank) within 1, 2 and 5 tolerances of contact of a sweep."""
    tol = tolerance(design)
    return {k: min(clearance.pairs(design, sweep.phi, c - design.backlash <= k * tol) for c in (sweep.left, sweep.right))
            for k in WITHIN}


def figures(design, outline, curves, sweep=None):
    """The workshop figures of a tooth against final curves (clearance.Curves with
    the working flanks): tolerance, pairs in contact and within 1, 2, 5 tolerances
    (weaker flank), edge-contact pairs, and where the tolerance comes from."""
    corner = corners(outline)
    sw = sweep or clearance.sweep(design, outline, curves, corners=corner)
    flank_pairs, edge = {}, {}
    for name, c, idx in (("left", sw.left, sw.left_vertex), ("right", sw.right, sw.right_vertex)):
        touch = c - design.backlash <= design.fit_tol
        flank_pairs[name] = clearance.pairs(design, sw.phi, touch & ~corner[idx])
        edge[name] = clearance.pairs(design, sw.phi, touch & corner[idx])
    source = ("profile_tolerance" if design.profile_tolerance else
              f"ISO 1328-1 grade {design.accuracy_grade}: f_f_alpha = (2.5 sqrt(m) + 0.17 sqrt(d) + 0.5) "
              f"2^((Q - 5) / 2) µm" + (" (extrapolated below m 0.5)" if design.module < 0.5 else ""))
    return {"profile_tolerance": tolerance(design), "tolerance_source": source,
            "flank_contact_pairs": min(flank_pairs.values()),
            "edge_contact_pairs": min(edge.values()),
            **{f"pairs_within_{k}_tolerance": v for k, v in within_tolerances(design, sw).items()},
            "true_min_clearance": sw.min_clearance}
