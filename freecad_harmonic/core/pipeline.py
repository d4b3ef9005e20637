"""One call from a design to the circular-spline tooth space and its figures.

``run_design(design)`` does: tooth outline -> family of positions over
phi = -90..90 deg -> exact outer boundary (polar, maximum over continuous phi; or
the classic Cartesian extraction for comparison) -> tooth space (backlash, tip and
root circles, corners) -> the three fits of every flank piece -> the check of the
final curves against the exact envelope (:mod:`.verify`) -> meshing figures.
Every stage is timed.

What the engine cannot vouch for it refuses with one :class:`DesignError`: a design
that does not mesh (no meshing depth, no contact on a flank), or final curves that
the check finds penetrated or out of their band.
"""
import dataclasses
import functools
import math
import time
import warnings
from dataclasses import dataclass, field

import numpy as np

from . import clearance, coning, envelope, fitting, pancake, parallel, pins, profile, verify, workshop
from . import verdict as verdicts
from .envelope import Boundary
from .design import SIMPLIFY
from .errors import DesignError, Refusal
from .figures import meshing_figures
from .kinematics import TabulatedPose, place, wave_generator
from .toothspace import minor_axis_tip, tip_circle, tooth_space

FIT_METHODS = ("bspline", "polynomial", "interpolating")
#: a ray's sampled maximum is refined over continuous phi unless its neighbours bound
#: it within this many m of the true maximum (a 25th of verify.PENETRATION)
ENVELOPE_SKIP = 1e-5


@dataclass
class Result:
    design: object
    outline: np.ndarray
    phi: np.ndarray
    X: np.ndarray
    Y: np.ndarray
    boundary: Boundary    # the exact envelope on every ray
    space: object
    fits: dict            # method -> {"left": [FitResult per piece], "right": [...]}
    checks: dict          # method -> verify.Check of that method's tooth space
    pieces: list          # profile pieces of the chosen method (Arc / Flank)
    profile: np.ndarray   # final tooth space points, polar order
    figures: dict
    timings: dict = field(default_factory=dict)
    #: cup or hat with sections: per section (theta, clearance) arrays (rad, mm)
    section_curves: list = None
    #: a pancake drive: the engine's result for its dynamic spline (:mod:`.pancake`)
    dynamic: object = None

    def envelope_points(self):
        b = self.boundary
        return np.column_stack([b.r * np.sin(b.theta), b.r * np.cos(b.theta)])

    def verdict(self, limits=None):
        """The design's verdict (:mod:`.verdict`) from its figures and the thresholds."""
        return verdicts.assess(self.design, self.figures, limits)

    def report(self, limits=None):
        d = self.design
        fits = {}
        for method, sides in self.fits.items():
            c = self.checks[method]
            fits[method] = {
                "min_clearance_um": _um(c.min_clearance), "band_deviation_um": _um(c.band_deviation),
                "accepted": bool(c.ok), "reason": c.reason or None,
                **{side: [{"max_dev_um": _um(r.max_dev), "poles": int(len(r.curve.poles)),
                           "degree": int(r.curve.degree)} for r in res] for side, res in sides.items()}}
        return {
            "design": d.to_dict(),
            "derived": d.derived(),
            "figures": self.figures,
            "verdict": verdicts.as_dict(self.verdict(limits)),
            "thresholds": verdicts.thresholds(limits),
            "fits": fits,
            "fit_band_um": [d.backlash * 1e3, (d.backlash + d.fit_tol) * 1e3],
            "penetration_limit_um": verify.PENETRATION * d.module * 1e3,
            "outline_points": int(len(self.outline)),
            "timings_ms": {k: v * 1e3 for k, v in self.timings.items()},
        }


def _um(value):
    return None if value is None or not math.isfinite(value) else value * 1e3


def _mirrored(left, right):
    """True when the right flank is the mirror image of the left (symmetric tooth)."""
    return len(left) == len(right) and all(
        a.shape == b.shape and np.allclose(b, a * [-1.0, 1.0], rtol=0, atol=1e-12) for a, b in zip(left, right))


