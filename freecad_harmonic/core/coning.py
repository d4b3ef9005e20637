"""Coning of a cup or hat flexspline: the mesh at N sections across the face width.

The wave generator pushes the open end of the flexspline into its two-wave shape
while the diaphragm holds the other end round, so the radial deformation grows
along the axis. Linear thin-shell theory of a cylindrical shell closed by a stiff
diaphragm gives, away from the narrow edge zones, a deformation proportional to the
axial distance from the diaphragm (Ivanov, *Volnovye zubchatye peredachi*, 1981,
ch. 3; Kayabasi and Erzincanli, Materials & Design 28, 2007, 441-447):

    w(z) = w0 z / L_ref,     hence     omega*(z) = omega* z / L_ref

z (mm) the axial distance from the diaphragm, L_ref = L - b / 2 the distance to the
wave generator's bearing centre (the middle of the face width b at the open end of a
body of length L), where the design's omega* holds. A ring flexspline (no diaphragm)
has w(z) = w0 at every section.

Sections: i = 0 .. N-1 at z_i = L - b + b i / (N - 1) (i = 0 the rear, next to the
diaphragm; N-1 the front, the open end); one section is the middle (z = L_ref).

Against the one circular-spline profile (cut by the generating section), each
section reports:
- min_clearance: the true smallest normal distance between the profile and the
  section's tooth at any wave-generator angle (its exact envelope on every ray,
  maximum over continuous phi; negative = interference);
- meshing_depth: the section's flexspline tip radius at the major axis minus the
  circular spline's tip circle;
- curve: (theta, clearance) on every ray (rad, mm), for the plots (the pipeline
  moves it out of the figures);
- contact: the working-flank rays where the section's envelope lies within the fit
  tolerance of the profile (the band the flanks are fitted in), their forming
  wave-generator angles giving contact_range_deg and, through
  :func:`.figures.contact_width`, contact_width_deg and
  teeth_in_contact = 2 Z_F contact_width / 360 (weaker flank).

The generating section is the user's choice, or (generating_section = -1): with the
profile law (the default: every section shifted and thickened to touch) the first from
the front towards the middle whose shaped sections all keep EVEN_SHARE of the best
one's tooth pairs (:func:`_profile_law`); with the thinning laws the first of front,
rear, then the others from the front, whose profile no other section penetrates by
more than the engine's PENETRATION m.

When every choice leaves a section penetrating (coning does, on most cup designs),
the flexspline tooth gets a longitudinal modification: at section z it is thinned
along its normals (flanks, tip and root lands alike) by delta(z), by one of two laws:

- relief = "sections" (default): each section's smallest thinning delta_i that clears
  the profile (found by adding the shortfall until it clears, every section re-checked
  with its thinned tooth), delta(z) piecewise linear through the sections: every
  section then touches the profile, so the contact runs along the whole face width;
- relief = "linear": delta(z) = c |z - z_g| / b (z_g the generating section, b the
  face width), the smallest c found the same way.

The generating section is then the one whose largest delta_i is smallest; the
per-section delta_i are in the rows ("relief", mm).
"""
import functools
import warnings

import numpy as np

from . import clearance, parallel, verify, workshop
from .errors import DesignWarning, Refusal
from .kinematics import wave_generator
from .load import Section
from .teeth.geometry import vertex_normals
from .toothspace import tooth_radius

CONED = ("cup", "hat")


def body_length(design):
    """L (mm): the design's body_length, or design.BODY_LENGTH d."""
    return design.length


def reference_length(design):
    """L_ref = L - b / 2 (mm): diaphragm to the wave generator's bearing centre."""
    return body_length(design) - design.face_width / 2


def positions(design):
    """Axial positions z_i (mm from the diaphragm) of the sections, rear to front."""
    n = design.sections
    length = body_length(design)
    if n == 1:
        return np.array([reference_length(design)])
    return length - design.face_width + design.face_width * np.arange(n) / (n - 1)


def omega_at(design, z):
    """omega*(z) = omega* z / L_ref for a cup or hat, omega* for a ring."""
    if design.body_type not in CONED:
        return np.full(np.shape(z), design.omega_star, dtype=float)
    return design.omega_star * np.asarray(z, dtype=float) / reference_length(design)


