"""Verdicts that know the workshop: the ISO 1328-1 profile tolerance, the pairs within
1, 2 and 5 tolerances, a tooth corner's contact apart, the omega* band, and a
penetration smaller than the tolerance as its own finding."""
import copy
import math

import numpy as np
import pytest

from freecad_harmonic.core import Design, run_design
from freecad_harmonic.core import verdict, workshop
from freecad_harmonic.core.kinematics import wave_generator

from . import brute

STRAIGHT = [[-0.30, -0.18], [-0.20, -0.18], [-0.09, 0.16], [0.09, 0.16], [0.20, -0.18], [0.30, -0.18]]


@pytest.fixture(scope="module")
def default():
    return run_design(Design())


def test_iso1328_profile_form_tolerance():
    # ISO 1328-1:1995: f_f_alpha = (2.5 sqrt(m) + 0.17 sqrt(d) + 0.5) at grade 5, x sqrt(2) per grade
    assert workshop.iso1328_profile_form(2.0, 100.0, 5) == pytest.approx(2.5 * 1.41421356 + 0.17 * 10 + 0.5, rel=1e-8)
    assert workshop.iso1328_profile_form(2.0, 100.0, 7) == pytest.approx(2 * workshop.iso1328_profile_form(2.0, 100, 5))
    d = Design(module=0.5, z_flex=100, z_circular=102, accuracy_grade=6)
    assert workshop.tolerance(d) == pytest.approx(1e-3 * (2.5 * math.sqrt(0.5) + 0.17 * math.sqrt(50) + 0.5)
                                                  * math.sqrt(2), rel=1e-12)
    assert workshop.tolerance(Design(profile_tolerance=0.004)) == 0.004


def test_pairs_within_tolerances_grow_with_the_tolerance(default):
    w = default.figures["workshop"]
    counts = [w[f"pairs_within_{k}_tolerance"] for k in workshop.WITHIN]
    assert w["flank_contact_pairs"] <= counts[0] <= counts[1] <= counts[2] <= 2 * default.design.z_flex / 2
    assert w["edge_contact_pairs"] == 0 and w["flank_contact_pairs"] > 0.1 * default.design.z_flex
    # a tolerance of 20 um takes in more teeth than 2.7 um
    wide = run_design(Design(profile_tolerance=0.02)).figures["workshop"]
    assert wide["pairs_within_1_tolerance"] > w["pairs_within_1_tolerance"]


def test_a_sharp_tooth_touches_with_its_corners_and_the_verdict_says_so():
    res = run_design(Design.from_dict({"tooth": {"form": "custom", "points": STRAIGHT}}))
    w = res.figures["workshop"]
    assert w["edge_contact_pairs"] > 10 and w["flank_contact_pairs"] == 0
    names = {f.name for f in res.verdict().findings}
    assert {"edge_contact", "small_contact_zone"} <= names


def test_corners_are_where_the_outline_turns():
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [2.0, 1.0]])
    assert workshop.corners(square).tolist() == [False, True, True, False]
    arc = np.column_stack([np.cos(np.linspace(0, 1, 50)), np.sin(np.linspace(0, 1, 50))])
    assert not workshop.corners(arc).any()  # 1.2 deg per vertex


@pytest.mark.parametrize("keys", [{}, {"tooth": {"form": "involute"}}])
def test_the_band_ends_mesh_with_the_circular_spline_as_built(default, keys):
    """Each end of the omega* band is the flexspline at omega* (1 -+ 2 %) against the
    nominal circular spline (not one made for that omega*): its interference is a brute
    force's (to the sampling of phi and of the curves), its meshing depth and minor-axis
    tip clearance are the tooth's own radii at phi = 0 and +-90 deg against the built tip
    circle, and the worst are the ends' worst."""
    res = default if not keys else run_design(Design(**keys))
    band, d = res.figures["band"], res.design
    r_tip = res.space.r_tip
    for end, factor in zip(band["ends"], (0.98, 1.02)):
        assert end["omega_star"] == pytest.approx(factor * d.omega_star, rel=1e-12) and end["refused"] is None
        depth = brute.band_penetration(res, end["omega_star"])
        assert depth > 0 and end["min_clearance"] < 0  # both ends come into the built spline (docs/studies.md)
        # the brute force samples phi (below by at most 2e-4 m); both sample the final
        # curves within 1e-6 m (either may be above by that)
        assert -end["min_clearance"] - 2e-4 * d.module <= depth <= -end["min_clearance"] + 2e-6 * d.module
        x, y = brute.tooth_in_cs_frame(np.asarray(res.outline), wave_generator(d.replace(omega_star=end["omega_star"])),
                                       np.array([0.0, np.pi / 2, -np.pi / 2]))
        radius = np.hypot(x, y).max(axis=1)
        assert end["meshing_depth"] == pytest.approx(radius[0] - r_tip, abs=1e-9)
        assert end["tip_clearance_minor"] == pytest.approx(r_tip - max(radius[1], radius[2]), abs=1e-9)
    # a larger deflection reaches deeper into the tip circle as built
    lo, hi = band["ends"]
    assert lo["meshing_depth"] < res.figures["meshing_depth"] < hi["meshing_depth"]
    for key in ("teeth_in_contact", "meshing_depth", "min_clearance", "tip_clearance_minor"):
        assert band["worst"][key] == min(e[key] for e in band["ends"])
    assert "band" not in run_design(Design(**keys, omega_band=0.0)).figures


def test_an_interference_in_the_band_beyond_the_tolerance_is_a_warning(default):
    """The band's interference is judged against the profile tolerance: within it no
    finding (the default: 2.3 um against 2.7 um), beyond it a warning naming the end."""
    tol = default.figures["workshop"]["profile_tolerance"]
    assert -default.figures["band"]["worst"]["min_clearance"] < tol
    assert "omega_band_interference" not in {x.name for x in default.verdict().findings}
    f = copy.deepcopy(default.figures)
    f["band"]["ends"][1]["min_clearance"] = -1.5 * tol
    found = [x for x in verdict.assess(default.design, f).findings if x.name == "omega_band_interference"]
    assert len(found) == 1 and found[0].severity == "warning" and "1.02" in found[0].text
    assert verdict.assess(default.design, f).overall == verdict.WARNINGS


def test_a_penetration_within_the_tolerance_is_its_own_finding(default):
    f = dict(default.figures)
    tol = f["workshop"]["profile_tolerance"]
    f["min_clearance"] = -0.5 * tol
    names = [x.name for x in verdict.assess(default.design, f).findings]
    assert names == ["interference_within_tolerance"]
    assert verdict.assess(default.design, f).overall == verdict.WARNINGS
    f["min_clearance"] = -1.5 * tol
    assert verdict.assess(default.design, f).overall == verdict.FAILS


def test_the_figures_after_the_section_are_the_same_side_by_side(monkeypatch):
    """The workshop figures and the omega* band's ends, run in threads beside each other,
    are those of one after another, bitwise."""
    import json

    from freecad_harmonic.core import parallel, pipeline

    monkeypatch.setattr(parallel, "spare_cores", lambda: 2)  # threads whatever the machine's load
    for design in (Design(), Design(omega_band=0.2, tooth={"form": "involute"})):
        runs = []
        for workers in (1, 3):
            monkeypatch.setattr(pipeline, "SIDE_BY_SIDE", workers)
            f = run_design(design).figures
            runs.append(json.dumps({k: f[k] for k in ("workshop", "band")}, sort_keys=True, default=str))
        assert runs[0] == runs[1]