def _fit_piece(method, pts, design):
    """Fits of one flank piece (a list: a B-spline fit may cut a piece it cannot follow)."""
    if method == "bspline":
        return fitting.fit_bspline_pieces(pts, design.fit_tol / 2)
    if method == "polynomial":
        return [fitting.fit_polynomial(pts, design.poly_degree)]
    return [fitting.fit_interpolating(pts)]


def _fit_all(space, design):
    """All three fits of every flank piece; a symmetric tooth space is fitted once
    and mirrored. The comparison fits see each flank whole (the classic way)."""
    symmetric = _mirrored(space.left, space.right)
    out = {}
    for method in FIT_METHODS:
        out[method] = {}
        for side in ("left", "right"):
            if side == "right" and symmetric:
                out[method][side] = [r._replace(curve=r.curve._replace(poles=r.curve.poles * [-1.0, 1.0]))
                                     for r in out[method]["left"]]
                continue
            flank = getattr(space, side)
            if method != "bspline":
                flank = [np.vstack([flank[0]] + [p[1:] for p in flank[1:]])]
            out[method][side] = [r for pts in flank for r in _fit_piece(method, pts, design)]
    return out


def _cartesian(design, X, Y, theta):
    """The classic extraction resampled onto the polar rays (for comparison)."""
    half = design.r_g * np.sin(design.pitch_angle / 2) * 1.05
    x, y, pos = envelope.cartesian_boundary(X, Y, design.pitch_angle, len(theta), half)
    ok = np.isfinite(y)
    th, r = np.arctan2(x[ok], y[ok]), np.hypot(x[ok], y[ok])
    return np.interp(theta, th, r)


def _junction_envelope(parts, boundary, space, X, Y, outline, table, phi, period, scale):
    """The exact envelope, target and forming angle on the rays and on every
    junction of two pieces, merged in polar order.

    A junction lies between two rays; the tooth positions that can form the envelope
    there are those near the ones that form its two neighbours (the envelope is
    continuous), so only that run of positions is searched (about 20 x faster).
    """
    extra = profile.junctions(parts)
    extra = np.unique(extra[(extra > boundary.theta[0]) & (extra < boundary.theta[-1])])
    if not extra.size:
        return boundary.theta, boundary.r, boundary.phi, space.r_target
    i = np.searchsorted(boundary.theta, extra)
    near = boundary.position[np.concatenate([i - 1, i])]
    lo, hi = max(int(near.min()) - 3, 0), min(int(near.max()) + 4, len(phi))
    floor = np.interp(extra, boundary.theta, boundary.r) - 0.05 * scale
    r, ph = envelope.envelope_at(extra, X[lo:hi], Y[lo:hi], period, outline, table, phi[lo:hi], floor=floor,
                                 skip=ENVELOPE_SKIP * scale)
    theta = np.concatenate([boundary.theta, extra])
    order = np.argsort(theta, kind="stable")
    target = np.concatenate([space.r_target, np.interp(extra, boundary.theta, space.r_target)])
    return theta[order], np.concatenate([boundary.r, r])[order], np.concatenate([boundary.phi, ph])[order], \
        target[order]


