"""Coning of cup and hat flexsplines: the sections' clearances against an independent
brute force of each section's envelope, with the deformation recomputed here from the
stated law omega*(z) = omega* z / (L - b / 2)."""
import os

import numpy as np
import pytest

from freecad_harmonic.core import Design, DesignError, run_design
from freecad_harmonic.core.errors import Refusal
from freecad_harmonic.core.kinematics import wave_generator
from freecad_harmonic.core.verify import PENETRATION

from . import brute

CUP = {"body_type": "cup", "sections": 3, "module": 0.5, "z_flex": 100, "z_circular": 102,
       "face_width": 8.0, "rays": 1000}


def _normals(p):
    """Unit normals to the left of travel by central differences (the test's own)."""
    t = np.empty_like(p)
    t[1:-1] = p[2:] - p[:-2]
    t[0], t[-1] = p[1] - p[0], p[-1] - p[-2]
    n = np.column_stack([-t[:, 1], t[:, 0]])
    return n / np.linalg.norm(n, axis=1)[:, None]


@pytest.fixture(scope="module")
def cup():
    return run_design(Design.from_dict(CUP))


def test_sections_follow_the_stated_law(cup):
    d = cup.design
    length = 0.8 * d.module * d.z_flex  # the README's default body length
    b = d.face_width
    rows = cup.figures["sections"]
    assert [r["z"] for r in rows] == pytest.approx([length - b, length - b / 2, length])
    for r in rows:
        assert r["omega_star"] == pytest.approx(d.omega_star * r["z"] / (length - b / 2), rel=1e-12)
    assert rows[1]["omega_star"] == pytest.approx(d.omega_star)
    assert sum(r["generating"] for r in rows) == 1
    # deeper mesh where the deformation is larger (the tooth's own depth: its profile shift
    # and its thickness change, radial at the middle of the tip, taken off)
    depths = [r["meshing_depth"] - r["shift"] - r["thickness"] for r in rows]
    assert depths[0] < depths[1] < depths[2]


def test_every_section_clears_the_profile_by_an_independent_brute_force(cup):
    d = cup.design
    m = d.module
    length = 0.8 * m * d.z_flex
    outline0 = Design.from_dict(CUP).outline()  # the cup's tooth on its tube wall's neutral layer
    prof = cup.profile
    theta_p, r_p = np.arctan2(prof[:, 0], prof[:, 1]), np.hypot(*prof.T)
    rays = np.linspace(cup.space.flank_range[0], cup.space.flank_range[1], 400)
    for row in cup.figures["sections"]:
        omega = d.omega_star * row["z"] / (length - d.face_width / 2)
        section = Design.from_dict(dict(CUP, body_type="ring", sections=1, omega_star=omega, neutral_offset=d.e))
        # the section's 3-D tooth: thickness change along the normals, profile shift along the axis
        outline = outline0 + row["thickness"] * _normals(outline0) + [0.0, row["shift"]]
        env = brute.envelope(outline, wave_generator(section), rays, d.pitch_angle, 4001)
        gap = np.interp(rays, theta_p, r_p) - env
        # the brute force is a lower bound of the envelope: it finds no penetration
        assert gap.min() > -PENETRATION * m, row
        # and the engine's smallest clearance is not above what the brute force sees (radial >= normal)
        assert row["min_clearance"] <= gap.min() + 2e-4 * m, row


