"""The closed-form compliances of the load analysis against the project's own
CalculiX models (cad.fem_checks: Gmsh and CalculiX decks, no FreeCAD document): the
circular spline's rim (Michell's annulus) within 10 %, a cup's tube in torsion within
1 %, the flexspline tooth within 10 % over the working flank of designs drawn over the
documented range (none of them among the designs its weights were fitted on); the
models' own sanity (a ring twice as thick is about eight times stiffer in the FEM too,
the tooth model converged in its mesh and its row)."""
import shutil

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from freecad_harmonic.core import Design, load, run_design
from freecad_harmonic.core.errors import DesignError
from freecad_harmonic.cad import fem_checks

pytestmark = pytest.mark.skipif(not (shutil.which("gmsh") and shutil.which("ccx")), reason="needs gmsh and ccx")


@pytest.fixture(scope="module")
def default():
    return run_design(Design())


@pytest.mark.once_on("1.0")
def test_rim_against_the_annulus(default):
    """The rim's give (Michell's annulus in plane stress) against CalculiX from a thin
    rim to one three times its radius across: the formula is the softer, by less than
    10 % (CalculiX's plane-stress layer of the face width bends, on a thin wide rim,
    nearer plane strain, 1 / (1 - nu^2) = 1.099 stiffer) and within 3 % on a thick one."""
    root = default.figures["circular_spline_root_radius"]
    c = fem_checks.rim_check(default.design, root)
    assert 0.0 <= c["formula"] / c["fem"] - 1 < 0.10
    for outer, within in ((60.0, 0.04), (80.0, 0.02)):
        thick = fem_checks.rim_check(default.design, root, outer_diameter=outer)
        assert abs(thick["formula"] / thick["fem"] - 1) < within, outer
    thick = fem_checks.rim_check(default.design, root, outer_diameter=2 * (root + 2 * (22.2 - root)))
    assert 5.0 < c["fem"] / thick["fem"] < 9.0  # I ~ h^3: about 8 times stiffer, less the larger radius


def test_cup_tube_in_torsion():
    c = fem_checks.tube_check(Design(body_type="cup"))
    assert c["formula"] / c["fem"] == pytest.approx(1.0, abs=0.01)
    with pytest.raises(Exception, match="body_type"):
        fem_checks.tube_check(Design())


#: the working flank the tooth formula is stated for (shares of the tooth height; the
#: loaded pairs of the built-in forms touch at 0.5 to 0.97 of it)
FLANK = (0.3, 0.95)
#: how near the root-stress formula (core.tooth_root) is held to CalculiX's root stress
#: on the same draws (docs/load.md: its errors over the designs of its fit and kept out)
ROOT_WITHIN = 0.15


@pytest.mark.once_on("0.20")
@settings(max_examples=4, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])
@given(seed=st.integers(0, 2 ** 32 - 1))
def test_the_tooth_formula_is_within_ten_percent_of_calculix(seed):
    """core.load.tooth_compliance against the CalculiX tooth model on designs drawn
    uniformly over the built-in forms, modules 0.2 to 1, Z_F 80 to 320 and rims of 0.6
    to 5 modules, at three contact heights of the working flank: within 10 %; the
    root-stress formula (core.tooth_root) at the same points within ROOT_WITHIN. (The
    seed, not the design, is what hypothesis draws: its first examples of a float range
    are its ends, and a few examples must spread over the whole range.)"""
    rng = np.random.default_rng(seed)
    form = str(rng.choice(["double_arc", "involute", "s_tooth", "tri_arc"]))
    module, z_flex = float(rng.uniform(0.2, 1.0)), int(rng.integers(40, 161)) * 2
    try:
        r = run_design(Design(module=module, z_flex=z_flex, z_circular=z_flex + 2,
                              rim_thickness=float(rng.uniform(0.6, 5.0)) * module, tooth={"form": form}))
    except DesignError:
        assume(False)
    o = r.outline
    height = np.ptp(o[:, 1])
    for c in fem_checks.tooth_checks(r.design, o, list(rng.uniform(*FLANK, 3) * height)):
        assert c["formula"] / c["fem"] == pytest.approx(1.0, abs=0.10), (form, r.design.rim, c["height_mm"])
        root = c["root_stress"]
        assert root["formula"] / root["fem"] == pytest.approx(1.0, abs=ROOT_WITHIN), (form, r.design.rim, c["height_mm"])