def run_design(design, progress=None):
    """Run the whole engine on a validated :class:`Design`; returns a :class:`Result`.

    ``progress(fraction, stage)``, when given, is called after each stage. Raises
    DesignError (one line, naming what to change) for what it cannot vouch for.

    A cup or hat with several sections (:mod:`.coning`): the generating section's
    run, with figures["sections"] (one row per section against its profile),
    figures["generating_section"] and figures["min_clearance"] the smallest over all
    sections and each row's relief (mm, see coning); Result.design stays the design asked for.
    """
    if design.sections == 1 and design.generating_section <= 0:
        result = _run_section(design, progress)
        _check_given(result)
        ends = _band_ends(result) if design.omega_band and design.body_type == "ring" else None
        curves = coning.working_curves(result)  # one KD-tree for all three sweeps
        jobs = [lambda: _workshop(result, curves)] + [functools.partial(_band_end, result, curves, *end)
                                                      for end in ends or ()]
        done = parallel.side_by_side(jobs, SIDE_BY_SIDE)
        result.figures["workshop"] = done[0]
        if ends is not None:
            result.figures["band"] = _band_figures(design, done[1:])
        if design.drive == "pancake":
            result.dynamic = _dynamic_spline(design)
            verdict = result.dynamic.verdict()
            result.figures["dynamic_spline"] = dict(
                pancake.output(design), verdict=verdict.overall, findings=[f.text for f in verdict.findings],
                **{k: result.dynamic.figures[k] for k in DYNAMIC_FIGURES})
        return result
    start = time.perf_counter()
    g, result, rows = coning.analyse(design, lambda d: _run_section(d, progress))
    curves = [row.pop("curve") for row in rows]
    figures = dict(result.figures)
    figures["workshop"] = _workshop(result)
    worst = min(rows, key=lambda r: r["min_clearance"])
    figures.update(sections=rows, generating_section=g, min_clearance=worst["min_clearance"],
                   min_clearance_phi_deg=worst["min_clearance_phi_deg"],
                   min_clearance_theta_deg=worst["min_clearance_theta_deg"],
                   min_clearance_section=worst["index"])
    timings = dict(result.timings, sections=time.perf_counter() - start)
    timings["total"] = timings["sections"]
    return dataclasses.replace(result, design=design, figures=figures, timings=timings, section_curves=curves)


#: when the fit misses its band (a round tip or an arc the rays sample too coarsely),
#: the engine tries again with rays multiplied by each of these, within the memory
#: budget, before it refuses
MORE_RAYS = (2, 4)


def _check_given(result):
    """A simplified custom outline (Design.given_outline): the outline as given held
    exactly against the final curves (:func:`.clearance.given_minimum`); its smallest
    clearance is the design's when smaller, and figures["given_outline"] says what was
    done; a penetration beyond the engine's limit is refused."""
    given = result.design.given_outline()
    if given is None:
        return
    d = result.design
    tol = SIMPLIFY * d.module
    worst, at = clearance.given_minimum(d, result.outline, given, coning.working_curves(result), 2 * tol)
    f = result.figures
    f["given_outline"] = {"points_given": int(len(given)), "points_used": int(len(result.outline)),
                          "tolerance": tol, "min_clearance": worst}
    if worst < f["min_clearance"]:
        f["min_clearance"] = worst
        f["min_clearance_phi_deg"] = float(np.degrees(at))
    limit = verify.PENETRATION * d.module
    if worst < -limit:
        raise Refusal("tooth", f"the outline as given ({len(given)} points) penetrates the circular spline by "
                      f"{-worst * 1e3:.3g} µm (allowed {limit * 1e3:.3g} µm) where its simplified "
                      f"{len(result.outline)} points did not", "interference")


def _workshop(result, curves=None):
    """The workshop figures (:mod:`.workshop`) of an engine result, with the pins
    dimensions (:mod:`.pins`; None where no pin touches both flanks of a space);
    ``curves``: its working curves (:func:`.coning.working_curves`), when made already."""
    out = workshop.figures(result.design, result.outline, curves or coning.working_curves(result))
    try:
        out["pins"] = pins.figures(result)
    except (ValueError, IndexError):  # no sign change for brentq, or no flank across the contact radius
        out["pins"] = None
    return out


#: the dynamic spline's figures in the pancake drive's report (figures["dynamic_spline"])
DYNAMIC_FIGURES = ("teeth_in_contact", "meshing_depth", "min_clearance", "tip_clearance_minor",
                   "root_clearance_major", "max_meshing_out_gap", "circular_spline_root_radius")


def _dynamic_spline(design):
    """The pancake drive's dynamic spline (:mod:`.pancake`): the engine on the design
    seen with Z_D = Z_F, checked like the circular spline."""
    result = _run_section(pancake.view(design))
    _check_given(result)
    return result


