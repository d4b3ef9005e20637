"""Pins dimensions against independent computations: the classic over-pins formula of
an involute gear (ISO 21771: inv alpha_M = inv alpha + d_p / d_b - pi / (2 Z) for a
tooth of thickness pi m / 2) and its derivative for the sensitivity; on any tooth and
on the circular spline, the pin circle checked with shapely to touch both flanks and
cut neither."""
import numpy as np
import pytest
from scipy.optimize import brentq
from shapely.geometry import LineString, Point

from freecad_harmonic.core import Design, pins, run_design


def _inv(x):
    return np.tan(x) - x


def _classic(m, z, alpha, d_pin, thickness):
    """(M, centre radius) over two pins of an external involute gear."""
    d_b = m * z * np.cos(alpha)
    rhs = thickness / (m * z) + _inv(alpha) + d_pin / d_b - np.pi / z
    alpha_m = brentq(lambda a: _inv(a) - rhs, 1e-9, 1.5)
    radius = d_b / 2 / np.cos(alpha_m)
    c = 1.0 if z % 2 == 0 else np.cos(np.pi / (2 * z))
    return 2 * radius * c + d_pin, radius


@pytest.mark.parametrize("z_flex", [200, 201, 61])
def test_involute_flexspline_over_pins_is_the_classic_formula(z_flex):
    d = Design.from_dict({"z_flex": z_flex, "z_circular": z_flex + 2, "tooth": {"form": "involute"}})
    f = pins.flexspline(run_design(d))
    alpha, m = np.radians(20.0), d.module
    dimension, radius = _classic(m, z_flex, alpha, f["pin_diameter"], np.pi * m / 2)
    assert f["centre_radius"] == pytest.approx(radius, abs=2e-4 * m)
    assert f["dimension"] == pytest.approx(dimension, abs=4e-4 * m)
    # a normal offset delta of both flanks thickens the tooth at the pitch circle by 2 delta / cos(alpha)
    delta = 1e-4 * m
    thicker, _ = _classic(m, z_flex, alpha, f["pin_diameter"], np.pi * m / 2 + 2 * delta / np.cos(alpha))
    assert f["sensitivity"] == pytest.approx((thicker - dimension) / delta, rel=2e-3)


@pytest.mark.parametrize("tooth", [{"form": "double_arc"}, {"form": "involute"}, {"form": "s_tooth"}])
def test_the_pins_touch_both_flanks_and_cut_nothing(tooth):
    r = run_design(Design(tooth=tooth))
    d = r.design
    cs = pins.circular_spline(r)
    # the circular spline: the pin on the space's axis within a hair (symmetric teeth), touching the
    # fitted profile (d_p / 2 from it) and inside the space
    profile = LineString(r.profile)
    centre = Point(0.0, cs["centre_radius"])  # on the space's axis (symmetric teeth)
    assert profile.distance(centre) == pytest.approx(cs["pin_diameter"] / 2, abs=1e-4 * d.module)
    assert np.hypot(*np.asarray(r.profile).T).min() < cs["centre_radius"]  # inside the space, above the tip circle
    assert cs["dimension"] == pytest.approx(2 * cs["centre_radius"] - cs["pin_diameter"], abs=1e-12)
    # the flexspline: the centre midway between tooth 0 and the next, d_p / 2 from both teeth's outlines
    fs = pins.flexspline(r)
    gear = r.outline + [0.0, d.r_m]
    a = 2 * np.pi / d.z_flex
    nxt = gear @ np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    half = np.pi / d.z_flex
    c = Point(fs["centre_radius"] * np.sin(half), fs["centre_radius"] * np.cos(half))
    for teeth in (gear, nxt):
        assert LineString(teeth).distance(c) == pytest.approx(fs["pin_diameter"] / 2, abs=1e-4 * d.module)
    assert fs["dimension"] == pytest.approx(2 * fs["centre_radius"] + fs["pin_diameter"], abs=1e-12)
    assert 1.0 < cs["sensitivity"] < 100 and 1.0 < fs["sensitivity"] < 100


