"""Loaded tooth contact (core.load): the moment balance, no pair in tension, equal
gaps sharing equally, a single pair's own compliance, the twist rising with the
torque, and the exact solution against a bisection of the moment (hypothesis)."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from freecad_harmonic.core import Design, DesignError, clearance, coning, load, run_design

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _pairs(gap, arm):
    n = len(gap)
    return load.Pairs(np.zeros(n), np.asarray(gap, float), np.asarray(arm, float), np.zeros(n), np.zeros(n))


@pytest.fixture(scope="module")
def default_curve():
    r = run_design(Design())
    return r, load.torque_curve(r.design, r.outline, coning.working_curves(r), np.linspace(0, 60000, 13))


def test_moment_balance_and_no_tension_at_every_torque(default_curve):
    _, curve = default_curve
    for c in curve:
        assert np.all(c.forces >= 0)
        assert np.sum(c.forces * c.pairs.arm) == pytest.approx(c.torque, rel=1e-9, abs=1e-9)
    twists = [c.twist for c in curve]
    assert all(b > a for a, b in zip(twists, twists[1:]))  # the twist rises with the torque
    loaded = [c.loaded for c in curve]
    assert loaded[0] == 0 and all(b >= a for a, b in zip(loaded, loaded[1:]))


def test_equal_gaps_share_equally():
    pairs = _pairs([1e-4] * 5, [20.0] * 5)
    theta, forces = load.solve(pairs, np.full(5, 2e-6), 1000.0)
    assert np.allclose(forces, 1000.0 / (5 * 20.0), rtol=1e-12)
    assert theta == pytest.approx((1e-4 + 2e-6 * forces[0]) / 20.0, rel=1e-12)


def test_a_single_pair_gives_its_own_compliance():
    pairs = _pairs([3e-4, 1.0], [19.0, 19.0])  # the second never closes at this torque
    theta, forces = load.solve(pairs, np.array([4e-6, 4e-6]), 500.0)
    f = 500.0 / 19.0
    assert forces[0] == pytest.approx(f, rel=1e-12) and forces[1] == 0.0
    assert theta == pytest.approx((3e-4 + 4e-6 * f) / 19.0, rel=1e-12)  # the twist through its own spring


@settings(max_examples=60, deadline=None, derandomize=True, database=None)
@given(st.lists(st.tuples(st.floats(0, 5e-3), st.floats(1.0, 50.0), st.floats(1e-7, 1e-4)), min_size=1,
                max_size=40), st.floats(1.0, 1e6))
def test_the_exact_solution_against_a_bisection_of_the_moment(rows, torque):
    gap, arm, comp = (np.array(v) for v in zip(*rows))
    pairs = _pairs(gap, arm)
    theta, forces = load.solve(pairs, comp, torque)

    def moment(t):
        return np.sum(np.maximum(arm * t - gap, 0.0) / comp * arm)

    lo, hi = 0.0, 1.0
    while moment(hi) < torque:
        hi *= 2
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if moment(mid) < torque else (lo, mid)
    assert theta == pytest.approx(0.5 * (lo + hi), rel=1e-9)
    assert np.sum(forces * arm) == pytest.approx(torque, rel=1e-9)


def test_a_cup_adds_the_tubes_torsion_and_has_a_buckling_torque():
    d = Design(body_type="cup")
    g = 210000.0 / 2.6
    assert load.tube_compliance(d) == pytest.approx(d.length / (g * 2 * np.pi * d.r_m ** 3 * d.wall), rel=1e-12)
    assert load.tube_compliance(Design()) == 0.0 and load.buckling_torque(Design()) is None
    # T_cr ~ r^2 t (t / r)^(5/4) (r / L)^(1/2) = t^(9/4) r^(5/4) / L^(1/2); the wall also moves r_m
    thin = Design(body_type="cup", wall_thickness=d.wall / 2)
    ratio = load.buckling_torque(thin) / load.buckling_torque(d)
    assert ratio == pytest.approx(2 ** -2.25 * (thin.r_m / d.r_m) ** 1.25, rel=1e-9)


def test_load_command_writes_forces_that_balance(tmp_path):
    out = tmp_path / "load"
    proc = subprocess.run([sys.executable, "-m", "freecad_harmonic", "load", "--torque", "0:20:3", "--out", str(out)],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    report = json.loads((out / "report.json").read_text())
    pairs = report["pairs"]
    arm, gap, comp = (np.array(pairs[k]) for k in ("lever_arm_mm", "gap_mm", "compliance_mm_per_N"))
    for row in report["torques"][1:]:
        forces = np.array(row["forces_N"])
        assert np.sum(forces * arm) == pytest.approx(row["torque_Nm"] * 1e3, rel=1e-9)
        # each force from the exported pair and the mesh twist, as a reader would check it
        expected = np.maximum(arm * row["mesh_twist_rad"] - gap, 0.0) / comp
        assert np.allclose(forces, expected, rtol=1e-9, atol=1e-9 * forces.max())
        assert row["twist_arcsec"] == pytest.approx(np.degrees(row["twist_rad"]) * 3600, rel=1e-12)
        assert row["twist_rad"] >= row["mesh_twist_rad"] > 0
    assert (out / "load.png").stat().st_size > 20000
    for bad in ("0:20", "0:nan:3", "5:1:3", "0:20:1.5"):
        proc = subprocess.run([sys.executable, "-m", "freecad_harmonic", "load", "--torque", bad, "--out",
                               str(tmp_path / "x")], cwd=ROOT, capture_output=True, text=True, timeout=300)
        assert proc.returncode == 2 and proc.stderr.startswith("error: torque") and "Traceback" not in proc.stderr
        assert len(proc.stderr.strip().splitlines()) == 1


def test_no_contact_is_one_line():
    with pytest.raises(DesignError, match="torque"):
        load.solve(_pairs([1e-3], [0.0]), np.array([1e-6]), 10.0)


def test_the_rim_as_a_layer_tends_to_its_two_limits():
    """load.layer_factor F(h / s_f) against its two limits, computed here by scipy's quad
    (not the module's trapezoid): F -> 1 for a rim much deeper than the root section (the
    half-plane), and for a thin rim F -> the thin layer's Winkler foundation of the
    constrained modulus, whose kernel is 4 t (kappa - 1) / (kappa + 1)^2 (t = k h):
    F ~ (2 h / s_f) 4 (kappa - 1) / (kappa + 1)^2 int g u du / int g du."""
    from scipy.integrate import quad

    nu = load.STEEL[1]
    kappa = (3 - nu) / (1 + nu)

    def g(u):
        return (np.sin(u) - u * np.cos(u)) ** 2 / u ** 5

    whole = sum(quad(g, a, a + 1.0, limit=200)[0] for a in np.arange(0.0, 2000.0, 1.0)) + 1 / (4 * 2000.0 ** 2)
    moment = sum(quad(lambda u: g(u) * u, a, a + 1.0, limit=200)[0] for a in np.arange(0.0, 2000.0, 1.0)) + 1 / 4000

    for root in (0.2, 1.0, 7.0):  # F depends on h / s_f only
        assert load.layer_factor(30 * root, root) == pytest.approx(1.0, abs=2e-3)
        assert load.layer_factor(100 * root, root) == pytest.approx(1.0, abs=3e-4)
        h = 1e-3 * root
        thin = (2 * h / root) * 4 * (kappa - 1) / (kappa + 1) ** 2 * moment / whole
        assert load.layer_factor(h, root) == pytest.approx(thin, rel=0.01)
    ratios = np.linspace(0.01, 5.0, 60)
    values = [load.layer_factor(r, 1.0) for r in ratios]
    assert np.all(np.diff(values) > 0) and 0 < values[0] < values[-1] < 1  # a deeper rim is softer
    assert load.layer_factor(None, 1.0) == 1.0


def test_a_thinner_rim_makes_the_flexspline_tooth_stiffer():
    """The flexspline's tooth compliance with its rim as the layer under its root: a
    thinner rim turns and slides the root less; the beam's own terms (bending, shear,
    compression) do not depend on the rim, and the rim's two terms do not exceed their
    values on a deep layer."""
    d = Design()
    o = d.outline()
    y, alpha = 0.5 * (o[:, 1].max() - o[:, 1].min()), 0.3
    deep, rimmed, thin = (load.tooth_terms(d, y, alpha, o, depth=h) for h in (None, d.rim, 0.1 * d.module))
    beam = [0, 1, 4]  # bending, shear, compression
    assert np.allclose(deep[beam], thin[beam], rtol=1e-12) and np.allclose(rimmed[beam], thin[beam], rtol=1e-12)
    for term in (2, 3):  # the root's turn and slide
        assert 0 < thin[term] < rimmed[term] < deep[term]
    weights = np.asarray(load.TOOTH_FIT)
    assert load.tooth_compliance(d, y, alpha, o, depth=d.rim) == pytest.approx(rimmed @ weights, rel=1e-12)


def test_the_root_slide_grows_as_the_log_of_a_deep_layer():
    """load.slide_factor S(h / a) against scipy's quad of the same integral (not the
    module's trapezoid), and its deep-layer limit derived by hand: for h >> a the
    kernel is 1 above u ~ a / h and vanishes below it, while J0(u)^2 ~ 1 there, so
    S(2 h) - S(h) -> int du / u over one octave = ln 2. S grows with h at every depth."""
    from scipy.integrate import quad
    from scipy.special import j0

    nu = load.STEEL[1]
    kappa = (3 - nu) / (1 + nu)

    def by_quad(h, a):
        f = lambda u: j0(u) ** 2 * load._slide_kernel(u * h / a, kappa) / u  # noqa: E731
        edges = np.r_[0.0, np.geomspace(1e-3, 2000.0, 400)]
        return sum(quad(f, lo, hi, limit=200)[0] for lo, hi in zip(edges[:-1], edges[1:])) + 1 / (np.pi * 2000.0)

    for ratio in (0.3, 1.0, 4.0):
        assert load.slide_factor(ratio * 1.0, 2.0) == pytest.approx(by_quad(ratio, 1.0), rel=2e-3)
    for a in (0.1, 1.0):  # S depends on h / a only
        step = load.slide_factor(200 * a, 2 * a) - load.slide_factor(100 * a, 2 * a)
        assert step == pytest.approx(np.log(2.0), rel=0.01)
    values = [load.slide_factor(r, 2.0) for r in np.linspace(0.05, 10.0, 40)]
    assert np.all(np.diff(values) > 0) and values[0] > 0


@pytest.mark.parametrize("torque, split", [(30000.0, False), (-30000.0, False), (30000.0, True)])
def test_the_transmission_error_searches_the_positions_together_as_one_by_one(default_curve, monkeypatch,
                                                                              torque, split):
    """transmission_error finds the pairs of several progresses in one search
    (meshes_over, in chunks of TOGETHER, side by side in threads): the twist at each is
    the one torque_curve gives there alone, both flanks, one section or two; the chunks
    one after another give it bitwise."""
    r, _ = default_curve
    d = r.design
    curves = coning.working_curves(r)
    sections = [load.Section(d, r.outline, d.face_width / 2)] * 2 if split else None
    from freecad_harmonic.core import parallel
    monkeypatch.setattr(load, "TOGETHER", 3)  # 7 positions: chunks of 3, 3 and 1
    monkeypatch.setattr(parallel, "spare_cores", lambda: 2)  # side by side whatever the machine's load
    progress, twist = load.transmission_error(d, r.outline, curves, torque, count=7, sections=sections)
    alone = [load.torque_curve(d, r.outline, curves, [torque], s, sections)[0].twist for s in progress]
    assert np.allclose(twist, alone, rtol=1e-12, atol=0)
    monkeypatch.setattr(parallel, "workers", lambda count, most=None: 1)
    assert np.array_equal(load.transmission_error(d, r.outline, curves, torque, count=7, sections=sections)[1], twist)


def test_a_section_split_in_two_equal_halves_changes_nothing(default_curve):
    """The ring as two identical sections of half its face width each: the same twist and
    the same force on every tooth as the ring in one piece (the halves act in parallel)."""
    r, curve = default_curve
    d = r.design
    halves = [load.Section(d, r.outline, d.face_width / 2)] * 2
    curves = coning.working_curves(r)
    split = load.torque_curve(d, r.outline, curves, [c.torque for c in curve], 0.0, halves)
    for whole, two in zip(curve, split):
        assert len(two.forces) == 2 * d.z_flex
        assert two.twist == pytest.approx(whole.twist, rel=1e-9, abs=1e-15)
        assert np.allclose(load.per_tooth(two.pairs, two.forces), whole.forces, rtol=1e-9, atol=1e-9)
        assert two.loaded == whole.loaded and two.max_force == pytest.approx(whole.max_force, rel=1e-9, abs=1e-12)


def test_a_cup_is_loaded_over_the_sections_it_is_built_of():
    """A cup of 3 sections: the sections' widths fill the face width (trapezoid shares),
    each section's pairs come from its own design and outline as built, the moment
    balances over all of them, none is in tension, and every force follows the one twist."""
    r = run_design(Design(body_type="cup", sections=3))
    d = r.design
    sections = coning.load_sections(r)
    assert len(sections) == 3 and sum(s.width for s in sections) == pytest.approx(d.face_width, rel=1e-12)
    assert [s.width for s in sections] == pytest.approx([d.face_width / 4, d.face_width / 2, d.face_width / 4])
    rows = r.figures["sections"]
    for s, row in zip(sections, rows):
        assert s.design.omega_star == pytest.approx(row["omega_star"])
        assert np.allclose(s.outline, coning.section_outline(r.outline, row))
    for c in load.torque_curve(d, r.outline, coning.working_curves(r), [5e3, 30e3], 0.0, sections):
        p = c.pairs
        assert np.sum(c.forces * p.arm) == pytest.approx(c.torque, rel=1e-9)
        assert np.all(c.forces >= 0) and set(np.unique(p.section)) == {0, 1, 2}
        expected = np.maximum(p.arm * c.mesh_twist - p.gap, 0.0) / c.compliance
        assert np.allclose(c.forces, expected, rtol=1e-9, atol=1e-9)
        assert len(load.per_tooth(p, c.forces)) == d.z_flex


def test_the_load_report_takes_the_design_files_material_everywhere():
    """load_report.build with the stress settings' E (PETG's 2000 MPa against steel's
    210000, the same nu): every compliance scales as 1 / E, so the twist at a torque
    grows, by no more than the E ratio (the gaps closed first do not scale); the cup's
    buckling torque scales exactly as E (tau_cr ~ E / (1 - nu^2)^(5/8)); the report
    names the material."""
    from freecad_harmonic.core import Design, run_design
    from freecad_harmonic.core.stress import StressSettings
    from freecad_harmonic.report import load_report

    design = Design(body_type="cup", sections=1)
    result = run_design(design)
    runs = {}
    for e in (210000.0, 2000.0):
        settings = StressSettings(youngs_modulus=e, poisson_ratio=0.3)
        runs[e] = load_report.build(design, result, [5e3, 20e3], 0.0, 2e3, 10e3, 10e3, settings).report
    steel, petg = runs[210000.0], runs[2000.0]
    assert petg["material"] == {"youngs_modulus_MPa": 2000.0, "poisson_ratio": 0.3}
    ratio = 210000.0 / 2000.0
    for a, b in zip(steel["torques"], petg["torques"]):
        assert 1.0 < b["twist_arcsec"] / a["twist_arcsec"] <= ratio * (1 + 1e-9)
    # steel's allowable contact pressure is no limit of PETG: not checked, and said so
    assert "contact" in steel["rating"]["limits_Nm"] and steel["rating"]["unchecked"] == {}
    assert "contact" not in petg["rating"]["limits_Nm"] and "steel" in petg["rating"]["unchecked"]["contact"]
    assert petg["buckling_torque_Nm"] * ratio == pytest.approx(steel["buckling_torque_Nm"],
                                                               rel=1e-12)


def _placed_sides(design, outline, progress, flank, split=1):
    """Every tooth's loaded side (load.halves of the densified outline, each segment
    split in ``split`` once more), placed: (q (z, n, 2), phi)."""
    from freecad_harmonic.core.clearance import placed
    from freecad_harmonic.core.kinematics import wave_generator
    z = design.z_flex
    phi = (2 * np.pi * np.arange(z) / z - progress + np.pi / 2) % np.pi - np.pi / 2
    dense = load.densified(np.asarray(outline, dtype=float), load.DENSE * design.module)
    side = dense[load.halves(dense, design.r_m)[0 if flank == "left" else 1]]
    if split > 1:
        t = np.arange(split)[None, :, None] / split
        side = np.vstack([(side[:-1, None] + t * np.diff(side, axis=0)[:, None]).reshape(-1, 2), side[-1:]])
    q, shape = placed(side, wave_generator(design), phi)
    return q.reshape(shape + (2,)), phi


def _closing_every_point(curves, q, flank):
    """The closing twist gap / a of every point (z, n), measured one by one: the
    signed distance to the whole profile, its normal there, a = sense (q x n)."""
    full = curves.full
    g, foot = full.nearest(q.reshape(-1, 2))
    n = full.normal(foot)[2]
    flat = q.reshape(-1, 2)
    a = (-1.0 if flank == "right" else 1.0) * (flat[:, 0] * n[:, 1] - flat[:, 1] * n[:, 0])
    tau = np.where(a > 0, g / np.where(a > 0, a, 1.0), np.inf)
    return tau.reshape(q.shape[:2]), g.reshape(q.shape[:2])


CONTACT_CASES = [
    ({}, 0.0, "right"), ({}, 0.013, "left"),
    ({"z_flex": 201, "z_circular": 203}, 0.004, "right"),  # odd: the two waves' teeth differ
    ({"tooth": {"form": "s_tooth"}, "omega_star": 1.05}, 0.02, "right"),
]


@pytest.mark.parametrize("data, progress, flank", CONTACT_CASES)
def test_the_pruned_vertex_is_the_first_to_close_of_every_vertex(data, progress, flank):
    """pairs_at's vertex search (the nearest by clearance.flank_sampled, then the
    smallest closing twist among the vertices its bounds leave in) picks the vertex
    that measuring every vertex of every tooth picks."""
    d = Design.from_dict(data)
    r = run_design(d)
    curves = coning.working_curves(r)
    q, phi = _placed_sides(d, r.outline, progress, flank)
    tau, g = _closing_every_point(curves, q, flank)
    full = curves.full
    z = d.z_flex
    order = np.argsort(phi, kind="stable")
    inside = full.inside(q.reshape(-1, 2)).reshape(q.shape[:2])
    j, floor = np.empty(z, dtype=int), np.empty(q.shape[:2])
    _, j[order], floor[order] = clearance.flank_sampled(full, q[order], inside[order], clearance.SLACK * d.module,
                                                         bounds=True)
    assert np.array_equal(j, np.argmin(g, axis=1))
    assert np.all(floor <= g)
    sense = -1.0 if flank == "right" else 1.0
    picked = load._closing_vertex(full, q, j, floor, sense)
    rows = np.arange(z)
    best = np.min(tau, axis=1)
    # every tooth the twist could close within 0.1 rad (beyond, the arms are of the
    # order of rounding and their sign can go either way); equal to rounding: numpy 2
    # may round one point's arithmetic differently in arrays of other lengths (its SIMD
    # loops), so a near tie can go either way
    finite = best < 0.1
    assert np.allclose(tau[rows, picked][finite], best[finite], rtol=1e-12, atol=0)
    # searched only up to REACH: the same wherever the best closes by then, later elsewhere
    near = load._closing_vertex(full, q, j, floor, sense, load.REACH)
    within = best < load.REACH
    assert within.sum() > 10 and (~within).sum() > 10
    assert np.allclose(tau[rows, near][within], best[within], rtol=1e-12, atol=0)
    assert np.all(tau[rows, near][~within] >= load.REACH)


def test_a_twist_beyond_the_reach_is_solved_with_every_tooth_searched():
    """A torque that twists the mesh beyond load.REACH: solve refuses the pairs found up
    to it, and torque_curve (and ratings.Mesh) find them again with every tooth
    searched; the result is the one of searching every tooth from the start."""
    r = run_design(Design())
    curves = coning.working_curves(r)
    torque = 2.5e7  # N mm: some 3e-3 rad on the (stiff) default ring
    pairs, comp = load.mesh_pairs(r.design, r.outline, curves)
    with pytest.raises(load.Unreached):
        load.solve(pairs, comp, torque)
    every, every_comp = load.mesh_pairs(r.design, r.outline, curves, reach=np.inf)
    theta, forces = load.solve(every, every_comp, torque)
    assert theta > load.REACH
    got = load.torque_curve(r.design, r.outline, curves, [1e4, torque])
    assert got[1].mesh_twist == theta and np.array_equal(got[1].forces, forces)
    from freecad_harmonic.core import ratings
    mesh = ratings.mesh_of(r)
    assert mesh.solve(torque)[1].tolist() == forces.tolist()


@pytest.mark.parametrize("data, progress, flank", CONTACT_CASES)
def test_each_pair_closes_where_a_fine_brute_force_says(data, progress, flank):
    """Each pair's closing twist gap / arm against the smallest over its side sampled
    64 times finer than its vertices, point by point, for every pair the twist can
    close within 2e-3 rad: never more than 1e-4 above it (no point of the side closes
    sooner), and at most 5e-3 below it (the golden section between vertices finds the
    continuous minimum that the fine samples approach; near the tip's rounding it
    narrows to a dip that even these samples straddle, by up to 0.4 %)."""
    d = Design.from_dict(data)
    r = run_design(d)
    curves = coning.working_curves(r)
    pairs = load.pairs_at(d, r.outline, curves, progress, flank)
    coarse, _ = _placed_sides(d, r.outline, progress, flank)
    reach = _closing_every_point(curves, coarse, flank)[0].min(axis=1) < 2e-3
    assert reach.sum() > 10
    q, _ = _placed_sides(d, r.outline, progress, flank, split=64)
    brute = _closing_every_point(curves, q[reach], flank)[0].min(axis=1)
    mine = (pairs.gap / pairs.arm)[reach]
    assert np.all(mine <= brute + 1e-4 * np.abs(brute) + 1e-12)
    assert np.all(mine >= brute - 5e-3 * np.abs(brute) - 1e-12)


@pytest.mark.parametrize("data", [{}, {"z_flex": 201, "z_circular": 203}])
def test_the_twin_teeth_half_a_turn_apart_are_found_as_at_their_own_angle(data):
    """pairs_at finds the pair of each distinct phi once (for an even Z_F, tooth
    k + Z_F / 2 stands at tooth k's phi): every pair that closes within REACH equals
    the search of every tooth at its own phi (phi computed as the brute force of
    _placed_sides does), to rounding (a pair beyond REACH keeps a vertex that the
    pruning of its batch leaves); the compliance of the repeated pairs equals each
    pair's own."""
    d = Design.from_dict(data)
    r = run_design(d)
    curves = coning.working_curves(r)
    progress = 0.007
    got = load.pairs_at(d, r.outline, curves, progress)
    phi = (2 * np.pi * np.arange(d.z_flex) / d.z_flex - progress + np.pi / 2) % np.pi - np.pi / 2
    each = load._pairs_of(d, r.outline, curves.full, phi, "right", load.REACH)
    assert np.allclose(got.phi, each.phi, rtol=0, atol=1e-12)
    near = (each.arm > 0) & (each.gap < load.REACH * each.arm)
    assert near.sum() > 20 and np.array_equal(near, (got.arm > 0) & (got.gap < load.REACH * got.arm))
    for field in ("gap", "arm", "alpha", "height", "radial", "kappa"):
        assert np.allclose(getattr(got, field)[near], getattr(each, field)[near], rtol=1e-9,
                           atol=1e-12 * d.module), field
    comp = load.pair_compliance(d, got)
    one = np.array([load.pair_compliance(d, load.Pairs(*[None if v is None else v[i:i + 1] for v in got]))[0]
                    for i in range(0, d.z_flex, 37)])
    assert np.allclose(comp[::37], one, rtol=1e-12, atol=0)