#: the figures of the omega* band that the verdict and the optimiser take the worst of
BAND_FIGURES = ("teeth_in_contact", "meshing_depth", "min_clearance", "tip_clearance_minor")


#: at most this many of the figures after the nominal section (the workshop sweep, the
#: omega* band's two ends) run side by side (:func:`.parallel.side_by_side`)
SIDE_BY_SIDE = 3


def _band_ends(result):
    """[(omega*, the design at it or None, the refusal or None)] of the omega* band's two
    ends, omega* (1 -+ omega_band); made here, in the calling thread, because the design's
    range warnings are silenced with the process-wide warning filters.

    The omega* band is checked against the circular spline as built: the flexspline
    deformed at each end (the wave generator's tolerance) meshing with the nominal's
    final curves, each end's BAND_FIGURES by the exact sweep of :func:`.coning.against`
    (:func:`_band_end`; min_clearance < 0: the teeth come that far into the circular
    spline; meshing_depth: the end's tip at the major axis minus the built tip circle;
    tip_clearance_minor: the built tip circle minus the end's tip at the minor axis;
    teeth_in_contact: pairs within the fit tolerance of the built flanks), or its
    refusal (no wave generator of that omega*), and the worst of each over the ends
    (:func:`_band_figures`)."""
    design = result.design
    out = []
    for factor in (1 - design.omega_band, 1 + design.omega_band):
        omega = design.omega_star * factor
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                out.append((omega, design.replace(omega_star=omega), None))
        except DesignError as exc:
            out.append((omega, None, str(exc)))
    return out


def _band_end(result, curves, omega, end, refused):
    """One end of the band (:func:`_band_ends`): its row of BAND_FIGURES against the
    working ``curves`` of ``result``, or its refusal."""
    if end is not None:
        try:
            row = coning.against(result, end, result.outline, curves)
            row["tip_clearance_minor"] = result.space.r_tip - minor_axis_tip(result.outline, wave_generator(end))
            return {"omega_star": omega, **{k: row[k] for k in BAND_FIGURES},
                    "min_clearance_phi_deg": row["min_clearance_phi_deg"], "refused": None}
        except DesignError as exc:
            refused = str(exc)
    return {"omega_star": omega, **{k: None for k in BAND_FIGURES}, "min_clearance_phi_deg": None,
            "refused": refused}


def _band_figures(design, ends):
    """figures["band"] from the ends' rows: the worst of each figure over the ends."""
    worst = {k: min((e[k] for e in ends if e[k] is not None), default=None) for k in BAND_FIGURES}
    return {"band": design.omega_band, "ends": ends, "worst": worst,
            "refused": next((e["refused"] for e in ends if e["refused"]), None)}


def band_line(band):
    """The omega* band (figures["band"]) in words, one clause an end: its omega*, how
    far it comes into the circular spline as built or stays clear of it (µm), its
    tooth pairs and meshing depth; or why that end was refused."""
    def end(e):
        if e["refused"]:
            return f"at {e['omega_star']:.4g} refused ({e['refused']})"
        c = e["min_clearance"] * 1e3
        return (f"at {e['omega_star']:.4g} " + (f"{-c:.3g} µm into it" if c < 0 else f"{c:.3g} µm clear")
                + f", {e['teeth_in_contact']:.1f} tooth pairs, meshing depth {e['meshing_depth'] * 1e3:.1f} µm")
    return "; ".join(end(e) for e in band["ends"])


def _run_section(design, progress=None):
    """The engine on one section (the design's own omega*); a fit that misses its band
    is tried again with more rays (MORE_RAYS); the result's design and
    figures["rays_used"] say how many it took."""
    from .design import MAX_CELLS, PARAMS

    most = next(p.high for p in PARAMS if p.key == "rays")
    try:
        result = _run_once(design, progress)
    except Refusal as first:
        if first.parameter != "fit_tolerance":
            raise
        result = None
        for factor in MORE_RAYS:
            rays = design.rays * factor
            if design.steps * (rays + 1) > MAX_CELLS or rays > most:
                break
            try:
                result = _run_once(design.replace(rays=rays), progress)
                break
            except Refusal as again:
                if again.parameter != "fit_tolerance":
                    raise
        if result is None:
            raise first
    result.figures["rays_used"] = result.design.rays
    return result


