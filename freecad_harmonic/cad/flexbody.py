"""Flexspline bodies as they are made: cup and hat (the ring is in :mod:`.bodies`).

Axes: the drive's axis is +Z, the tooth ring spans z = 0 .. b (the circular spline's
face width); the body reaches back to the diaphragm at z = b - L, L the body length
(design.length). zeta = z - (b - L) is the axial distance from the diaphragm's
inner face, the z of :mod:`freecad_harmonic.core.coning`.

- wall: bore radius r_i (the tooth ring's rim below the lowest tooth point) and
  outer radius r_i + t, round up to zeta = 0 (the diaphragm's inner face), deformed
  by w(zeta) = w0 zeta / L_ref above (ruled faces: linear in zeta as the law);
- tooth ring: the teeth from zeta = L - b to L through the engine's sections (ruled
  between them), each with its own deformation and its own longitudinal relief;
  without sections, its two ends on the coning law;
- cup: a diaphragm zeta = -t_d .. 0 closing the wall, with a hub of diameter D_h and
  axial length h_h outside the cup, a bore D_b and a bolt circle;
- hat: the diaphragm turned outward into a flange of diameter D_f with a bolt circle.

Dimensions come from PROPORTIONS (fractions of d = m Z_F unless said) when given 0.
"""
import numpy as np
import FreeCAD as App
import Part

from ..core import bodydims, coning
from ..core.flexspline import tooth_ring_levels
from ..core.kinematics import wave_generator
from . import bodies, shapes

#: the body dimensions and their rules are core facts (core.bodydims), named here too
PROPORTIONS, Dims, Dimensions, dimensions = (bodydims.PROPORTIONS, bodydims.Dims, bodydims.Dimensions,
                                             bodydims.dimensions)


def _wg(design, omega):
    return wave_generator(coning.section_design(design, omega))


def _arcs(radius, count, z, shift=0.5):
    """``count`` consecutive arcs of the circle ``radius`` at height z, clockwise from
    +Y like the teeth (arc k from polar angle 2 pi (k - 1 + shift) / count to
    2 pi (k + shift) / count, the engine's theta)."""
    out = []
    for k in range(count):
        t0, t1 = (2 * np.pi * (k - 1 + shift) / count, 2 * np.pi * (k + shift) / count)
        pts = [App.Vector(radius * np.sin(t), radius * np.cos(t), z) for t in (t0, (t0 + t1) / 2, t1)]
        out.append(Part.Arc(*pts).toShape())
    return out


def _planar(z, outer, holes=()):
    """Planar face at height z: outer boundary (edges in order) and hole wires."""
    wire = Part.Wire(outer) if not isinstance(outer, Part.Wire) else outer
    if not shapes.counter_clockwise(wire):
        wire.reverse()
    inner = []
    for h in holes:
        h = Part.Wire(h) if not isinstance(h, Part.Wire) else h
        if shapes.counter_clockwise(h):
            h.reverse()
        inner.append(h)
    return Part.Face(Part.Plane(App.Vector(0, 0, z), App.Vector(0, 0, 1)), [wire] + inner)


def _circle(radius, z, centre=(0.0, 0.0)):
    return Part.Circle(App.Vector(centre[0], centre[1], z), App.Vector(0, 0, 1), radius).toShape()


def _holes(radius, count, bolt_radius, z):
    angles = 2 * np.pi * (np.arange(count) + 0.5) / count
    return [Part.Wire(_circle(radius, z, (bolt_radius * np.sin(a), bolt_radius * np.cos(a)))) for a in angles]


def _level(design, zeta, omega, outline, tooth_curve, bore, wall, deformed, progress):
    """One tooth-ring level at zeta: per tooth (tooth curve, bore piece, wall-outer
    piece), lifted to zeta."""
    wg = _wg(design, omega)
    curve = tooth_curve(outline)
    return (shapes.lifted(bodies.tooth_curves(design, wg, curve, progress, deformed), zeta),
            shapes.lifted(bodies.rim_curves(design, wg, bore, progress, deformed), zeta),
            shapes.lifted(bodies.rim_curves(design, wg, bore + wall, progress, deformed), zeta))


