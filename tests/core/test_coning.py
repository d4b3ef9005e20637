"""Coning of cup and hat flexsplines: the sections' clearances against an independent
brute force of each section's envelope, with the deformation recomputed here from the
stated law omega*(z) = omega* z / (L - b / 2)."""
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
    # deeper mesh where the deformation is larger
    depths = [r["meshing_depth"] for r in rows]
    assert depths[0] < depths[1] < depths[2]


def test_every_section_clears_the_profile_by_an_independent_brute_force(cup):
    d = cup.design
    m = d.module
    length = 0.8 * m * d.z_flex
    outline0 = Design.from_dict({k: v for k, v in CUP.items() if k not in ("body_type", "sections")}).outline()
    prof = cup.profile
    theta_p, r_p = np.arctan2(prof[:, 0], prof[:, 1]), np.hypot(*prof.T)
    rays = np.linspace(cup.space.flank_range[0], cup.space.flank_range[1], 400)
    for row in cup.figures["sections"]:
        omega = d.omega_star * row["z"] / (length - d.face_width / 2)
        section = Design.from_dict(dict(CUP, body_type="ring", sections=1, omega_star=omega))
        outline = outline0 - row["relief"] * _normals(outline0)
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
        assert r["omega_star"] == 1.0 and r["relief"] == 0.0
        assert r["min_clearance"] == pytest.approx(single.figures["min_clearance"], abs=1e-9)
        assert r["meshing_depth"] == pytest.approx(single.figures["meshing_depth"], abs=1e-12)


@pytest.mark.parametrize("data, key", [
    ({"body_type": "cup", "body_length": 5.0}, "body_length"),
    ({"sections": 3, "generating_section": 3}, "generating_section"),
    ({"sections": 0}, "sections"),
    ({"body_type": "bowl"}, "body_type"),
])
def test_bad_body_input_is_one_line(data, key):
    with pytest.raises(DesignError) as err:
        Design.from_dict(data)
    assert str(err.value).startswith(key) and "\n" not in str(err.value)