@pytest.mark.once_on("1.0")
def test_the_tooth_model_is_converged(default, monkeypatch):
    """The CalculiX tooth model itself: a mesh twice as fine and a row of more teeth each
    change its figure by a few per cent at most (so the 10 % above is the formula's)."""
    o = default.outline
    heights = [s * np.ptp(o[:, 1]) for s in (0.5, 0.9)]
    first = fem_checks.tooth_checks(default.design, o, heights)
    base = [c["fem"] for c in first]
    monkeypatch.setattr(fem_checks, "MESH_PER_MODULE", 2 * fem_checks.MESH_PER_MODULE)
    again = fem_checks.tooth_checks(default.design, o, heights)
    fine = [c["fem"] for c in again]
    monkeypatch.undo()
    # the root stress too: converged, and where a force pressing on the right flank puts
    # the tension, in the loaded side's root fillet (right of the tooth's axis, below the
    # contact; a force pulling the tooth would put it in the left one)
    for c, f, height in zip(first, again, heights):
        assert f["root_stress"]["fem"] / c["root_stress"]["fem"] == pytest.approx(1.0, abs=0.05)
        x, y = c["root_stress"]["at_mm"]
        assert x > 0.25 * np.ptp(o[:, 0]) and y < min(height, 0.25 * np.ptp(o[:, 1])), (x, y)
    monkeypatch.setattr(fem_checks, "TOOTH_SIDES", 2 * fem_checks.TOOTH_SIDES)
    wide = fem_checks.tooth_checks(default.design, o, heights)
    assert wide[0]["teeth"] == 2 * fem_checks.TOOTH_SIDES + 1
    for b, f, w in zip(base, fine, wide):
        assert f / b == pytest.approx(1.0, abs=0.03) and w["fem"] / b == pytest.approx(1.0, abs=0.03)


def test_a_thick_rim_gets_a_longer_row():
    """A rim of 5 m reaches TOOTH_RIM_REACH rims beyond the loaded tooth: more teeth than
    the default's, and the load lands on a node at the contact point."""
    d = run_design(Design(rim_thickness=1.0))
    c = fem_checks.tooth_check(d.design, d.outline)
    pitch = np.ptp(d.outline[:, 0])
    assert (c["teeth"] - 1) / 2 * pitch >= fem_checks.TOOTH_RIM_REACH * 1.0 > (c["teeth"] - 3) / 2 * pitch
    assert c["load_node_off_mm"] < 1e-9


