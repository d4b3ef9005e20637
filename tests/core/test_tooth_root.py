"""core.tooth_root: the root fillet's radius read off an outline with a known circular
fillet, the formula's units (a tooth twice the size in every length carries half the
stress per newton), and the parts as their definitions give them on a drawn tooth.
The formula against CalculiX is in tests/cad/test_fem_checks.py."""
import math
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from freecad_harmonic.core import Design, run_design, tooth_root


def drawn_tooth(m=1.0, height=2.0, tip=0.3, flank_deg=20.0, fillet=0.3, land=0.5, points=4000):
    """A tooth outline (left root, tip, right root) of module m: a tip land of half-width
    tip m at height m, straight flanks at flank_deg to the axis, circular root fillets of
    radius fillet m tangent to the flank and to the root line, root lands of land m."""
    phi = math.radians(flank_deg)
    h, a, r = height * m, tip * m, fillet * m
    xc = a + (h - r) * math.tan(phi) + r / math.cos(phi)  # the fillet's centre (xc, r)
    touch = np.array([xc - r * math.cos(phi), r - r * math.sin(phi)])  # where it meets the flank
    n = points // 4
    top = np.column_stack([np.linspace(0.0, a, n), np.full(n, h)])
    flank = np.column_stack([np.linspace(a, touch[0], n), np.linspace(h, touch[1], n)])
    angle = np.linspace(math.pi + phi, 1.5 * math.pi, n)
    arc = np.column_stack([xc + r * np.cos(angle), r + r * np.sin(angle)])
    root = np.column_stack([np.linspace(xc, xc + land * m, n), np.zeros(n)])
    right = np.vstack([top, flank[1:], arc[1:], root[1:]])
    left = right[::-1] * [-1.0, 1.0]
    return np.vstack([left[:-1], right])


@pytest.mark.parametrize("m, fillet", [(0.2, 0.15), (0.2, 0.4), (1.0, 0.25)])
def test_fillet_radius_of_a_circular_fillet(m, fillet):
    """A circular fillet of radius r: fillet_radius reads r (its curvature over an arc
    inside the fillet is exactly 1 / r; the resampling is all it can miss by)."""
    o = drawn_tooth(m=m, fillet=fillet)
    assert tooth_root.fillet_radius(o, m) == pytest.approx(fillet * m, rel=2e-3)


def test_no_fillet_is_no_finite_radius():
    """A tooth whose lower half has no concave turn on the right side (a triangle standing
    on its base) has no fillet radius: inf, and the formula takes the smallest t / rho_f."""
    o = np.array([[-1.0, 0.0], [0.0, 2.0], [1.0, 0.0]])
    assert tooth_root.fillet_radius(o, 1.0) == math.inf
    d = SimpleNamespace(module=1.0, face_width=1.0, rim=2.0)
    assert tooth_root.root_terms(d, 0.3, 1.0, o)[3] == tooth_root.FILLET_RATIO[0]


@settings(max_examples=25, deadline=None)
@given(scale=st.floats(0.2, 5.0), alpha=st.floats(0.0, 0.8), share=st.floats(0.3, 0.95),
       fillet=st.floats(0.1, 0.5), rim=st.floats(0.6, 5.0))
def test_a_tooth_twice_the_size_carries_half_the_stress(scale, alpha, share, fillet, rim):
    """Stress per newton is 1 / (width x length): every length of the tooth (outline,
    module, rim, contact height) times k at the same face width divides it by k, and the
    face width times k does the same (each part is in 1/mm^2 but the dimensionless
    t / rho_f and m / s_R)."""
    o = drawn_tooth(fillet=fillet, points=1200)
    h = share * np.ptp(o[:, 1])
    d = SimpleNamespace(module=1.0, face_width=4.0, rim=rim)
    big = SimpleNamespace(module=scale, face_width=4.0, rim=rim * scale)
    wide = SimpleNamespace(module=1.0, face_width=4.0 * scale, rim=rim)
    base = tooth_root.root_stress(d, alpha, h, o)
    assert tooth_root.root_stress(big, alpha, h * scale, o * scale) * scale == pytest.approx(base, rel=1e-9)
    assert tooth_root.root_stress(wide, alpha, h, o) * scale == pytest.approx(base, rel=1e-12)


def test_the_parts_on_a_drawn_tooth():
    """Each part from its definition on the drawn tooth, computed here by hand: the
    root section's width at ROOT_SECTION of the height (the fillet's circle there), the
    moment cos(alpha) (y_c - y_s) - sin(alpha) x_c with x_c on the straight flank, the
    distance to the section's right end."""
    m, h_t, tip, phi, r = 1.0, 2.0, 0.3, math.radians(20.0), 0.3
    o = drawn_tooth(m=m, height=h_t, tip=tip, fillet=r)
    d = SimpleNamespace(module=m, face_width=2.0, rim=1.5)
    alpha, y = 0.35, 1.2
    bending, compression, near, ratio, rim = tooth_root.root_terms(d, alpha, y, o)
    y_s = tooth_root.ROOT_SECTION * h_t
    xc = tip + (h_t - r) * math.tan(phi) + r / math.cos(phi)
    half_t = xc - math.sqrt(r ** 2 - (r - y_s) ** 2)  # on the fillet's circle
    x_c = tip + (h_t - y) * math.tan(phi)  # on the straight flank
    moment = math.cos(alpha) * (y - y_s) - math.sin(alpha) * x_c
    assert bending == pytest.approx(6 * moment / (2.0 * (2 * half_t) ** 2), rel=1e-4)
    assert compression == pytest.approx(math.sin(alpha) / (2.0 * 2 * half_t), rel=1e-4)
    assert near == pytest.approx(1 / (2.0 * math.hypot(x_c - half_t, y - y_s)), rel=1e-4)
    assert ratio == pytest.approx(2 * half_t / r, rel=3e-3)
    assert rim == pytest.approx(m / 1.5)


def test_the_built_in_forms_have_their_fillets():
    """On the built-in forms the fillet found is the root fillet the form asks for
    (involute: its root_fillet x m) and lies within the outline's own scale."""
    r = run_design(Design(tooth={"form": "involute", "root_fillet": 0.25}))
    rho = tooth_root.fillet_radius(r.outline, r.design.module)
    assert 0.8 * 0.25 * r.design.module < rho < 1.2 * 0.25 * r.design.module


def test_outside_the_fit_it_stays_finite_and_in_tension():
    """A rim thinner than the fit's thinnest counts as that one; a contact at the root
    section keeps a finite near field; a load whose radial share outweighs its bending
    gives no negative stress."""
    o = drawn_tooth()
    thin = SimpleNamespace(module=1.0, face_width=2.0, rim=0.1)
    least = SimpleNamespace(module=1.0, face_width=2.0, rim=tooth_root.RIM_MIN)
    assert tooth_root.root_stress(thin, 0.3, 1.0, o) == tooth_root.root_stress(least, 0.3, 1.0, o)
    low = tooth_root.root_stress(least, 0.3, 0.0, o)
    assert np.isfinite(low) and low > 0
    assert tooth_root.combined([0.0, 10.0, 0.0, 2.0, 0.5]) == 0.0
