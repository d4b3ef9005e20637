"""Flexspline bodies as they are made: cup and hat (the ring is in :mod:`.bodies`).

Axes: the drive's axis is +Z, the tooth ring spans z = 0 .. b (the circular spline's
face width); the body reaches back to the diaphragm at z = b - L, L the body length
(design.length). zeta = z - (b - L) is the axial distance from the diaphragm's
mid-plane, the z of :mod:`freecad_harmonic.core.coning`.

- tube: the thin wall, bore radius r_i (the tooth ring's rim below the lowest tooth
  point) and outer radius r_i + t, from the diaphragm's back face to the open end;
  round up to zeta = 0, then deformed by w(zeta) = w0 zeta / L_ref (ruled: linear in
  zeta as the thin-shell law);
- tooth ring: the teeth from zeta = L - b to L on a rim inside the tube's wall (its
  inner surface at r_i + t / 2, so no two faces coincide), through the engine's
  sections: each with its own deformation and its own longitudinal relief;
- cup: a diaphragm of thickness t_d closing the tube up to a hub of diameter D_h
  and axial length h_h outside the cup, a bore D_b and a bolt circle;
- hat: the diaphragm turned outward into a flange of diameter D_f with a bolt circle.

Dimensions come from PROPORTIONS (fractions of d = m Z_F unless said) when given 0.
Booleans: tube, ring and diaphragm are fused (overlapping, never coincident
lateral faces), then the bolt holes cut.
"""
from collections import namedtuple

import numpy as np
import FreeCAD as App
import Part

from ..core import coning
from ..core.flexspline import neutral_offset_curve
from ..core.kinematics import wave_generator
from . import bodies, shapes

#: default proportions (README, "Flexspline bodies"): fractions of the flexspline
#: pitch diameter d = m Z_F, counts as numbers
PROPORTIONS = {
    "wall": 0.008,            # t: wall thickness (the rim under the teeth is 0.01 d)
    "diaphragm": 0.02,        # t_d: diaphragm or flange thickness
    "hub_diameter": 0.4,      # D_h (cup)
    "hub_length": 0.08,       # h_h: hub boss outside the diaphragm (cup)
    "bore": 0.2,              # D_b: hub bore (cup)
    "flange_diameter": 1.4,   # D_f (hat)
    "bolt_diameter": 0.025,   # bolt holes
    "bolts": 8,               # holes on the bolt circle (cup: mid-hub, hat: mid-flange)
}
Dims = namedtuple("Dims", list(PROPORTIONS))


def dimensions(design, **given):
    """Body dimensions (mm; bolts a count): the given ones where > 0, else the
    proportion x d."""
    d = design.module * design.z_flex
    out = {}
    for key, frac in PROPORTIONS.items():
        value = given.get(key) or 0
        out[key] = value if value > 0 else (frac if key == "bolts" else frac * d)
    out["bolts"] = int(out["bolts"])
    return Dims(**out)


def _levels(design, result, rows):
    """(zeta, omega*, relief) of the tooth ring's levels: the engine's sections when
    it computed them, else the ring's two ends on the coning law without relief."""
    if rows:
        return [(r["z"], r["omega_star"], r["relief"]) for r in rows]
    z = np.array([design.length - design.face_width, design.length])
    return [(float(zi), float(w), 0.0) for zi, w in zip(z, coning.omega_at(design, z))]


def _wg(design, omega):
    return wave_generator(coning.section_design(design, omega))


def tube_levels(design, inner, outer, deformed, progress, count=8, samples=384):
    """Levels (sectors, zeta) of the tube: round at its back face and at zeta = 0,
    deformed at the open end. ``inner`` and ``outer`` are offsets (mm) from the neutral
    layer."""
    length = design.length
    back = -dimensions(design).diaphragm / 2

    def sectors(omega, deform):
        wg = _wg(design, omega)
        pts_in = neutral_offset_curve(wg, inner, progress, deform, samples)
        pts_out = neutral_offset_curve(wg, outer, progress, deform, samples)
        bounds = [round(i * samples / count) for i in range(count + 1)]
        out = []
        for i in range(count):
            idx = np.arange(bounds[i], bounds[i + 1] + 1) % samples
            out.append(([bodies._points_curve(pts_out[idx])], [bodies._points_curve(pts_in[idx])]))
        return out

    round_ = sectors(design.omega_star, False)
    front = float(coning.omega_at(design, length)) if design.flexspline_body in coning.CONED else design.omega_star
    return [round_, round_, sectors(front, deformed)], [back, 0.0, length]