def _run_once(design, progress=None):
    """The engine on one section with the design's own rays."""
    timings = {}
    stages = ("outline", "family", "envelope", "tooth_space", "fit", "check", "figures")
    clock = [time.perf_counter()]

    def done(stage):
        now = time.perf_counter()
        timings[stage] = now - clock[0]
        clock[0] = now
        if progress:
            progress((stages.index(stage) + 1) / len(stages), stage)

    outline = design.outline()
    done("outline")
    wg = wave_generator(design)
    table = TabulatedPose(wg)
    phi = np.linspace(-np.pi / 2, np.pi / 2, design.steps)
    X, Y = place(outline, table.pose(phi))
    done("family")
    period = design.pitch_angle
    skip = ENVELOPE_SKIP * design.module
    boundary = envelope.polar_boundary(X, Y, period, design.rays + 1, outline, table, phi, skip)
    # the tooth space follows the envelope above the tip circle (toothspace.tooth_space)
    tip = tip_circle(design, minor_axis_tip(outline, wg), (boundary.r[0], boundary.r[-1]))
    boundary = envelope.densify_steep(boundary, X, Y, period, outline, table, phi, skip, design.module,
                                      above=tip - 0.01 * design.module)
    done("envelope")
    built = boundary if design.extraction == "polar" else \
        boundary._replace(r=_cartesian(design, X, Y, boundary.theta))
    space = tooth_space(design, built, outline, wg, band=design.fit_tol / 2)
    if design.extraction != "polar":  # the check holds the curves against the exact envelope
        space = space._replace(r_target=tooth_space(design, boundary, outline, wg, design.fit_tol / 2).r_target)
    done("tooth_space")
    fits = _fit_all(space, design)
    parts_of = {m: profile.pieces(space, [r.curve for r in f["left"]], [r.curve for r in f["right"]], period)
                for m, f in fits.items()}
    done("fit")
    rays, r_env, phi_env, target = _junction_envelope(parts_of[design.fit_method], boundary, space, X, Y,
                                                      outline, table, phi, period, design.module)
    checks = {m: verify.check(design, parts, rays, r_env, phi_env, target, space.flank_range, design.fit_tol,
                              space.r_working) for m, parts in parts_of.items()}
    chosen = checks[design.fit_method]
    if not chosen.ok:
        hint = "choose fit_method bspline" if design.fit_method != "bspline" else \
            "lower fit_tolerance or raise rays"
        kind = "interference" if chosen.min_clearance is not None and \
            chosen.min_clearance < -chosen.penetration_limit else "unverified"
        raise Refusal("fit_method" if design.fit_method != "bspline" else "fit_tolerance",
                      f"{design.fit_method} fit refused: {chosen.reason}; {hint}", kind)
    parts = parts_of[design.fit_method]
    done("check")
    figures = meshing_figures(design, outline, phi, X, Y, boundary, space, parts, chosen)
    _refuse_no_mesh(design, figures)
    points = profile.sample(parts)
    done("figures")
    timings["total"] = sum(timings.values())
    return Result(design, outline, phi, X, Y, boundary, space, fits, checks, parts, points, figures, timings)


def _refuse_no_mesh(design, figures):
    """One line for a design whose teeth do not mesh."""
    depth = figures["meshing_depth"]
    if depth <= 0:
        raise Refusal("omega_star", f"the teeth do not mesh: meshing depth {depth * 1e3:.3f} µm <= 0 "
                      "(raise omega_star, or lower tip_clearance)", "no_mesh")
    for name, f in figures["flanks"].items():
        if not f["working_rays"]:
            raise Refusal("omega_star", f"the teeth do not mesh: no contact on the {name} flank "
                          "(the envelope never forms a working flank between the tip circle and the "
                          "lifted root: change omega_star, the tooth or the clearances)", "no_mesh")
