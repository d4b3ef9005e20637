"""The guarantee, property-based over the documented ranges: every design is either
refused in one line or gives an envelope within 2.5e-4 m of an independent brute
force and a written profile that no position of the tooth penetrates, and an omega*
band whose interference with that profile a brute force does not find deeper."""
import json
import os
import subprocess
import sys
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from freecad_harmonic.core import Design, DesignError, run_design
from freecad_harmonic.core.design import PARAMS, DesignWarning
from freecad_harmonic.core.errors import Refusal
from freecad_harmonic.core.verify import PENETRATION

from . import brute

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@st.composite
def designs(draw):
    m = draw(st.sampled_from([0.05, 0.2, 0.5, 1.0, 9.8, 50.0]))
    z = draw(st.sampled_from([20, 60, 100, 200, 400, 1000, 3000]))
    diff = draw(st.sampled_from([2, 2, 2, 4]))
    form = draw(st.sampled_from(["double_arc", "involute", "s_tooth", "tri_arc", "straight", "asymmetric",
                                 "flat_top"]))
    e = draw(st.sampled_from([0.0, 0.5, 1.45])) * m
    data = {"module": m, "z_flex": z, "z_circular": z + diff,
            "omega_star": draw(st.floats(0.8, 1.2)) * diff / 2,
            "wave_generator": draw(st.sampled_from(["ellipse", "cosine"])), "neutral_offset": e}
    if form in ("double_arc", "involute", "s_tooth", "tri_arc"):
        data["tooth"] = {"form": form}
    else:
        left = draw(st.floats(8, 30))
        right = left if form != "asymmetric" else draw(st.floats(8, 30))
        pts = brute.trapezoid(m, z, 0.0, left, right, addendum=draw(st.floats(0.6, 1.0)),
                              dedendum=draw(st.floats(1.0, 1.4)))
        if form == "flat_top":  # flat tip land drawn with many points, the corners kept
            a, b = np.array(pts[2]), np.array(pts[3])
            pts = pts[:2] + [list(a + t * (b - a)) for t in np.linspace(0, 1, 9)] + pts[4:]
        data["tooth"] = {"form": "custom", "points": pts}
    return data


def run_or_refuse(data):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DesignWarning)
        try:
            return run_design(Design.from_dict(data))
        except DesignError as exc:
            # refused: in one line, for a reason the error names: a Refusal of a design
            # the engine cannot vouch for (no mesh, interference, unverified curves), or
            # an input of this design out of its range
            assert "\n" not in str(exc) and exc.parameter, str(exc)
            if isinstance(exc, Refusal):
                assert exc.finding in ("no_mesh", "interference", "unverified"), (exc.finding, str(exc))
            else:
                key = exc.parameter.split(".")[0]
                assert key in data or key in {p.key for p in PARAMS}, str(exc)
            return None


