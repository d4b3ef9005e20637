"""Ratings from the loaded mesh (core.ratings, core.rims): Hertz pressure against
the half-width route, the flanks' curvature against the tooth's own arcs, the thin
ring's stretch against a numerical unit-load integral, the ratcheting torque where
the rim's give equals the meshing depth, fatigue at zero torque against thin-ring
theory, the rated torque as the smallest limit, and the load command's rating."""
import json
import os
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.integrate import quad

from freecad_harmonic.core import Design, load, ratings, rims, run_design

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@pytest.fixture(scope="module")
def mesh():
    return ratings.mesh_of(run_design(Design()))


@settings(max_examples=40, deadline=None, derandomize=True, database=None)
@given(st.floats(0.1, 500.0), st.floats(0.05, 5.0), st.floats(0.05, 5.0))
def test_hertz_pressure_against_the_half_width(force, r1, r2):
    d = Design()
    kappa = 1 / r1 + 1 / r2
    pairs = load.Pairs(np.zeros(1), np.zeros(1), np.ones(1), np.zeros(1), np.zeros(1), np.ones(1),
                       np.array([kappa]))
    p0 = ratings.contact_pressure(d, pairs, np.array([force]))[0]
    e_star = 210000.0 / (2 * (1 - 0.09))
    r_rel = min(1 / kappa, ratings.CONFORMAL * d.module)
    half = np.sqrt(4 * force * r_rel / (np.pi * d.face_width * e_star))  # Johnson eq. 4.43
    assert p0 == pytest.approx(2 * force / (np.pi * half * d.face_width), rel=1e-12)


def test_flank_curvature_is_the_tooths_own_arcs(mesh):
    """Away from the fillets the default double-arc flank has the radii r1 m (convex)
    and r2 m (concave): the curvatures the pairs are given come from those arcs."""
    d = mesh.design
    r = run_design(d)
    _, right = load.halves(r.outline, d.r_m)
    k = load._convex_curvature(r.outline, right)
    tooth = d.tooth
    convex, concave = 1 / (tooth.get("r1", 1.464) * d.module), -1 / (tooth.get("r2", 1.786) * d.module)
    assert np.sum(np.isclose(k, convex, rtol=0.01)) >= 10
    assert np.sum(np.isclose(k, concave, rtol=0.01)) >= 10


def test_the_rims_annulus_tends_to_the_thin_ring():
    """dD of a thin ring under two opposite loads W, by Castigliano: M(t) = W R
    (1/pi - sin(t) / 2) for 0 <= t <= pi, dD = 4 / (E I) int_0^(pi/2) M dM/dW R dt, plus
    the hoop stretch W R / (pi E A). The exact annulus (Michell's series) tends to it as
    the rim thins, its error falling as (h / R)^2."""
    moment = lambda t: (1 / np.pi - np.sin(t) / 2)
    integral = quad(lambda t: moment(t) ** 2, 0, np.pi / 2)[0]
    assert 4 * integral == pytest.approx(rims.RING_STRETCH, rel=1e-9)
    errors = []
    for rho in (0.9, 0.99, 0.999):
        h, radius = 1 - rho, (1 + rho) / 2
        thin = 4 * integral * radius ** 3 / (2 * h ** 3 / 12) + radius / (np.pi * h)
        errors.append(abs(rims.annulus_give(rho, 0.3) / thin - 1))
    assert errors[1] < 3e-4 and errors[2] < 3e-6 and errors[0] > 30 * errors[1]
    d = Design()
    c = rims.radial_compliance(d, d.r_g + 0.2, given=50.0)
    assert c == pytest.approx(rims.annulus_give((d.r_g + 0.2) / 25.0, 0.3) / (d.face_width * 210000.0), rel=1e-12)
    assert rims.outer_diameter(d) == pytest.approx(2 * (d.r_g + max(8 * d.module, 0.1 * d.r_g)))


def test_a_disc_with_a_small_hole_under_two_loads():
    """Two opposite forces P on a small hole (a / b -> 0) are a force dipole of strength
    2 a P: the outer surface's give falls in proportion to the hole."""
    rhos = (0.01, 0.005, 0.0025)
    per = [rims.annulus_give(rho, 0.3) / rho for rho in rhos]
    assert abs(per[2] / per[1] - 1) < 0.01 and abs(per[1] / per[0] - 1) < 0.02


def test_ratcheting_where_the_rims_give_reaches_the_meshing_depth(mesh):
    t = mesh.ratcheting_torque()
    assert t is not None and t > 0
    assert mesh.lift(t) == pytest.approx(mesh.depth, rel=1e-4)
    assert mesh.lift(0.99 * t) < mesh.depth
    # a rim twice as thick is some 8 times stiffer (less its larger radius): more ratcheting torque
    r = run_design(mesh.design)
    root = r.figures["circular_spline_root_radius"]
    h = rims.outer_diameter(mesh.design) / 2 - root
    thick = ratings.mesh_of(r, outer_diameter=2 * (root + 2 * h))
    thin_ring = mesh.c_r / 8 * ((root + h) / (root + h / 2)) ** 3  # I ~ h^3, R^3
    assert 0.9 * thin_ring < thick.c_r < 1.1 * thin_ring
    assert thick.ratcheting_torque() > 2 * t