def flexspline_body(design, result, rows, tooth_curve, progress=0.0, deformed=True, dims=None):
    """The cup or hat flexspline as one solid in the drive's frame (tooth ring over
    z = 0 .. b), its faces built and sewn one by one (no booleans: OCC's fuse of the
    ruled tooth ring with the tube did not finish in 10 min at Z_F = 40).
    ``rows``: the engine's per-section rows (figures["sections"]) or None;
    ``tooth_curve(outline)``: the B-spline of a tooth outline."""
    dims = dims or dimensions(design)
    bodydims.check(design, **{k: getattr(dims, k) for k in PROPORTIONS})
    z_f = design.z_flex
    bore = design.bore_offset  # offsets from the neutral layer, whose radius is r_m
    wall = dims.wall_thickness
    r_i, r_o = design.r_m + bore, design.r_m + bore + wall
    t_d = dims.diaphragm_thickness
    stations = tooth_ring_levels(design, result, rows)
    zetas = [zeta for zeta, _, _ in stations]
    levels = [_level(design, zeta, omega, outline, tooth_curve, bore, wall, deformed, progress)
              for zeta, omega, outline in stations]
    faces = []
    teeth_top, bore_top, _ = levels[-1]
    teeth_rear, bore_rear, wall_rear = levels[0]
    faces += [shapes._cap([t], [b], zetas[-1], None)[0] for t, b in zip(teeth_top, bore_top)]    # open end
    faces += [shapes._cap([t], [w], zetas[0], None)[0] for t, w in zip(teeth_rear, wall_rear)]   # shoulder
    for (t0, b0, _), (t1, b1, _) in zip(levels, levels[1:]):                             # teeth, bore
        faces += [Part.makeRuledSurface(a, b) for a, b in zip(t0 + b0, t1 + b1)]
    bore_0, wall_0 = _arcs(r_i, z_f, 0.0), _arcs(r_o, z_f, 0.0)                          # round at zeta = 0
    faces += [Part.makeRuledSurface(a, b) for a, b in zip(wall_0 + bore_0, wall_rear + bore_rear)]
    back = -t_d
    if design.body_type == "cup":
        r_b, r_h = dims.bore_diameter / 2, dims.hub_diameter / 2
        bottom = back - dims.hub_length
        bolt_r = (r_b + r_h) / 2
        wall_back = _arcs(r_o, z_f, back)
        faces += [Part.makeRuledSurface(a, b) for a, b in zip(wall_back, wall_0)]
        faces.append(_planar(0.0, bore_0, [Part.Wire(_circle(r_b, 0.0))] + _holes(dims.bolt_diameter / 2,
                                                                                   dims.bolts, bolt_r, 0.0)))
        faces.append(_planar(back, wall_back, [Part.Wire(_circle(r_h, back))]))
        faces.append(_circle(r_h, bottom).extrude(App.Vector(0, 0, back - bottom)))
        holes = _holes(dims.bolt_diameter / 2, dims.bolts, bolt_r, bottom)
        faces.append(_planar(bottom, [_circle(r_h, bottom)], [Part.Wire(_circle(r_b, bottom))] + holes))
        faces.append(_circle(r_b, bottom).extrude(App.Vector(0, 0, -bottom)))
        faces += [h.Edges[0].extrude(App.Vector(0, 0, -bottom)) for h in holes]
    else:  # hat: the diaphragm turned outward into a flange
        r_f = dims.flange_diameter / 2
        bolt_r = (r_o + r_f) / 2
        bore_back = _arcs(r_i, z_f, back)
        faces += [Part.makeRuledSurface(a, b) for a, b in zip(bore_back, bore_0)]
        holes = _holes(dims.bolt_diameter / 2, dims.bolts, bolt_r, 0.0)
        faces.append(_planar(0.0, [_circle(r_f, 0.0)], [Part.Wire(wall_0)] + holes))
        faces.append(_circle(r_f, back).extrude(App.Vector(0, 0, t_d)))
        holes = _holes(dims.bolt_diameter / 2, dims.bolts, bolt_r, back)
        faces.append(_planar(back, [_circle(r_f, back)], [Part.Wire(bore_back)] + holes))
        faces += [h.Edges[0].extrude(App.Vector(0, 0, t_d)) for h in holes]
    body = shapes.sewn_solid(faces, f"the {design.body_type} body")
    # zeta -> the drive's z, into the geometry: a location would be overwritten when the
    # feature sets its child's Placement (the built cup then stood L - b behind the teeth)
    shift = App.Matrix()
    shift.move(App.Vector(0, 0, design.face_width - design.length))
    body.transformShape(shift, True)
    return body