@settings(max_examples=24, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(designs())
def test_refused_or_exact_and_interference_free(data):
    res = run_or_refuse(data)
    if res is None:
        return
    m = res.design.module
    lo, hi = brute.envelope_error(res, count=32)
    # below the brute force by at most the check's limit: teeth formed over a long range of
    # phi (the default double arc) were measured 2.5e-5 m below on FreeCAD 1.0's numpy 2.2
    # (more than ENVELOPE_SKIP); the refine step near branch crossings is the lead
    assert lo > -PENETRATION * m and hi < PENETRATION * m, (lo / m, hi / m)
    assert brute.penetration(res, count=48) < PENETRATION * m
    assert res.figures["min_clearance"] >= -PENETRATION * m
    assert res.figures["meshing_depth"] > 0
    # the omega* band against the circular spline as built: no end comes into it deeper
    # than the engine says, to the engine's accuracy (a brute force of 1441 angles found
    # 3e-5 m more on m 0.05, Z_R - Z_F = 4, omega* 1.6 while the sweep's refinement was a
    # golden section alone; with its scan the engine is the deeper there)
    for end in (res.figures.get("band") or {}).get("ends", []):
        if end["refused"] is None:
            depth = brute.band_penetration(res, end["omega_star"], n_phi=1441)
            assert depth <= max(-end["min_clearance"], 0.0) + PENETRATION * m, (end, depth / m)


@settings(max_examples=12, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(m=st.sampled_from([0.05, 0.2, 1.0, 50.0]), z=st.sampled_from([60, 100, 200, 400, 1000]),
       form=st.sampled_from(["double_arc", "involute", "s_tooth", "tri_arc"]), omega=st.floats(0.8, 1.2),
       kind=st.sampled_from(["cam", "cam_polynomial", "two_rollers", "four_rollers", "disc"]),
       beta=st.floats(5.0, 40.0))
def test_real_wave_generators_are_refused_or_exact(m, z, form, omega, kind, beta):
    """The same guarantee for the cam, roller and disc wave generators over their
    documented range (Z_F from 60: below it the uniform brute force of 2001 angles is
    too coarse a lower bound for the strains the smallest drives reach)."""
    res = run_or_refuse({"module": m, "z_flex": z, "z_circular": z + 2, "omega_star": omega, "wave_generator": kind,
                         "contact_angle": beta, "tooth": {"form": form}})
    if res is None:
        return
    lo, hi = brute.envelope_error(res, count=24)
    assert lo > -PENETRATION * m and hi < PENETRATION * m, (lo / m, hi / m)
    assert brute.penetration(res, count=32) < PENETRATION * m


def test_nine_in_ten_reasonable_designs_are_accepted():
    """Over a fixed sample of the ranges above (every form, both wave generators,
    sharp custom teeth), at least nine designs in ten mesh and are accepted."""
    rng = np.random.default_rng(7)
    accepted = total = 0
    for _ in range(30):
        m = float(rng.choice([0.05, 0.2, 0.5, 1.0, 9.8, 50.0]))
        z = int(rng.choice([60, 100, 200, 400, 1000, 3000]))
        form = str(rng.choice(["double_arc", "involute", "s_tooth", "tri_arc", "custom"]))
        data = {"module": m, "z_flex": z, "z_circular": z + 2, "omega_star": float(rng.uniform(0.8, 1.2)),
                "wave_generator": str(rng.choice(["ellipse", "cosine"]))}
        if form == "custom":
            data["tooth"] = {"form": "custom", "points": brute.trapezoid(m, z, 0.0, float(rng.uniform(10, 25)),
                                                                          float(rng.uniform(10, 25)))}
        else:
            data["tooth"] = {"form": form}
        total += 1
        accepted += run_or_refuse(data) is not None
    assert accepted >= 0.9 * total, f"{accepted} of {total} accepted"


def _cli(tmp_path, *args):
    return subprocess.run([sys.executable, "-m", "freecad_harmonic", "envelope", "--out", str(tmp_path / "o"),
                           *args], capture_output=True, text=True, cwd=ROOT)


def test_report_is_strict_json(tmp_path):
    proc = _cli(tmp_path, "--tooth-form", "s_tooth")
    assert proc.returncode == 0, proc.stderr
    with open(tmp_path / "o" / "report.json") as fh:
        json.load(fh, parse_constant=lambda name: pytest.fail(f"{name} in report.json"))


@pytest.mark.parametrize("args,param", [
    (["--omega-star", "0.5", "--tip-clearance", "1", "--root-clearance", "1"], "omega_star"),
    (["--fit-method", "polynomial"], "fit_method"),
])
def test_designs_that_cannot_be_vouched_for_exit_2_in_one_line(tmp_path, args, param):
    proc = _cli(tmp_path, *args)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    errors = [line for line in lines if not line.startswith("warning: ")]
    assert len(errors) == 1 and errors[0].startswith(f"error: {param}:") and "Traceback" not in proc.stderr
    assert not (tmp_path / "o").exists()