def test_coning_needs_the_relief_and_the_refusal_is_real():
    """Without relief the cup is refused; the brute force confirms that the rear section,
    unrelieved, penetrates the profile cut at the front."""
    with pytest.raises(Refusal) as err:
        run_design(Design.from_dict(dict(CUP, relief="none")))
    assert err.value.finding == "interference" and "section" in str(err.value)
    length = 0.8 * CUP["module"] * CUP["z_flex"]
    b = CUP["face_width"]
    front = run_design(Design.from_dict(dict(CUP, body_type="ring", sections=1,
                                             omega_star=length / (length - b / 2))))
    d = front.design
    rear = Design.from_dict(dict(CUP, body_type="ring", sections=1,
                                 omega_star=(length - d.face_width) / (length - d.face_width / 2)))
    rays = np.linspace(front.space.flank_range[0], front.space.flank_range[1], 400)
    env = brute.envelope(rear.outline(), wave_generator(rear), rays, d.pitch_angle, 4001)
    prof = front.profile
    gap = np.interp(rays, np.arctan2(prof[:, 0], prof[:, 1]), np.hypot(*prof.T)) - env
    assert gap.min() < -PENETRATION * d.module


def test_a_ring_has_no_coning():
    res = run_design(Design.from_dict({"sections": 3}))
    rows = res.figures["sections"]
    single = run_design(Design.from_dict({}))
    for r in rows:
        assert r["omega_star"] == 1.0 and r["relief"] == 0.0 and r["shift"] == 0.0 and r["thickness"] == 0.0
        # the sections' exact sweep is the ring's own (figures["workshop"]), and the
        # engine's radial gap turned normal agrees with it within a hundredth of the band
        assert r["min_clearance"] == pytest.approx(single.figures["workshop"]["true_min_clearance"], abs=1e-12)
        assert r["min_clearance"] == pytest.approx(single.figures["min_clearance"], abs=0.01 * single.design.fit_tol)
        assert r["meshing_depth"] == pytest.approx(single.figures["meshing_depth"], abs=1e-12)


@pytest.mark.parametrize("data, key", [
    ({"body_type": "cup", "body_length": 3.0}, "body_length"),  # L below the face width 0.1 d = 4 mm
    ({"sections": 3, "generating_section": 3}, "generating_section"),
    ({"sections": 0}, "sections"),
    ({"body_type": "bowl"}, "body_type"),
])
def test_bad_body_input_is_one_line(data, key):
    with pytest.raises(DesignError) as err:
        Design.from_dict(data)
    assert str(err.value).startswith(key) and "\n" not in str(err.value)