def tooth_ring(design, result, rows, tooth_curve, inner, deformed, progress, rim=0.0):
    """The tooth ring solid through its levels (zeta from the diaphragm)."""
    levels, heights = [], []
    for zeta, omega, delta in _levels(design, result, rows):
        outline = coning.thinned(result.outline, delta)
        curve = tooth_curve(outline)
        wg = _wg(design, omega)
        secs = bodies.flexspline_sectors(design, wg, outline, curve, rim, progress, deformed, inner=inner)
        levels.append([s[:2] for s in secs])
        heights.append(zeta)
    if len(levels) == 1:
        return shapes.sector_prism(levels[0], design.face_width), heights[0]
    return shapes.sector_stack(levels, heights), heights[0]


def _revolved(profile):
    """Solid of revolution about Z of a closed polygon [(r, zeta), ...]."""
    pts = [App.Vector(float(r), 0.0, float(z)) for r, z in profile]
    wire = Part.makePolygon(pts + [pts[0]])
    return Part.Face(wire).revolve(App.Vector(), App.Vector(0, 0, 1), 360)


def flexspline_body(design, result, rows, tooth_curve, rim=0.0, progress=0.0, deformed=True, dims=None):
    """The cup or hat flexspline as one solid in the drive's frame (tooth ring over
    z = 0 .. b). ``rows``: the engine's per-section rows (figures["sections"]) or
    None; ``tooth_curve(outline)``: the B-spline of a tooth outline."""
    dims = dims or dimensions(design)
    rim = rim or bodies.default_rim(design)
    bore = result.outline[:, 1].min() - rim  # offset of the bore from the neutral layer
    r_i = design.r_m + bore
    t = dims.wall
    ring, _ = tooth_ring(design, result, rows, tooth_curve, bore + t / 2, deformed, progress, rim)
    levels, heights = tube_levels(design, bore, bore + t, deformed, progress)
    tube = shapes.sector_stack(levels, heights)
    half = dims.diaphragm / 2
    if design.flexspline_body == "cup":
        r_b, r_h = dims.bore / 2, dims.hub_diameter / 2
        bottom = -half - dims.hub_length
        end = _revolved([(r_b, bottom), (r_h, bottom), (r_h, -half), (r_i + t / 2, -half),
                         (r_i + t / 2, half), (r_b, half)])
        bolt_r, hole_z = (r_b + r_h) / 2, (bottom - 1.0, half - bottom + 2.0)
    else:  # hat: the diaphragm turned outward into a flange
        r_f = dims.flange_diameter / 2
        end = _revolved([(r_i + t / 2, -half), (r_f, -half), (r_f, half), (r_i + t / 2, half)])
        bolt_r, hole_z = (r_i + t + r_f) / 2, (-half - 1.0, 2 * half + 2.0)
    solid = tube.fuse([ring, end])
    holes = [Part.makeCylinder(dims.bolt_diameter / 2, hole_z[1],
                               App.Vector(bolt_r * np.cos(a), bolt_r * np.sin(a), hole_z[0]))
             for a in 2 * np.pi * (np.arange(dims.bolts) + 0.5) / dims.bolts]
    if holes:
        solid = solid.cut(holes)
    solids = solid.Solids
    if len(solids) != 1:
        raise RuntimeError(f"the {design.flexspline_body} body came out as {len(solids)} solids")
    body = solids[0]
    body.translate(App.Vector(0, 0, design.face_width - design.length))  # zeta -> the drive's z
    return body
