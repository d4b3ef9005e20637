"""The meshing figures a designer reads.

All lengths in mm, angles in degrees.

- meshing_depth: flexspline tip radius at the major axis minus the circular
  spline's tip circle: how deep the teeth overlap radially.
- root_clearance_major: circular-spline root circle minus the flexspline tip
  radius at the major axis. tip_clearance_minor: circular-spline tip circle minus
  the flexspline tip radius at the minor axis.
- contact (per flank): the working flank is where the final profile follows the
  envelope (above the tip circle, below the lifted root band). Each of its rays is
  formed by the flexspline tooth at one wave-generator angle phi (the maximum over
  continuous phi, :func:`.envelope.refine`: for a smooth part of the tooth the
  point where the envelope equation holds, for a corner the point its path
  reaches), so those angles are the wave-generator angles of contact.
  contact_range: their extent [first, last]; contact_positions: how many of the
  simulated positions hold one of them. contact_width: the part of the range where
  the tooth is really in contact: the sorted forming angles are split wherever two
  neighbours are more than 1.5 sampling steps apart (no position between them forms
  the flank, so the tooth is off the profile there), and the extents of the runs
  are summed; a flank formed over a continuous run of phi has width = range, a tip
  that grazes the profile once at a far angle adds nothing.
  teeth_in_contact = 2 waves x Z_F x contact_width / 360 deg.
- min_clearance: the true smallest clearance between the final curves and the
  flexspline tooth at any wave-generator angle (:mod:`.verify`); negative =
  interference.
- max_meshing_out_gap: after the last contact (phi > phi_end) and until the
  flexspline tip drops below the tip circle (phi_exit), the largest of the
  per-position smallest gaps: how loose the tooth is before it disengages (risk of
  jumping).
- teeth_in_contact, contact_width_deg (top level): the smaller of the two flanks'
  (an asymmetric tooth meshes as well as its weaker flank).
- flexspline_tooth_height: h = largest minus smallest radius of the tooth outline
  about the undeformed flexspline centre (tip circle to root circle for the built-in
  forms): the scale of the jumping-risk thresholds (:mod:`.verdict`).
- double_contact_positions: simulated positions whose tooth forms both working flanks.
- fit_max_deviation: largest normal deviation of the final flank curves from their
  target, measured along the curves and on the rays the fit did not see.
"""
import numpy as np

from .envelope import polar_hits
from .fitting import normal_factor
from .verify import profile_radius

#: every how many envelope rays the meshing-out gap is measured
GAP_EVERY = 4


def working_rays(boundary, space):
    """Boolean masks (left, right) of the rays on the working flanks."""
    th, r = boundary.theta, space.r_target
    work = (r > space.r_tip) & (r < space.r_working) & (th > space.flank_range[0]) & (th < space.flank_range[1])
    return work & (th < space.theta_centre), work & (th >= space.theta_centre)


def meshing_out_gap(design, phi, X, Y, space, graph, phi_end):
    """(largest per-position smallest gap, phi_exit) for phi_end < phi <= phi_exit."""
    tip_radius = np.hypot(X, Y).max(axis=1)
    after = phi > phi_end
    below = np.flatnonzero(after & (tip_radius < space.r_tip))
    exit_k = below[0] if below.size else len(phi) - 1
    window = np.flatnonzero(after & (np.arange(len(phi)) <= exit_k))
    if not window.size:
        return 0.0, float(phi[exit_k])
    theta_p, r_p, slope_p = graph
    rays = space.theta[::GAP_EVERY]
    hits = polar_hits(X[window], Y[window], rays, design.pitch_angle)
    r_cs = np.interp(rays, theta_p, r_p)
    normal = normal_factor(r_cs, np.interp(rays, theta_p, slope_p))
    gaps = ((r_cs[None, :] - hits) * normal[None, :]).min(axis=1)
    return float(gaps.max()), float(phi[exit_k])


def contact_width(angles, step, join=1.5):
    """Summed extent (rad) of the runs of sorted ``angles`` whose neighbours are at
    most ``join`` sampling steps apart (see the module docstring)."""
    if angles.size < 2:
        return 0.0
    a = np.sort(angles)
    d = np.diff(a)
    return float(d[d <= join * step].sum())


def tooth_height(outline, r_m):
    """h (mm): radial extent of the outline about the flexspline centre (0, -r_m)."""
    radius = np.hypot(outline[:, 0], outline[:, 1] + r_m)
    return float(radius.max() - radius.min())


def meshing_figures(design, outline, phi, X, Y, boundary, space, parts, check):
    flanks, formed = {}, {}
    masks = dict(zip(("left", "right"), working_rays(boundary, space)))
    step = phi[1] - phi[0]
    for name, sel in masks.items():
        angles = boundary.phi[sel]
        if angles.size:
            lo, hi = float(np.degrees(angles.min())), float(np.degrees(angles.max()))
        else:
            lo = hi = None
        width = float(np.degrees(contact_width(angles, step)))
        positions = set(np.round((angles - phi[0]) / step).astype(int).tolist())
        flanks[name] = {"contact_range_deg": [lo, hi], "contact_width_deg": width,
                        "contact_positions": len(positions),
                        "teeth_in_contact": 2 * design.z_flex * width / 360.0,
                        "working_rays": int(sel.sum())}
        formed[name] = positions
    contact = np.concatenate([boundary.phi[m] for m in masks.values()])
    phi_end = float(contact.max()) if contact.size else 0.0
    graph = profile_radius(parts)
    gap, phi_exit = meshing_out_gap(design, phi, X, Y, space, graph, phi_end)
    return {
        "meshing_depth": space.tip_major - space.r_tip,
        "root_clearance_major": space.r_root - space.tip_major,
        "tip_clearance_minor": space.r_tip - space.tip_minor,
        "flexspline_tip_radius_major": space.tip_major,
        "flexspline_tip_radius_minor": space.tip_minor,
        "circular_spline_tip_radius": space.r_tip,
        "circular_spline_root_radius": space.r_root,
        "flanks": flanks,
        "teeth_in_contact": min(f["teeth_in_contact"] for f in flanks.values()),
        "contact_width_deg": min(f["contact_width_deg"] for f in flanks.values()),
        "flexspline_tooth_height": tooth_height(outline, design.r_m),
        "min_clearance": check.min_clearance,
        "min_clearance_phi_deg": float(np.degrees(check.phi)),
        "min_clearance_theta_deg": float(np.degrees(check.theta)),
        "max_meshing_out_gap": gap,
        "meshing_out_window_deg": [float(np.degrees(phi_end)), float(np.degrees(phi_exit))],
        "double_contact_positions": len(formed["left"] & formed["right"]),
        "fit_max_deviation": check.band_deviation,
    }