def _recomputed(tmp_path, config):
    """Run ``envelope`` on ``config`` and recompute every section from the files it
    writes: flexspline_sections.csv holds each section's tooth as built, swept here
    with the stated coning law and the cup's neutral layer (report.json); the smallest
    distance of each working flank to profile.csv at each wave-generator angle (shapely,
    point by point) gives the section's tooth pairs and whether it penetrates.
    Returns (design, rows, [(pairs, deepest penetration mm) per row])."""
    import json
    import subprocess
    import sys

    from shapely.geometry import LineString, Point

    from freecad_harmonic.core.clearance import flanks

    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    out = tmp_path / "cup"
    cfg = tmp_path / "cup.json"
    cfg.write_text(json.dumps(config))
    proc = subprocess.run([sys.executable, "-m", "freecad_harmonic", "envelope", "--config", str(cfg), "--out",
                           str(out)], cwd=root, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    report = json.loads((out / "report.json").read_text())
    design = Design.from_dict(report["design"])
    rows = report["figures"]["sections"]
    table = np.loadtxt(out / "flexspline_sections.csv", delimiter=",", skiprows=1)
    prof = np.loadtxt(out / "profile.csv", delimiter=",", skiprows=1)
    pitch = 2 * np.pi / design.z_circular
    copies = [np.column_stack([prof[:, 0] * np.cos(k * pitch) + prof[:, 1] * np.sin(k * pitch),
                               -prof[:, 0] * np.sin(k * pitch) + prof[:, 1] * np.cos(k * pitch)]) for k in (-2, -1, 0, 1, 2)]
    every = np.vstack(copies)
    order = np.argsort(np.arctan2(every[:, 0], every[:, 1]))
    graph_t, graph_r = np.arctan2(every[order, 0], every[order, 1]), np.hypot(*every[order].T)
    curve = LineString(every[order])
    length = 0.8 * design.module * design.z_flex  # the README's default body length
    phi = np.radians(np.linspace(-90, 90, 91))
    found = []
    for row in rows:
        tooth = table[table[:, 0] == row["index"]][:, 2:]
        assert table[table[:, 0] == row["index"]][0, 1] == pytest.approx(row["z"])
        omega = design.omega_star * row["z"] / (length - design.face_width / 2)
        section = Design.from_dict(dict(config, body_type="ring", sections=1, omega_star=omega,
                                        neutral_offset=report["derived"]["e"]))
        pose = wave_generator(section).pose(phi)
        # the shifted tooth's root stays above the tube's outer surface (the body's shoulder)
        der = report["derived"]
        tube = der["e"] - der["root_depth_h_r"] - der["rim_s"] + der["wall_t"]
        assert np.hypot(tooth[:, 0], tooth[:, 1] + section.r_m).min() - section.r_m > tube, row["index"]
        near, deepest = [], 0.0
        for side in flanks(tooth, section.r_m):
            pts = tooth[side]
            c, s = np.cos(pose.psi)[:, None], np.sin(pose.psi)[:, None]
            x = pts[None, :, 0] * c + pts[None, :, 1] * s + (pose.rho * np.sin(pose.gamma))[:, None]
            y = -pts[None, :, 0] * s + pts[None, :, 1] * c + (pose.rho * np.cos(pose.gamma))[:, None]
            dist = np.array([[curve.distance(Point(a, b)) for a, b in zip(xr, yr)] for xr, yr in zip(x, y)])
            outside = np.hypot(x, y) > np.interp(np.arctan2(x, y), graph_t, graph_r)
            deepest = max(deepest, float(np.max(np.where(outside, dist, 0.0))))
            near.append(dist.min(axis=1))
        pairs = min(2 * design.z_flex * np.count_nonzero(c <= design.fit_tol) * (phi[1] - phi[0]) / (2 * np.pi)
                    for c in near)
        found.append((pairs, deepest))
    return design, rows, found


def test_flexspline_sections_csv_reproduces_every_section(tmp_path):
    """The rows' tooth pairs and clearances, recomputed from the files (_recomputed)."""
    design, rows, found = _recomputed(tmp_path, dict(CUP, sections=3))
    for row, (pairs, deepest) in zip(rows, found):
        assert deepest <= PENETRATION * design.module, row["index"]
        # the engine sampled phi twice as finely: the same count to within two of these steps
        assert pairs == pytest.approx(row["teeth_in_contact"], abs=2 * 2 * design.z_flex / 90 + 1e-9), row["index"]


def test_the_default_cup_carries_load_along_its_whole_face_width(tmp_path):
    """The default cup (envelope --body-type cup --sections 5), recomputed from its files:
    no section penetrates, and every section has at least half the tooth pairs in
    contact of the best one (the face width shares the load)."""
    design, rows, found = _recomputed(tmp_path, {"body_type": "cup", "sections": 5})
    assert design.face_width == pytest.approx(0.1 * design.module * design.z_flex)  # the README's 0.1 d
    pairs = [p for p, _ in found]
    assert max(deepest for _, deepest in found) <= PENETRATION * design.module
    assert min(pairs) >= 0.5 * max(pairs), pairs
    assert min(pairs) > 0.1 * design.z_flex, pairs  # and not by having little contact everywhere


def test_the_sections_searched_side_by_side_are_those_one_after_another(cup, monkeypatch):
    """The profile law's sections searched in threads (core.parallel) give the rows of
    the search one section after another, bitwise."""
    import json

    from freecad_harmonic.core import parallel

    monkeypatch.setattr(parallel, "spare_cores", lambda: 2)  # threads whatever the machine's load
    threads = run_design(cup.design)
    monkeypatch.setattr(parallel, "workers", lambda count, most=None: 1)
    alone = run_design(cup.design)
    assert json.dumps(alone.figures["sections"], sort_keys=True, default=str) == \
        json.dumps(threads.figures["sections"], sort_keys=True, default=str)