def test_pins_of_a_sharp_asymmetric_tooth_scale_with_the_module():
    """The asymmetric example at m = 0.05 and m = 50 (outline and rim scaled alike): the
    pin diameters and dimensions scale by the module ratio, the sensitivities stay."""
    import json
    import os

    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    with open(os.path.join(root, "docs", "examples", "asymmetric.json")) as f:
        base = json.load(f)
    found = []
    for m in (0.05, 50.0):
        k = m / base["module"]
        tooth = dict(base["tooth"], points=[[x * k, y * k] for x, y in base["tooth"]["points"]])
        found.append(pins.figures(run_design(Design.from_dict(dict(base, module=m, tooth=tooth,
                                                                    rim_thickness=base["rim_thickness"] * k)))))
    small, large = found
    for part in ("circular_spline", "flexspline"):
        for key in ("pin_diameter", "centre_radius", "dimension"):
            assert large[part][key] == pytest.approx(1000 * small[part][key], rel=1e-6), (part, key)
        assert large[part]["sensitivity"] == pytest.approx(small[part]["sensitivity"], rel=1e-6)


@pytest.mark.parametrize("z_flex", [200, 61])
def test_the_standard_pin_over_an_involute_flexspline_is_the_classic_formula(z_flex):
    """The gauge pin (the ideal diameter rounded to PIN_STEP) seated by its own search:
    its dimension is the classic formula's for that diameter."""
    d = Design.from_dict({"z_flex": z_flex, "z_circular": z_flex + 2, "tooth": {"form": "involute"}})
    f = pins.flexspline(run_design(d))
    std = f["standard"]
    assert std["pin_diameter"] == pytest.approx(round(f["pin_diameter"] / pins.PIN_STEP) * pins.PIN_STEP, abs=1e-12)
    dimension, radius = _classic(d.module, z_flex, np.radians(20.0), std["pin_diameter"], np.pi * d.module / 2)
    assert std["centre_radius"] == pytest.approx(radius, abs=2e-4 * d.module)
    assert std["dimension"] == pytest.approx(dimension, abs=4e-4 * d.module)


@pytest.mark.parametrize("config, module", [(None, None), ("asymmetric.json", None), (None, 0.05), (None, 50.0)])
def test_the_standard_pins_touch_both_flanks_and_cut_nothing(config, module):
    """On the default and the asymmetric example, and at both ends of the module range
    (at m 0.05 a 0.01 mm step is a sixth of the pin): each gauge pin differs from the
    ideal one by at most half a step, and its circle (shapely) is d / 2 from both flanks
    of its space and from everything else no nearer."""
    import json
    import os

    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    data = {}
    if config:
        with open(os.path.join(root, "docs", "examples", config)) as f:
            data = json.load(f)
    if module:
        data["module"] = module
    r = run_design(Design.from_dict(data))
    d = r.design
    cs, fs = pins.circular_spline(r), pins.flexspline(r)
    profile = np.asarray(r.profile)
    theta = np.arctan2(profile[:, 0], profile[:, 1])
    gear = r.outline + [0.0, d.r_m]
    a = 2 * np.pi / d.z_flex
    nxt = gear @ np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    for part, flanks, whole in ((cs, (profile[theta > 0], profile[theta < 0]), [profile]),
                                (fs, (gear, nxt), [gear, nxt])):
        std = part["standard"]
        assert abs(std["pin_diameter"] - part["pin_diameter"]) <= pins.PIN_STEP / 2 + 1e-12
        centre = Point(*std["centre"])
        assert np.hypot(*std["centre"]) == pytest.approx(std["centre_radius"], abs=1e-12)
        half = std["pin_diameter"] / 2
        for flank in flanks:
            assert LineString(flank).distance(centre) == pytest.approx(half, abs=1e-6 * d.module)
        for line in whole:
            assert LineString(line).distance(centre) > half - 1e-6 * d.module
        assert 1.0 < std["sensitivity"] < 100