@pytest.mark.once_on("1.0")
def test_the_load_command_runs_the_checks(tmp_path):
    """`load --fem-check` on the default cup: every check in report.json, each within the
    bound docs/load.md states for it (rim, tube and tooth within 10 %, the tooth also at
    every height over the loaded flank), and the rating's fatigue limit CalculiX's."""
    import json
    import os
    import subprocess
    import sys

    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    out = tmp_path / "load"
    proc = subprocess.run([sys.executable, "-m", "freecad_harmonic", "load", "--body-type", "cup", "--torque", "0:20:3", "--fem-check",
                           "--out", str(out)], cwd=root, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    report = json.loads((out / "report.json").read_text())
    checks = report["fem_checks"]
    assert set(checks) == {"rim", "tube", "tooth", "tooth_root", "tooth_flank", "fatigue", "buckling"}
    # the rating takes the FEM asked for on a built-in tooth as well
    assert report["rating"]["root_stress_from"].startswith("CalculiX")
    assert report["rating"]["limits_Nm"]["fatigue"] == pytest.approx(checks["fatigue"]["fem_Nm"], rel=1e-9)
    for name in ("rim", "tube", "tooth", "buckling"):
        assert checks[name]["formula"] / checks[name]["fem"] == pytest.approx(1.0, abs=0.10), name
    assert checks["buckling"]["rated"] == pytest.approx(report["buckling_torque_Nm"] * 1e3, rel=1e-9)
    # the root stress's closed form (core.tooth_root) within the bound its CalculiX test
    # holds it to, at the contact and over the flank, and the fatigue limit with it
    root = checks["tooth_root"]
    assert root["formula"] / root["fem"] == pytest.approx(1.0, abs=ROOT_WITHIN)
    assert np.allclose(checks["tooth_flank"]["root_stress_formula_over_fem"], 1.0, atol=ROOT_WITHIN)
    assert checks["fatigue"]["formula_Nm"] / checks["fatigue"]["fem_Nm"] == pytest.approx(1.0, abs=ROOT_WITHIN)
    flank = checks["tooth_flank"]
    assert len(flank["fem"]) == 5 and np.allclose(flank["formula_over_fem"], 1.0, atol=0.10)
    assert np.allclose(np.array(flank["formula"]) / flank["fem"], flank["formula_over_fem"], rtol=1e-12)


def test_a_custom_tooths_fatigue_limit_comes_from_calculix(tmp_path):
    """`load --fem-check` on a custom tooth (the straight example): the closed form cannot
    vouch for its root stress, so the rating takes CalculiX's, and its fatigue limit is
    the FEM check's own."""
    import json
    import os
    import subprocess
    import sys

    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    out = tmp_path / "load"
    proc = subprocess.run([sys.executable, "-m", "freecad_harmonic", "load", "--config",
                           os.path.join(root, "docs", "examples", "straight.json"), "--torque", "0:20:3", "--fem-check",
                           "--out", str(out)], cwd=root, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    report = json.loads((out / "report.json").read_text())
    rating = report["rating"]
    assert "fatigue" not in rating["unchecked"] and rating["root_stress_from"].startswith("CalculiX")
    assert rating["limits_Nm"]["fatigue"] == pytest.approx(report["fem_checks"]["fatigue"]["fem_Nm"], rel=1e-9)


@pytest.mark.once_on("0.20")
def test_the_buckling_formula_against_calculix_and_its_short_tube_limit():
    """The tube's linear buckling torque by CalculiX's shell model against the classical
    thin-tube formula (Batdorf's moderately long cylinder, gamma = 1): within 2 % on the
    default cup and on a longer, thinner one (Z = L^2 / (r t) sqrt(1 - nu^2) of 160 and 360),
    and below CalculiX on a short one (Z 35), where the clamped ends stiffen the tube and
    the formula, stated for moderately long tubes, is the safe side (docs/load.md)."""
    for kw in ({}, {"body_length": 40.0, "wall_thickness": 0.22}):
        c = fem_checks.buckling_check(Design(body_type="cup", **kw))
        assert c["formula"] / c["fem"] == pytest.approx(1.0, abs=0.02), kw
        assert c["rated"] == pytest.approx(c["formula"] * load.GAMMA_TORSION ** 0.75, rel=1e-12)
    short = fem_checks.buckling_check(Design(body_type="cup", body_length=12.0, wall_thickness=0.2))
    assert 0.8 < short["formula"] / short["fem"] < 0.95
    with pytest.raises(DesignError, match="body_type"):
        fem_checks.buckling_check(Design())


def test_fem_results_are_cached_per_model(default, monkeypatch, tmp_path):
    """A second identical check reads Gmsh's mesh and CalculiX's result from the cache
    (no program runs) and gives the same figure; a changed model runs them again."""
    from freecad_harmonic.cad import programs

    monkeypatch.setenv(fem_checks.CACHE_ENV, str(tmp_path / "cache"))
    root = default.figures["circular_spline_root_radius"]
    first = fem_checks.rim_check(default.design, root)
    ran = []
    real = programs.run
    monkeypatch.setattr(programs, "run", lambda args, *rest, **kw: ran.append(args[0]) or real(args, *rest, **kw))
    again = fem_checks.rim_check(default.design, root)
    assert ran == [] and again["fem"] == first["fem"]
    other = fem_checks.rim_check(default.design, root, outer_diameter=2 * root + 6.0)
    assert len(ran) == 2 and other["fem"] < first["fem"]  # a thicker rim: a new mesh, a new solve
    monkeypatch.setenv(fem_checks.CACHE_ENV, "")
    fem_checks.rim_check(default.design, root)
    assert len(ran) == 4  # no cache: both programs run


def test_the_weight_fit_recovers_known_weights():
    """tools/fit_tooth.py's minimax fit: FEM figures made from known weights (and the
    same figures 5 % off at one point) give those weights back, and the largest error
    it reports is the one its weights leave."""
    import importlib.util
    import os

    path = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "tools",
                        "fit_tooth.py")
    spec = importlib.util.spec_from_file_location("fit_tooth", path)
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    rng = np.random.default_rng(7)
    terms = rng.uniform(0.1, 1.0, (60, 5)) * 1e-6
    known = np.array([0.8, 0.5, 1.4, 1.0, 1.4])
    weights, worst = tool.minimax(terms, terms @ known)
    assert np.allclose(weights, known, rtol=1e-6) and worst == pytest.approx(0.0, abs=1e-9)
    off = terms @ known
    off[3] *= 1.05
    weights, worst = tool.minimax(terms, off)
    assert 0 < worst < 0.05
    assert np.max(np.abs(terms @ weights / off - 1)) == pytest.approx(worst, rel=1e-6)
