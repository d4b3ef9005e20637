"""The verdict of a design: findings from measured figures, each held to a stated
threshold, and an overall good / warnings / fails.

Every finding names the figure (:mod:`.figures`), its value, the threshold and the
rule. The figures come from the check of the final curves (:mod:`.verify`), never
from the samples that built them.

Findings (h = flexspline tooth height, m = module, Z_F = flexspline teeth):

- ``interference`` (fails): the true minimum clearance between the final curves and
  the flexspline tooth at any wave-generator angle is below ``min_clearance`` (0 m:
  any penetration); a refusal of kind ``interference`` (the check found the tooth
  inside the curves, or the tooth is too wide for the pitch).
- ``interference_within_tolerance`` (warning): with the default threshold, a
  penetration smaller than the profile tolerance (figures["workshop"]): interference
  no workshop could measure; a larger one is ``interference``.
- ``no_mesh`` (fails): meshing depth <= 0 or a flank without contact (the engine
  refuses those designs; the refusal is the finding).
- ``unverified`` (fails): the engine could not vouch for the curves (they leave their
  band); ``invalid`` (fails): the design itself is not allowed (a study value out of
  range, a tooth form that cannot be built).
- ``jumping_risk`` (warning): meshing depth below ``depth_min`` h (0.5 h), or the
  largest meshing-out gap above ``gap_max`` h (0.1 h). Under load the flexspline
  tooth climbs the circular-spline flank (ratcheting) more easily the shallower the
  engagement at the major axis and the looser the tooth before it disengages.
- ``tip_interference_risk`` (warning): tip clearance at the minor axis below
  ``tip_clearance_min`` m (0.1 m): the circular-spline tips pass the flexspline tips
  there with less room than manufacturing error and the wave generator's bearing
  play take.
- ``small_contact_zone`` (warning): tooth pairs in contact (the weaker flank's, both
  waves) below ``contact_share_min`` Z_F (0.1 Z_F). Strain wave gears are sold on a
  large share of their teeth in mesh (manufacturers quote up to about 30 %); below a
  tenth the load is carried by few teeth.

- omega* band: with ``omega_band`` (default 2 %, the wave generator's tolerance) the
  ring's flexspline is also meshed at omega* (1 -+ band) with the circular spline as
  built (pipeline._band); jumping risk, tip interference and the contact zone are
  judged on the worst of the three, a refusal at an end of the band (no wave
  generator of that omega*) is the finding ``omega_band`` (warning), and teeth that
  come into the built circular spline by more than the profile tolerance at an end
  are ``omega_band_interference`` (warning: less is within what the workshop makes).
- ``edge_contact`` (warning): a corner of the tooth (the outline turns by more than
  10 deg there) is what touches the circular spline over some wave-generator angles
  (its trochoid traces the flank): those pairs are reported apart
  (figures["workshop"]) and the contact zone is judged on the flank pairs alone.
- ``edge_loading`` and ``uneven_contact`` (warnings, cup or hat): sections covering
  more than a quarter of the face width without contact; a section with fewer than
  half the tooth pairs of the best.
- ``neutral_layer_mismatch`` (warning): with ``neutral_layer`` "offset" the rim of
  the body that is built cannot put its middle at the e the kinematics uses (a rim
  was given, or none fits: e below the tooth roots); the value is e - e_body.

The default thresholds are this project's engineering choices, stated here and in
docs/studies.md with their reasons, not values from a standard; every one can be changed
(``thresholds`` in the design JSON, ``--threshold KEY=VALUE``).
"""
from collections import namedtuple

import numpy as np

from .coning import EVEN_SHARE
from .errors import DesignError, Refusal
from .params import Param, check_all

THRESHOLDS = [
    Param("min_clearance", 0.0, "m", "interference when the true minimum clearance is below this", low=-0.01,
          high=1.0),
    Param("depth_min", 0.5, "h", "jumping risk when the meshing depth is below this", low=0.0, high=2.0),
    Param("gap_max", 0.1, "h", "jumping risk when the largest meshing-out gap is above this", low=0.0, high=2.0),
    Param("tip_clearance_min", 0.1, "m", "tip-interference risk when the tip clearance at the minor axis is "
          "below this", low=0.0, high=2.0),
    Param("contact_share_min", 0.1, "Z_F", "small contact zone when fewer tooth pairs than this share of Z_F are "
          "in contact", low=0.0, high=1.0),
]

#: overall verdicts, best first
GOOD, WARNINGS, FAILS = "good", "warnings", "fails"