def test_fatigue_at_zero_torque_is_thin_ring_theory(mesh):
    """w = w0 cos 2 theta: d_kappa = 3 w0 cos 2 theta / r_m^2, so the wave generator
    bends the tooth root (y = e - h_r outside the neutral layer) by +-3 E y w0 / r_m^2;
    Goodman with that amplitude and no mean."""
    d = mesh.design
    y = d.e - d.neutral.root_depth
    sigma = 3 * 210000.0 * y * d.w0 / d.r_m ** 2
    assert mesh.sigma_major == pytest.approx(sigma, rel=0.05)
    assert mesh.sigma_minor == pytest.approx(-sigma, rel=0.05)
    amplitude = (mesh.sigma_major - mesh.sigma_minor) / 2
    mean = (mesh.sigma_major + mesh.sigma_minor) / 2
    assert mesh.fatigue(0.0) == pytest.approx(1 / (amplitude / 480.0 + max(mean, 0) / 1000.0), rel=1e-9)
    assert mesh.fatigue(20000.0) < mesh.fatigue(0.0)


def test_rated_torque_is_the_smallest_limit_and_each_limit_sits_on_its_bound(mesh):
    rating = mesh.rating()
    found = {k: v for k, v in rating["limits"].items() if v is not None}
    assert rating["rated_torque"] == min(found.values())
    assert rating["limited_by"] == min(found, key=found.get)
    if found.get("contact"):
        assert mesh.pressure(found["contact"]) == pytest.approx(ratings.CONTACT_LIMIT, rel=1e-3)
    if found.get("fatigue"):
        assert mesh.fatigue(found["fatigue"]) == pytest.approx(ratings.SAFETY["fatigue"], rel=1e-3)
    assert found["ratcheting"] == pytest.approx(rating["ratcheting_torque"] / ratings.SAFETY["ratcheting"])


