"""The pancake drive: its dynamic spline (Z_D = Z_F) against an independent sweep in
the frame that turns with the flexspline, the fixed spline unchanged, the ratio and
sign of the output."""
import numpy as np
import pytest

from freecad_harmonic.core import Design, DesignError, run_design
from freecad_harmonic.core.kinematics import Ellipse, ellipse_b
from freecad_harmonic.core.verify import PENETRATION

from . import brute
from .test_wave_generators import ReferenceWG


def turning_with_the_flexspline(d):
    """The ideal ellipse with the spline's rotation phi2 = (Z_F / Z_D) phi = phi, built
    here from its definition (not through the engine's view of the design)."""
    return Ellipse(d.r_m, d.w0, d.z_flex, d.z_flex, b=ellipse_b(d.a, 2 * np.pi * d.r_m))


@pytest.mark.parametrize("kind", ["ellipse", "four_rollers"])
def test_the_dynamic_spline_is_the_envelope_in_the_flexsplines_frame(kind):
    d = Design(module=0.5, z_flex=100, z_circular=102, rays=1000, drive="pancake", wave_generator=kind)
    res = run_design(d)
    dyn = res.dynamic
    if kind == "ellipse":
        wg = turning_with_the_flexspline(d)
    else:
        wg = ReferenceWG(d)
        wg.z_ratio = 1.0  # the frame that turns with the flexspline
    period = 2 * np.pi / d.z_flex
    assert dyn.design.pitch_angle == pytest.approx(period)
    idx = np.sort(np.random.default_rng(4).choice(len(dyn.boundary.theta), 40, replace=False))
    env = brute.envelope(dyn.outline, wg, dyn.boundary.theta[idx], period, 4001)
    diff = dyn.boundary.r[idx] - env
    assert diff.min() > -PENETRATION * d.module and diff.max() < PENETRATION * d.module
    rays = brute.check_rays(dyn, 48)
    reach = brute.envelope(dyn.outline, wg, rays, period, 4001)
    assert np.max(reach - brute.profile_radius(dyn, rays)) < PENETRATION * d.module  # no interference
    assert dyn.figures["meshing_depth"] > 0 and dyn.figures["teeth_in_contact"] > 1


def test_the_fixed_spline_is_the_standard_drives_and_the_output_turns_back():
    d = Design(module=0.5, z_flex=100, z_circular=104, rays=1000)
    standard, pancake = run_design(d), run_design(d.replace(drive="pancake"))
    # the same profile to rounding: two runs of one design in one process can differ by
    # some 1e-14 mm (measured in 5 of 6 repeats, on session 15's code too; core.study's
    # DIGITS note puts it on numpy's vector loops, which start where memory alignment lets them)
    assert np.allclose(standard.profile, pancake.profile, rtol=0.0, atol=1e-9 * d.module)
    assert standard.dynamic is None and "dynamic_spline" not in standard.figures
    out = pancake.figures["dynamic_spline"]
    assert out["z_dynamic"] == 100 and out["ratio"] == pytest.approx(25.0)
    assert out["output_turn_per_input_turn"] == pytest.approx(-(104 - 100) / 100)
    # the dynamic spline's teeth: as many as the flexspline's, its pitch circle the flexspline's
    assert out["circular_spline_root_radius"] > d.r_f


def test_a_pancake_needs_a_ring_flexspline():
    with pytest.raises(DesignError, match="^drive: a pancake drive has a ring flexspline"):
        Design(drive="pancake", body_type="cup")