Finding = namedtuple("Finding", "name severity figure value threshold unit rule text")
"""One finding: ``name`` (interference, no_mesh, ...), ``severity`` ("fail" or
"warning"), the ``figure`` it was measured on, its ``value`` and ``threshold`` in
``unit``, the ``rule`` that fired (``value < threshold``) and one line of text."""

Verdict = namedtuple("Verdict", "overall findings")


def thresholds(values=None):
    """The thresholds dict (defaults filled in); DesignError("thresholds.KEY") names a bad one."""
    if values is None:
        values = {}
    if not isinstance(values, dict):
        raise DesignError("thresholds", "must be an object like {\"depth_min\": 0.5}")
    return check_all(THRESHOLDS, values, "thresholds.")


def assess(design, figures, limits=None):
    """The verdict of an accepted design from its figures (mm) and the thresholds."""
    t = thresholds(limits)
    m, h, z = design.module, figures["flexspline_tooth_height"], design.z_flex
    out = []

    def held(name, severity, figure, value, limit, unit, scale, what, sign="<"):
        """A finding when ``value sign limit`` (sign "<" or ">")."""
        if value < limit if sign == "<" else value > limit:
            out.append(Finding(name, severity, figure, value / scale, limit / scale, unit, f"value {sign} threshold",
                               f"{what}: {figure} {value / scale:.4g} {unit} {sign} {limit / scale:.4g} {unit}"))

    shop = figures.get("workshop") or {}
    tol = shop.get("profile_tolerance")
    c = figures["min_clearance"]
    if tol is not None and t["min_clearance"] <= 0 and -tol <= c < t["min_clearance"] * m:
        out.append(Finding("interference_within_tolerance", "warning", "min_clearance", c * 1e3, -tol * 1e3, "µm",
                           "-tolerance <= value < threshold", f"interference within tolerance: the tooth penetrates "
                           f"the final curves by {-c * 1e3:.4g} µm, less than the profile tolerance "
                           f"{tol * 1e3:.4g} µm (the workshop's own error is larger)"))
    else:
        held("interference", "fail", "min_clearance", c, t["min_clearance"] * m, "µm", 1e-3, "interference")
    band = figures.get("band") or {}
    worst = band.get("worst") or {}
    where = f" (worst over omega* {band['ends'][0]['omega_star']:.4g}..{band['ends'][-1]['omega_star']:.4g})" \
        if band else ""

    def banded(key):
        """The figure's worst over the nominal design and the omega* band's ends."""
        values = [figures[key]] + ([worst[key]] if worst.get(key) is not None else [])
        return min(values)

    held("jumping_risk", "warning", "meshing_depth", banded("meshing_depth"), t["depth_min"] * h, "µm", 1e-3,
         f"jumping risk (meshing depth below {t['depth_min']:g} h, h = {h * 1e3:.4g} µm){where}")
    held("jumping_risk", "warning", "max_meshing_out_gap", figures["max_meshing_out_gap"], t["gap_max"] * h,
         "µm", 1e-3, f"jumping risk (meshing-out gap above {t['gap_max']:g} h, h = {h * 1e3:.4g} µm)", ">")
    held("tip_interference_risk", "warning", "tip_clearance_minor", banded("tip_clearance_minor"),
         t["tip_clearance_min"] * m, "µm", 1e-3, f"tip-interference risk at the minor axis "
         f"(below {t['tip_clearance_min']:g} m){where}")
    pairs = banded("teeth_in_contact")
    if shop.get("flank_contact_pairs") is not None and shop["edge_contact_pairs"] > 0:
        pairs = min(pairs, shop["flank_contact_pairs"])  # a corner's trochoid is not flank contact
    held("small_contact_zone", "warning", "teeth_in_contact", pairs,
         t["contact_share_min"] * z, "pairs", 1.0, f"small contact zone (fewer than {t['contact_share_min']:g} Z_F "
         f"tooth pairs on the flanks){where}")
    ends = [e for e in band.get("ends", ()) if e.get("min_clearance") is not None]
    if ends and tol is not None:
        end = min(ends, key=lambda e: e["min_clearance"])
        if end["min_clearance"] < -tol:
            into = -end["min_clearance"]
            out.append(Finding("omega_band_interference", "warning", "min_clearance", -into * 1e3, -tol * 1e3, "µm",
                               "band value < -tolerance", f"interference in the wave generator's tolerance band: "
                               f"at omega* {end['omega_star']:.4g} the flexspline teeth come {into * 1e3:.4g} µm "
                               f"into the circular spline as built, more than the profile tolerance "
                               f"{tol * 1e3:.4g} µm (add backlash of at least {into * 1e3:.2g} µm, or hold "
                               f"the wave generator closer: omega_band)"))
    if band.get("refused"):
        out.append(Finding("omega_band", "warning", "omega_star", None, band["band"], "", "refused in the band",
                           f"the wave generator's tolerance band (omega* -+{band['band']:.0%}) is not safe: "
                           f"{band['refused']}"))
    if shop.get("edge_contact_pairs", 0) > 0:
        out.append(Finding("edge_contact", "warning", "edge_contact_pairs", shop["edge_contact_pairs"], 0.0, "pairs",
                           "value > threshold", f"edge contact: a corner of the tooth traces the circular spline "
                           f"(trochoid contact) for {shop['edge_contact_pairs']:.3g} tooth pairs; the flanks carry "
                           f"{shop['flank_contact_pairs']:.3g}"))
    rows = figures.get("sections") or []
    if rows:
        _sections(design, rows, out)
    n = design.neutral
    if n.mismatch:
        wall = "rim" if design.body_type == "ring" else "tube wall"
        where = "below" if n.mismatch < 0 else "above"
        fix = ("no rim can put its middle there (the root circle lies "
               f"{(n.root_depth - n.e) * 1e3:.4g} µm below it): set neutral_layer to body"
               if n.e <= n.root_depth else "set neutral_layer to body, or rim_thickness 0 to make the rim match")
        out.append(Finding("neutral_layer_mismatch", "warning", "neutral_mismatch", n.mismatch * 1e3, 0.0, "µm",
                           "value != 0", f"neutral layer mismatch: the body's neutral layer (the middle of its "
                           f"{wall}) lies {abs(n.mismatch) * 1e3:.4g} µm {where} the e = {n.e:.4g} mm the kinematics "
                           f"uses (body: e = {n.body_e:.4g} mm): the drive as built does not move as computed; {fix}"))
    return Verdict(overall(out), out)