def test_load_command_reports_the_rating(tmp_path):
    out = tmp_path / "load"
    proc = subprocess.run([sys.executable, "-m", "freecad_harmonic", "load", "--torque", "0:40:5", "--out", str(out)],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    report = json.loads((out / "report.json").read_text())
    rating = report["rating"]
    limits = [v for v in rating["limits_Nm"].values() if v is not None]
    assert rating["rated_torque_Nm"] == pytest.approx(min(limits))
    pressures = [t["max_contact_pressure_MPa"] for t in report["torques"]]
    assert pressures[0] == 0 and all(b > a for a, b in zip(pressures, pressures[1:]))
    assert "rated torque" in proc.stdout


def test_a_custom_tooth_leaves_fatigue_unchecked(tmp_path):
    """The root-stress formula is fitted on the built-in forms: on a custom tooth the
    fatigue limit is not written (one line says why, and no torque's Goodman factor
    appears), and the rated torque is the smallest of the other limits."""
    config = os.path.join(ROOT, "docs", "examples", "straight.json")
    out = tmp_path / "load"
    proc = subprocess.run([sys.executable, "-m", "freecad_harmonic", "load", "--config", config, "--torque", "0:40:3",
                           "--out", str(out)], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    rating = json.loads((out / "report.json").read_text())["rating"]
    assert "fatigue" not in rating["limits_Nm"] and "fatigue" in rating["unchecked"]
    assert [line for line in proc.stdout.splitlines() if line.startswith("not checked: fatigue")]
    assert all(t["fatigue_safety"] is None for t in json.loads((out / "report.json").read_text())["torques"])
    assert rating["rated_torque_Nm"] == pytest.approx(min(v for v in rating["limits_Nm"].values() if v is not None))


def test_a_given_root_stress_vouches_for_a_custom_tooths_fatigue():
    """CalculiX's root stress (here a made-up 3 MPa/N at every height) taken by the mesh:
    every pair's per newton is that, the largest root stress is it times the largest pair
    force, and the fatigue limit is given again, where the closed form left it unchecked."""
    with open(os.path.join(ROOT, "docs", "examples", "straight.json")) as fh:
        custom = ratings.mesh_of(run_design(Design.from_dict(json.load(fh))))
    assert "fatigue" in custom.unchecked() and "fatigue" not in custom.limits()[0]
    custom.take_root_stress([0.3, 0.1, 0.2], [3.0, 3.0, 3.0])
    assert np.all(custom.root_per_newton() == 3.0)
    assert custom.root_stress(20000.0) == pytest.approx(3.0 * custom.solve(20000.0)[1].max(), rel=1e-12)
    assert "fatigue" not in custom.unchecked()
    limit = custom.limits()[0]["fatigue"]
    assert limit and custom.fatigue(limit) == pytest.approx(ratings.SAFETY["fatigue"], rel=1e-3)
    assert custom.root_at([0.1, 0.3], [1.0, 3.0]) == pytest.approx(np.clip(1.0 + 10 * (custom.pairs.height - 0.1),
                                                                           1.0, 3.0))


def test_study_rows_and_the_optimisers_load_goal_and_constraint(mesh):
    from freecad_harmonic.core import optimize, study

    row = study.evaluate((Design().to_dict(), None, False))
    f = row["figures"]
    rating = mesh.rating()
    assert f["rated_torque_Nm"] == pytest.approx(rating["rated_torque"] / 1e3, rel=1e-9)
    assert f["ratcheting_torque_Nm"] == pytest.approx(rating["ratcheting_torque"] / 1e3, rel=1e-9)
    assert f["limited_by"] == rating["limited_by"]
    # the secant stiffness against the twists of the load solution itself
    w1, w2 = (load.solve(mesh.pairs, mesh.compliance, t)[0] for t in ratings.STIFFNESS_TORQUES)
    assert f["stiffness_Nm_per_rad"] == pytest.approx((30000.0 - 9000.0) / (w2 - w1) / 1e3, rel=1e-9)
    need = 2 * f["ratcheting_torque_Nm"]
    problem = optimize.Problem(Design(), [("omega_star", 0.9, 1.1)], goal="stiffness", min_ratcheting=need)
    assert problem.violations(row)["min_ratcheting"] == pytest.approx(0.5)
    assert problem.objective(row) > optimize.PENALTY
    kept = optimize.Problem(Design(), [("omega_star", 0.9, 1.1)], goal="rated", min_ratcheting=need / 4)
    assert kept.objective(row) == pytest.approx(-f["rated_torque_Nm"])
    for bad in (float("nan"), -1.0, 0.0):
        with pytest.raises(Exception, match="min_ratcheting"):
            optimize.Problem(Design(), [("omega_star", 0.9, 1.1)], min_ratcheting=bad)


def test_lost_motion_at_no_torque_is_the_clearance_of_both_flanks(mesh):
    """As the torque goes to 0 the twist on each flank goes to the smallest g_k / a_k of
    its pairs (the first pair to close): the lost motion tends to their sum."""
    r = run_design(mesh.design)
    from freecad_harmonic.core import coning

    curves = coning.working_curves(r)
    closing = 0.0
    for flank in ("right", "left"):
        p = load.pairs_at(r.design, r.outline, curves, 0.0, flank)
        live = p.arm > 0
        closing += np.min(p.gap[live] / p.arm[live])
    assert load.lost_motion(r.design, r.outline, curves, 1e-6) == pytest.approx(closing, rel=1e-6)
    assert load.lost_motion(r.design, r.outline, curves, 5000.0) > closing


@settings(max_examples=20, deadline=None, derandomize=True, database=None)
@given(st.sampled_from([0.1, 0.2, 0.5, 1.0]), st.sampled_from([100, 160, 200]), st.floats(0.9, 1.1),
       st.sampled_from(["ring", "cup"]), st.floats(1.0, 1e5))
def test_over_the_design_ranges_the_loads_balance_and_the_rating_holds(module, z_flex, omega, body, torque):
    from hypothesis import assume

    from freecad_harmonic.core import DesignError, coning

    try:
        r = run_design(Design.from_dict({"module": module, "z_flex": z_flex, "z_circular": z_flex + 2,
                                         "omega_star": omega, "body_type": body, "omega_band": 0.0}))
    except DesignError:
        assume(False)
    d = r.design
    torque *= module ** 2 * z_flex / 40  # the same load per tooth area at every size
    (c,) = load.torque_curve(d, r.outline, coning.working_curves(r), [torque])
    assert np.all(c.forces >= 0)
    assert np.sum(c.forces * c.pairs.arm) == pytest.approx(torque, rel=1e-9)
    m = ratings.mesh_of(r)
    rating = m.rating()
    found = [v for v in rating["limits"].values() if v is not None]
    assert rating["rated_torque"] == (min(found) if found else None)
    if rating["ratcheting_torque"]:
        assert m.lift(rating["ratcheting_torque"]) == pytest.approx(m.depth, rel=1e-4)


def test_the_load_verdict_fails_below_the_required_torque(mesh):
    rating = mesh.rating()
    rated = rating["rated_torque"]
    assert ratings.verdict(rating, 0.5 * rated)["overall"] == "good"
    low = ratings.verdict(rating, 2 * rated)
    assert low["overall"] == "fails" and rating["limited_by"] in low["summary"]
    assert ratings.verdict(rating)["overall"] == "good"