def section_design(design, omega):
    """The single-section design with the deformation of one section."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DesignWarning)
        # a ring at the cup's own neutral layer (the tube wall's middle, not the rim's)
        return design.replace(omega_star=float(omega), sections=1, generating_section=-1, body_type="ring",
                              neutral_layer="offset", neutral_offset=design.e, rim_thickness=0.0)


def relief(design, z, z_gen, coefficient):
    """Linear longitudinal relief delta(z) = c |z - z_g| / b (mm)."""
    return coefficient * abs(z - z_gen) / design.face_width


def modified(outline, shift=0.0, thickness=0.0):
    """The tooth outline of a section: moved ``shift`` mm along the tooth axis (+:
    outward, a profile shift) and thickened by ``thickness`` mm along its normals
    (negative: thinned; flanks, tip and root lands alike)."""
    out = np.asarray(outline, dtype=float)
    if thickness:
        out = out + thickness * vertex_normals(out)  # the normals point into the space
    return out + [0.0, shift] if shift else out


def thinned(outline, delta):
    """The tooth outline moved delta (mm) along its normals into the tooth."""
    if delta <= 0:
        return outline
    return modified(outline, 0.0, -delta)


def section_outline(outline, row):
    """The outline of a section row (its "shift" and "thickness")."""
    return modified(outline, row.get("shift", 0.0), row.get("thickness", 0.0))


def _folds(outline, new):
    """(loses a fillet, crosses itself) of a modified outline: a segment turned against
    its original direction (the offset exceeded a fillet's radius); not a simple curve."""
    from shapely.geometry import LineString

    before, after = np.diff(outline, axis=0), np.diff(new, axis=0)
    return bool(np.any(np.einsum("ij,ij->i", before, after) <= 0)), not LineString(new).is_simple


def check_modified(outline, new, index, name="relief"):
    """Refuse (one line naming the section) a modified outline that crosses itself or
    has lost a fillet (:func:`_folds`)."""
    folded, crossed = _folds(outline, new)
    if folded or crossed:
        raise Refusal(name, f"section {index}: its modified tooth (profile shift and thickness change) "
                      f"{'crosses itself' if crossed else 'loses a fillet'}: the "
                      "coning asks more than the tooth's fillets allow (lengthen body_length, shorten "
                      "face_width, or larger fillets)", "interference")


def load_sections(result):
    """The face width as built for the load analysis (:class:`.load.Section` list):
    None for one section; for several, each section's design (:func:`section_design`
    at its omega*), its outline as built (:func:`section_outline`) and the face width
    it carries, the trapezoid rule's share over the sections' axial positions z_i
    (half a spacing at each end)."""
    rows = result.figures.get("sections")
    if not rows or len(rows) < 2:
        return None
    z = np.array([row["z"] for row in rows], dtype=float)
    gaps = np.diff(z)
    widths = np.concatenate([[0.0], gaps]) / 2 + np.concatenate([gaps, [0.0]]) / 2
    return [Section(section_design(result.design, row["omega_star"]), section_outline(result.outline, row),
                    float(w)) for row, w in zip(rows, widths)]


def working_curves(result):
    """The final curves of an engine result for :func:`.clearance.sweep`: contact counts
    on the working flanks, between the tip circle and the lifted root."""
    d, sp = result.design, result.space
    return clearance.Curves(result.pieces, d.pitch_angle, d.module, (sp.r_tip, sp.r_working))


def against(result, design, outline=None, curves=None):
    """One section's figures against the final curves of ``result`` (the generating
    section's engine result), by the exact sweep of :mod:`.clearance`; see the module
    docstring."""
    outline = design.outline() if outline is None else outline
    curves = curves or working_curves(result)
    sw = clearance.sweep(design, outline, curves)
    step = sw.phi[1] - sw.phi[0]
    flanks = {name: {"contact_range_deg": sw.contact_range_deg[name],
                     "contact_width_deg": sw.pairs[name] * 360.0 / (2 * design.z_flex),
                     "teeth_in_contact": sw.pairs[name]} for name in ("left", "right")}
    weaker = min(flanks.values(), key=lambda f: f["teeth_in_contact"])
    within = workshop.within_tolerances(design, sw)
    tip_major = tooth_radius(outline, wave_generator(design), 0.0)
    return {"omega_star": design.omega_star,
            "min_clearance": sw.min_clearance,
            "min_clearance_phi_deg": float(np.degrees(sw.min_phi)),
            "min_clearance_theta_deg": float(np.degrees(sw.min_theta)),
            "meshing_depth": float(tip_major - result.space.r_tip),
            "contact_range_deg": weaker["contact_range_deg"],
            "contact_width_deg": weaker["contact_width_deg"],
            "teeth_in_contact": weaker["teeth_in_contact"],
            "flanks": flanks,
            **{f"pairs_within_{k}_tolerance": v for k, v in within.items()},
            "step_deg": float(np.degrees(step)),
            "curve": (sw.phi, np.minimum(sw.left, sw.right))}


def candidates(n):
    """Order in which the engine tries sections as the generating one: front, rear,
    then the rest from the front."""
    order = [n - 1, 0] + list(range(n - 2, 0, -1))
    return list(dict.fromkeys(order))


def _row(result, design, z, index, g, shift, thickness, curves=None):
    new = modified(design.outline(), shift, thickness)
    if shift or thickness:
        check_modified(design.outline(), new, index)
    row = against(result, design, new, curves)
    row.update(index=index, z=float(z), generating=index == g, shift=float(shift) + 0.0, thickness=float(thickness) + 0.0,
               relief=float(max(0.0, -thickness)))
    return row


def _rows(result, designs, z, g, deltas, curves=None):
    return [_row(result, d, zi, i, g, 0.0, -delta, curves) for i, (zi, d, delta) in enumerate(zip(z, designs, deltas))]


def _worst(rows):
    return min(rows, key=lambda r: r["min_clearance"])


#: rounds of the relief search (each round adds the remaining shortfall)
RELIEF_ROUNDS = 6


def _relieve(result, designs, z, g, rows, limit, law, curves=None):
    """(deltas, rows): the relief of every section (mm) that clears them all, and the
    rows with it; deltas = None when RELIEF_ROUNDS do not clear them.

    law "sections": each section's own smallest thinning, found by adding its
    shortfall to a clearance of ``limit`` until it clears (the section then touches
    the profile); law "linear": delta = c |z - z_g| / b with c raised by the largest
    shortfall per unit |z - z_g| / b."""
    b = designs[0].face_width
    deltas = np.zeros(len(z))
    coefficient = 0.0
    for _ in range(RELIEF_ROUNDS):
        short = [r for r in rows if r["min_clearance"] < 0 and r["index"] != g]
        if not short:
            return deltas, rows
        if law == "linear":
            coefficient += max((limit - r["min_clearance"]) * b / abs(r["z"] - z[g]) for r in short)
            deltas = np.array([relief(designs[0], zi, z[g], coefficient) for zi in z])
            rows = _rows(result, designs, z, g, deltas, curves)
        else:
            for r in short:
                i = r["index"]
                deltas[i] += limit - r["min_clearance"]
                rows[i] = _row(result, designs[i], z[i], i, g, 0.0, -deltas[i], curves)
    return (deltas, rows) if _worst(rows)["min_clearance"] >= 0 else (None, rows)


#: the profile law's search: profile shifts tried per section, as multiples of the
#: radial deformation between the section and the generating one, then a finer grid
#: around the best; the sweeps of the search take SEARCH_STEPS wave-generator angles
SHIFTS = np.linspace(-2.0, 2.0, 17)
REFINE_SHIFTS = np.linspace(-0.2, 0.2, 5)
SEARCH_STEPS = 91
#: clearance the profile law aims each section at, x PENETRATION m (touching, clear)
TOUCH = 0.2


def _touching(design, outline, shift, curves, target, thickness=0.0, steps=SEARCH_STEPS):
    """The thickness change (mm) that makes the shifted section touch the curves
    (smallest clearance ``target``), by the linear law of a normal offset (thickening
    by t lowers every clearance by about t), from ``thickness`` on, two rounds."""
    for _ in range(2):
        sw = clearance.sweep(design, modified(outline, shift, thickness), curves, steps, refine=False)
        thickness += sw.min_clearance - target
    return thickness


def _score(design, outline, shift, thickness, curves):
    """(tooth pairs in contact of the weaker flank, then within two fit bands)."""
    sw = clearance.sweep(design, modified(outline, shift, thickness), curves, SEARCH_STEPS, refine=False)
    near = [clearance.pairs(design, sw.phi, c <= 2 * design.fit_tol) for c in (sw.left, sw.right)]
    return min(sw.pairs.values()), min(near)


def _shape(result, designs, z, g, curves, limit, floor=None):
    """Rows of the profile law: each section other than the generating one gets the
    profile shift and thickness change (either sign) that give it the most tooth pairs
    in contact (weaker flank; then the most within two fit bands) while it touches the
    curves without penetrating and keeps its root above ``floor`` (:func:`_floor`);
    ties go to the smallest shift. The sections' searches need nothing from each other
    and run side by side (:func:`.parallel.side_by_side`)."""
    return parallel.side_by_side(functools.partial(_shaped, result, designs, z, g, curves, limit, floor, i)
                                 for i in range(len(designs)))


def _shaped(result, designs, z, g, curves, limit, floor, i):
    """The row of section i of :func:`_shape`."""
    target = TOUCH * limit
    zi, d = z[i], designs[i]
    if i == g or d.w0 == designs[g].w0:  # the generating section, or a ring's: as it is
        return _row(result, d, zi, i, g, 0.0, 0.0, curves)
    outline = d.outline()
    scale = abs(d.w0 - designs[g].w0) or 0.1 * d.module
    tried = {}

    def attempt(f, start):
        shift = float(f * scale)
        thickness = _touching(d, outline, shift, curves, target, start)
        new = modified(outline, shift, thickness)
        if not _simple(outline, new) or (floor is not None and _root(new, d.r_m) < floor):
            return None
        tried[f] = (_score(d, outline, shift, thickness, curves), shift, thickness)
        return thickness

    start = 0.0
    for f in SHIFTS:
        start = attempt(f, start) or 0.0
    if not tried:
        raise Refusal("relief", f"section {i}: no profile shift and thickness change keep its tooth a simple "
                      "curve with its fillets and its root above the tube while it touches the circular "
                      "spline", "interference")
    best = max(tried, key=lambda f: (tried[f][0], -abs(f)))
    step = SHIFTS[1] - SHIFTS[0]
    for f in best + REFINE_SHIFTS * step / 0.2 * 0.5:
        if f not in tried:
            attempt(float(f), tried[best][2])
    best = max(tried, key=lambda f: (tried[f][0], -abs(f)))
    _, shift, thickness = tried[best]
    thickness = _touching(d, outline, shift, curves, target, thickness, d.steps)
    row = _row(result, d, zi, i, g, shift, thickness, curves)
    if row["min_clearance"] < target:  # the refined sweep found less room: take it off the thickness
        row = _row(result, d, zi, i, g, shift, thickness + row["min_clearance"] - target, curves)
    return row


#: the share of the step from the tooth roots down to a cup's or hat's tube that a
#: section's profile shift and thickness change may take (the rest keeps the rim under
#: the shifted roots thicker than the tube, so that the body's shoulder stays a face)
ROOT_STEP = 0.9


def _root(outline, r_m):
    """The outline's root (mm from the neutral layer, outward +): its point nearest the
    flexspline's centre."""
    return float(np.hypot(outline[:, 0], outline[:, 1] + r_m).min() - r_m)


def _floor(design):
    """The lowest a section's tooth root may go (mm from the neutral layer): the tube's
    outer surface (bore_offset + t) plus (1 - ROOT_STEP) of the step s - t to the roots;
    None for a ring (no tube)."""
    if design.body_type not in CONED:
        return None
    tube = design.bore_offset + design.wall
    return tube + (1 - ROOT_STEP) * (_root(design.outline(), design.r_m) - tube)


def _simple(outline, new):
    return not any(_folds(outline, new))


#: even contact across the face width: no section below this share of the best
#: section's tooth pairs in contact (the verdict's uneven_contact finding)
EVEN_SHARE = 0.5


def _evenness(rows):
    """(smallest tooth pairs / largest, smallest) of the sections' rows."""
    pairs = [r["teeth_in_contact"] for r in rows]
    return (min(pairs) / max(pairs) if max(pairs) > 0 else 0.0), min(pairs)


def _profile_law(designs, z, run, limit, floor=None):
    """(g, result, rows) of the profile law with the generating section found by the
    engine: tried from the front (the most deformed section) towards the middle, the
    first whose shaped sections all keep EVEN_SHARE of the best one's tooth pairs,
    else the most even of those tried.

    Why from the front: a section deformed more than the one that cuts the circular
    spline meets the circular spline's tip corner before its flank and keeps only a
    few tooth pairs whatever its shift (on the default tooth 11 to 17 where the
    generating section has 30 to 70), while a section deformed less is brought into
    flank contact by shifting it inward and thickening it."""
    n = len(designs)
    tried, refused = [], None
    for g in range(n - 1, n // 2 - 1, -1):
        try:
            result = run(designs[g])
            rows = _shape(result, designs, z, g, working_curves(result), limit, floor)
        except Refusal as exc:  # this section cannot cut a circular spline the others follow
            refused = refused or exc
            continue
        tried.append((_evenness(rows), g, result, rows))
        if tried[-1][0][0] >= EVEN_SHARE:
            break
    if not tried:
        raise refused
    _, g, result, rows = max(tried, key=lambda t: t[0])
    return g, result, rows


def analyse(design, run):
    """(generating index, result of the generating section, per-section rows).

    ``run(design)`` is the engine on one section (pipeline.run_design). The
    generating section is the user's, or: with relief "profile" the first from the front
    whose shaped sections share the contact evenly (:func:`_profile_law`); with the thinning
    laws the first of :func:`candidates` that no other section penetrates, else the
    one needing the smallest largest relief. Raises Refusal("interference") when
    nothing clears."""
    z = positions(design)
    designs = [section_design(design, w) for w in omega_at(design, z)]
    limit = verify.PENETRATION * design.module
    if design.relief == "profile":
        if design.generating_section < 0:
            return _profile_law(designs, z, run, limit, _floor(design))
        g = design.generating_section
        result = run(designs[g])
        return g, result, _shape(result, designs, z, g, working_curves(result), limit, _floor(design))
    order = [design.generating_section] if design.generating_section >= 0 else candidates(len(z))
    relieved, tried, folded = [], [], None
    for g in order:
        result = run(designs[g])
        curves = working_curves(result)
        rows = _rows(result, designs, z, g, np.zeros(len(z)), curves)
        if _worst(rows)["min_clearance"] >= -limit:
            return g, result, rows
        tried.append((g, _worst(rows)))
        if design.relief != "none":
            try:
                deltas, fixed = _relieve(result, designs, z, g, rows, limit, design.relief, curves)
            except Refusal as exc:  # a thinning past a fillet: this generating section cannot do
                folded = exc
                continue
            if deltas is not None:
                relieved.append((float(deltas.max()), g, result, fixed))
    if relieved:
        _, g, result, rows = min(relieved, key=lambda t: t[0])
        return g, result, rows
    if folded is not None:
        raise folded
    g, worst = max(tried, key=lambda t: t[1]["min_clearance"])
    raise Refusal("generating_section",
                  f"no section can generate the circular spline: cut by section {g} (z = {z[g]:.4g} mm), "
                  f"section {worst['index']} (z = {worst['z']:.4g} mm, omega* = {worst['omega_star']:.4g}) "
                  f"penetrates it by {-worst['min_clearance'] * 1e3:.4g} µm at phi = "
                  f"{worst['min_clearance_phi_deg']:.2f} deg (set relief profile or linear, raise backlash, "
                  "shorten face_width or lengthen body_length)", "interference")
