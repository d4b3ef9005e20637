"""core.stress: thin-ring theory, the stress measures and the figures of a field,
each against a number derived independently (analytic curvature of the ellipse,
rotated tensors, a synthetic thin-ring field)."""
import math

import numpy as np
import pytest
from hypothesis import given, settings as hsettings, strategies as st

from freecad_harmonic.core import Design, stress
from freecad_harmonic.core.errors import DesignError


def test_cosine_curvature_change_is_three_w0_over_r2():
    # w = w0 cos 2 theta: -(w + w'') / r^2 = 3 w0 cos 2 theta / r^2 (derivative done by hand)
    d = Design(wave_generator="cosine")
    theta = np.linspace(-1.5, 1.5, 31)
    expected = 3 * d.w0 * np.cos(2 * theta) / d.r_m ** 2
    assert np.allclose(stress.curvature_change(d, theta), expected, rtol=1e-5, atol=1e-12)


@given(z=st.integers(60, 3000), omega=st.floats(0.8, 1.2), m=st.floats(0.05, 50.0))
@hsettings(max_examples=40, deadline=None)
def test_ellipse_curvature_change_matches_the_exact_ellipse_to_first_order(z, omega, m):
    # exact curvature of the ellipse (a, b) at the end of its major axis: a / b^2;
    # the linear thin-ring value agrees to within a few w0 / r_m (second-order terms)
    d = Design(module=m, z_flex=z, z_circular=z + 2, omega_star=omega)
    exact = d.a / d.b ** 2 - 1 / d.r_m
    linear = float(stress.curvature_change(d, np.array([0.0]))[0])
    assert linear == pytest.approx(exact, rel=4 * d.w0 / d.r_m + 1e-6)


def test_bore_displacement_has_zero_mean_and_keeps_the_cosine():
    d = Design(wave_generator="cosine")
    theta = np.linspace(0, 2 * np.pi, 1000, endpoint=False)
    assert np.allclose(stress.bore_displacement(d, theta), d.w0 * np.cos(2 * theta), atol=1e-12)
    e = Design()
    assert abs(np.mean(stress.bore_displacement(e, theta))) < 1e-6 * e.w0
    assert stress.bore_displacement(e, np.array([0.0]))[0] == pytest.approx(e.w0, rel=0.01)


def _rotate(theta, s_t, s_r=0.0):
    """Tensor (xx, yy, zz, xy, yz, zx) of a hoop stress s_t and a radial s_r at polar
    angle theta clockwise from +Y (e_r = (sin, cos), e_t = (cos, -sin))."""
    er = np.array([math.sin(theta), math.cos(theta), 0.0])
    et = np.array([math.cos(theta), -math.sin(theta), 0.0])
    m = s_t * np.outer(et, et) + s_r * np.outer(er, er)
    return np.array([m[0, 0], m[1, 1], m[2, 2], m[0, 1], m[1, 2], m[2, 0]])


@given(theta=st.floats(-math.pi, math.pi), s_t=st.floats(-500, 500), s_r=st.floats(-500, 500))
def test_hoop_stress_recovers_a_rotated_tensor(theta, s_t, s_r):
    point = np.array([[10 * math.sin(theta), 10 * math.cos(theta), 0.3]])
    tensor = _rotate(theta, s_t, s_r)[None, :]
    assert stress.hoop_stress(point, tensor)[0] == pytest.approx(s_t, abs=1e-9 * (1 + abs(s_t) + abs(s_r)))


def test_von_mises_and_principal_of_known_states():
    uni = np.array([[100.0, 0, 0, 0, 0, 0]])
    shear = np.array([[0.0, 0, 0, 40.0, 0, 0]])
    assert stress.von_mises(uni)[0] == pytest.approx(100.0)
    assert stress.von_mises(shear)[0] == pytest.approx(40.0 * math.sqrt(3))
    assert stress.principal_max(shear)[0] == pytest.approx(40.0)
    assert stress.principal_max(np.array([[-5.0, -7.0, -9.0, 0, 0, 0]]))[0] == pytest.approx(-5.0)


def test_goodman():
    s = stress.StressSettings(fatigue_limit=400.0, ultimate_strength=1000.0)
    assert stress.goodman(100.0, 0.0, s) == pytest.approx(4.0)
    assert stress.goodman(100.0, -300.0, s) == pytest.approx(4.0)  # a compressive mean is not credited
    assert stress.goodman(100.0, 250.0, s) == pytest.approx(1 / (0.25 + 0.25))


@pytest.mark.parametrize("data, key", [
    ({"youngs_modulus": -1}, "stress.youngs_modulus"),
    ({"poisson_ratio": 0.5}, "stress.poisson_ratio"),
    ({"mesh": "fine"}, "stress.mesh"),
    ({"model": "cup"}, "stress.model"),
    ({"support": "cam"}, "stress.support"),
    ({"fatigue_limit": 900, "ultimate_strength": 800}, "stress.fatigue_limit"),
    ({"young": 1}, "stress.young"),
])
def test_bad_settings_are_one_line_naming_the_key(data, key):
    with pytest.raises(DesignError) as err:
        stress.StressSettings.from_dict(data)
    text = str(err.value)
    assert text.startswith(key + ":") and "\n" not in text
    assert any(w in text for w in ("<", "one of", "allowed"))  # the allowed range or choices


def test_support_follows_the_model():
    assert stress.StressSettings(model="plain").holds == "midline"
    assert stress.StressSettings().holds == "bore"
    assert stress.StressSettings(model="plain", support="bore").holds == "bore"


def test_summarize_reads_a_thin_ring_field_back():
    # a synthetic quarter ring carrying exactly thin-ring theory's hoop stress
    # sigma = E y d_kappa (y outward from the neutral radius): the figures must give it back
    d = Design(wave_generator="cosine")
    s = stress.StressSettings(model="plain")
    t, half = 0.4, 0.2
    geo = stress.Geometry(d.r_m - t / 2, d.r_m + t / 2, d.r_m + t / 2, half, 2 * math.pi / d.z_flex)
    theta = np.linspace(0, math.pi / 2, 181)
    pts, ten = [], []
    for r in (geo.bore, d.r_m, geo.root):
        for z in (0.0, half):
            for th in theta:
                sig = s.youngs_modulus * (r - d.r_m) * stress.curvature_change(d, np.array([th]))[0]
                pts.append([r * math.sin(th), r * math.cos(th), z])
                ten.append(_rotate(th, sig))
    fig = stress.summarize(d, s, geo, np.array(pts), np.array(ten))
    beam = 3 * s.youngs_modulus * t / 2 * d.w0 / d.r_m ** 2
    assert fig["ring_theory"]["check"]["theory"] == pytest.approx(beam, rel=1e-5)
    assert fig["ring_theory"]["check"]["ratio"] == pytest.approx(1.0, rel=1e-5)
    assert fig["von_mises"]["value"] == pytest.approx(beam, rel=1e-5)
    # fully reversed: the outer surface sees +beam at the major axis and -beam at the minor
    cyc = fig["cycles"]["outer"]
    assert cyc["amplitude"] == pytest.approx(beam, rel=1e-5) and abs(cyc["mean"]) < 1e-6 * beam
    assert fig["fatigue"]["safety_factor"] == pytest.approx(s.fatigue_limit / beam, rel=1e-5)
    assert fig["von_mises"]["where"] in ("bore", "outer surface")