def _sections(design, rows, out):
    """Findings of a cup's or hat's sections: edge loading (sections covering more
    than a quarter of the face width without contact) and uneven contact (a section
    with fewer than half the tooth pairs of the best)."""
    z = np.array([r["z"] for r in rows])
    share = np.gradient(z) / max(z[-1] - z[0], 1e-300) if len(z) > 1 else np.ones(1)
    share[[0, -1]] *= 0.5 if len(z) > 1 else 1.0
    idle = float(sum(s for s, r in zip(share, rows) if r["teeth_in_contact"] <= 0))
    if idle > 0.25:
        out.append(Finding("edge_loading", "warning", "sections", idle, 0.25, "of b", "value > threshold",
                           f"edge loading: sections covering {idle:.0%} of the face width carry no contact "
                           "(> 25 %)"))
    pairs = [r["teeth_in_contact"] for r in rows]
    weak = int(np.argmin(pairs))
    if pairs[weak] < EVEN_SHARE * max(pairs):
        out.append(Finding("uneven_contact", "warning", "teeth_in_contact", pairs[weak], EVEN_SHARE * max(pairs), "pairs",
                           "value < threshold", f"uneven contact across the face width: section {weak} has "
                           f"{pairs[weak]:.3g} tooth pairs in contact, less than half the best section's "
                           f"{max(pairs):.3g}"))


def refused(error):
    """The verdict of a design the engine refused (or that is not allowed): fails,
    with one finding from the refusal."""
    name = error.finding if isinstance(error, Refusal) else "invalid"
    text = {"no_mesh": "no mesh", "interference": "interference", "unverified": "not vouched for",
            "invalid": "invalid design"}[name]
    return Verdict(FAILS, [Finding(name, "fail", error.parameter, None, None, "", "refused",
                                   f"{text}: {error}")])


def overall(findings):
    if any(f.severity == "fail" for f in findings):
        return FAILS
    return WARNINGS if findings else GOOD


def as_dict(verdict):
    """JSON form: {"overall": ..., "findings": [{name, severity, figure, value, ...}]}."""
    return {"overall": verdict.overall, "findings": [f._asdict() for f in verdict.findings]}


def summary(verdict):
    """One line: the overall verdict and the findings' names."""
    if not verdict.findings:
        return GOOD
    names = ", ".join(dict.fromkeys(f.name.replace("_", " ") for f in verdict.findings))
    return f"{verdict.overall}: {names}"
