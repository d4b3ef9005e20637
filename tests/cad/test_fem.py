"""The flexspline stress analysis (FreeCAD FEM, Gmsh, CalculiX), coarse meshes.

The plain ring is checked against thin-ring theory computed here from the wave
generator's w(theta) (not through the code's own theory function), at several sizes;
the toothed ring for what a FEM result must show (tooth roots above the plain wall,
fully reversed bending, the analysis saved and reopened); missing programs for the
one line that says how to install them.
"""
import json
import os
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings as hsettings, strategies as st, HealthCheck

from .conftest import freecad

App = freecad()
from freecad_harmonic.cad import bodies, fem, fem_results  # noqa: E402
from freecad_harmonic.core import Design, run_design, stress  # noqa: E402
from freecad_harmonic.core.errors import DesignError  # noqa: E402
from freecad_harmonic.core.kinematics import wave_generator  # noqa: E402

try:
    fem.requirements()
    MISSING = None
except DesignError as exc:
    MISSING = str(exc)
needs_fem = pytest.mark.skipif(MISSING is not None, reason=f"{MISSING}")
REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def thin_ring_beam(design, wall, E):
    """E t / 2 times the curvature change at the major axis, w'' by a 5-point stencil
    of the wave generator's own neutral radius rho(theta) (independent of core.stress)."""
    wg = wave_generator(design)
    h = 1e-3
    rho = [float(wg.neutral(np.array([k * h]))[0][0]) for k in (-2, -1, 0, 1, 2)]
    w = rho[2] - design.r_m
    w2 = (-rho[0] + 16 * rho[1] - 30 * rho[2] + 16 * rho[3] - rho[4]) / (12 * h * h)
    return E * wall / 2 * -(w + w2) / design.r_m ** 2


def run(doc, design, tmp_path, **settings):
    result = curve = None  # the plain ring needs only the design
    if settings.get("model") != "plain":
        result = run_design(design)
        curve = bodies.tooth_curve(result.outline, 0.02 * design.module, design.r_m, design.module)
    s = stress.StressSettings(**settings)
    return fem.analyse(doc, design, result, curve, s, str(tmp_path / "work"))


@pytest.mark.once_on("0.20")
@needs_fem
# Z_F up to 400 (r / t = Z_F / 4 up to 100): the ring's elements grow with Z_F, 1200 teeth
# took 173 s and 386,000 nodes on the 2-core CI machine (400: 17 s), and drawn twice it
# held up the whole suite by six minutes
@given(z=st.sampled_from([80, 160, 400]), m=st.sampled_from([0.05, 0.5, 5.0, 50.0]),
       omega=st.floats(0.8, 1.2), cosine=st.booleans())
@hsettings(max_examples=4, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
def test_plain_ring_agrees_with_thin_ring_theory_at_any_size(doc, tmp_path_factory, z, m, omega, cosine):
    d = Design(module=m, z_flex=z, z_circular=z + 2, omega_star=omega,
               wave_generator="cosine" if cosine else "ellipse")
    analysis, fig, arrays = run(doc, d, tmp_path_factory.mktemp("ring"), model="plain", mesh="coarse")
    t = d.rim
    theory = thin_ring_beam(d, t, 210000.0)
    ring = fig["ring_theory"]
    assert ring["check"]["fem"] == pytest.approx(theory, rel=0.05)
    assert ring["bending_mid"] == pytest.approx(theory, rel=0.05)  # a narrow ring: a curved bar across
    assert fig["principal"]["value"] == pytest.approx(theory, rel=0.05)
    assert fig["von_mises"]["value"] == pytest.approx(theory, rel=0.05)
    # fully reversed bending: the same amplitude at both axes, nearly no mean
    cyc = fig["cycles"]["outer"]
    assert cyc["amplitude"] == pytest.approx(theory, rel=0.05) and abs(cyc["mean"]) < 0.05 * theory
    for name in [o.Name for o in doc.Objects]:
        doc.removeObject(name)


@needs_fem
def test_wide_ring_on_its_whole_bore_bends_as_a_cylindrical_shell(doc, tmp_path):
    # face width 10 mm >> sqrt(r t): the middle is held in plane strain, E / (1 - nu^2)
    d = Design()
    analysis, fig, arrays = run(doc, d, tmp_path, model="plain", mesh="coarse", ring_width=10.0, support="bore")
    theory = thin_ring_beam(d, d.rim, 210000.0) / (1 - 0.3 ** 2)
    assert fig["ring_theory"]["bending_mid"] == pytest.approx(theory, rel=0.05)


@needs_fem
def test_toothed_ring_analysis_objects_results_and_reopen(doc, tmp_path):
    d = Design()
    analysis, fig, arrays = run(doc, d, tmp_path, mesh="coarse")
    assert fig["quarter"] is True and fig["nodes"] > 10000
    assert any(o.isDerivedFrom("Fem::FemMeshObject") for o in analysis.Group)
    assert any(o.isDerivedFrom("Fem::FemResultObject") for o in analysis.Group)
    mesh = next(o for o in analysis.Group if o.Name == "StressMesh")
    assert mesh.ElementOrder == "2nd" and mesh.FemMesh.VolumeCount > 0
    assert mesh.FemMesh.TetraCount == mesh.FemMesh.VolumeCount  # tetrahedra only
    # second order: far more nodes than corners (a C3D10 mesh has about 7x nodes per corner)
    assert mesh.FemMesh.NodeCount > 4 * mesh.FemMesh.VolumeCount / 5
    result = next(o for o in analysis.Group if o.isDerivedFrom("Fem::FemResultObject"))
    assert max(result.vonMises) == pytest.approx(fig["von_mises"]["value"], rel=0.02)
    # the import's per-node steps (cad.fem_results, numpy) give FreeCAD's own on every node
    from femresult import resulttools
    tensors = zip(*(getattr(result, name) for name in fem_results.STRESS))
    theirs = np.array([(resulttools.calculate_von_mises(t), *resulttools.calculate_principal_stress_std(t))
                       for t in tensors])
    ours = np.column_stack([result.vonMises, result.PrincipalMax, result.PrincipalMed, result.PrincipalMin,
                            result.MaxShear])
    assert len(ours) == result.Mesh.FemMesh.NodeCount > 10000
    assert np.max(np.abs(ours - theirs)) <= 1e-12 * np.max(np.abs(theirs))
    lengths = resulttools.calculate_disp_abs(result.DisplacementVectors)
    assert np.max(np.abs(np.array(result.DisplacementLengths) - lengths)) <= 1e-12 * max(lengths)
    # the teeth concentrate the bending at their roots: above the bare wall's theory
    wall_theory = thin_ring_beam(d, d.rim, 210000.0)
    assert fig["von_mises"]["where"] == "tooth root"
    assert fig["von_mises"]["value"] > 1.2 * wall_theory
    root = fig["cycles"]["root"]
    assert root["major"] > 0 > root["minor"]  # tension at the major axis, compression at the minor
    assert fig["fatigue"]["safety_factor"] == pytest.approx(
        1 / (root["amplitude"] / 480.0 + max(root["mean"], 0) / 1000.0), rel=1e-9)
    path = str(tmp_path / "stress.FCStd")
    doc.saveAs(path)
    name = doc.Name
    App.closeDocument(name)
    again = App.openDocument(path)
    try:
        back = again.getObject("FlexsplineStress")
        assert back is not None and back.TypeId == "Fem::FemAnalysis"
        res = next(o for o in back.Group if o.isDerivedFrom("Fem::FemResultObject"))
        assert max(res.vonMises) == pytest.approx(fig["von_mises"]["value"], rel=0.02)
        assert again.getObject("WaveGeneratorLoad").MaxDisplacement.Value == pytest.approx(d.w0)
    finally:
        App.closeDocument(again.Name)


@needs_fem
def test_missing_gmsh_is_one_line_and_leaves_the_drive_as_it_was(doc, drive, tmp_path, monkeypatch):
    real = fem._binary
    monkeypatch.setattr(fem, "_binary", lambda name, *a: None if name == "gmsh" else real(name, *a))
    before = [o.Name for o in doc.Objects]
    volume, status = drive.CircularSplineVolume, drive.Status
    with pytest.raises(DesignError) as err:
        run(doc, Design(), tmp_path, model="plain", mesh="coarse")
    text = str(err.value)
    assert "\n" not in text and "apt-get install gmsh" in text
    assert [o.Name for o in doc.Objects] == before
    assert drive.CircularSplineVolume == volume and drive.Status == status and drive.Shape.isValid()


@needs_fem
def test_a_failing_mesher_is_one_line_and_removes_the_analysis(doc, tmp_path, monkeypatch):
    fake = tmp_path / "gmsh"
    fake.write_text("#!/bin/sh\necho 'Error   : no licence for this'\nexit 1\n")
    fake.chmod(0o755)
    real = fem._binary
    monkeypatch.setattr(fem, "_binary", lambda name, *a: str(fake) if name == "gmsh" else real(name, *a))
    with pytest.raises(DesignError) as err:
        run(doc, Design(), tmp_path, model="plain", mesh="coarse")
    assert "gmsh failed" in str(err.value) and "no licence" in str(err.value)
    assert doc.getObject("FlexsplineStress") is None and doc.getObject("StressModel") is None


@needs_fem
def test_cli_writes_report_picture_and_document(tmp_path):
    out = tmp_path / "out"
    proc = subprocess.run([sys.executable, "-m", "freecad_harmonic", "stress", "--model", "plain", "--mesh",
                           "coarse", "--out", str(out)], cwd=REPO, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    report = json.loads((out / "report.json").read_text())
    assert report["ring_theory"]["check"]["ratio"] == pytest.approx(1.0, abs=0.05)
    assert (out / "stress.png").stat().st_size > 20000
    assert (out / "stress.FCStd").exists() and (out / "calculix" / "StressMesh.inp").exists()
    assert "thin-ring check" in proc.stdout
    # the outside's stresses in MPa: the largest von Mises of the model is on its surface
    # (a bent ring; the file has the corner nodes, the report every node, the midside ones
    # too: within 1 %), and the surface closes (every edge of its triangles shared by two)
    import xml.etree.ElementTree as ET
    piece = ET.parse(out / "stress_surface.vtu").getroot().find("UnstructuredGrid/Piece")
    arrays = {a.get("Name"): np.array(a.text.split(), dtype=float) for a in piece.iter("DataArray")}
    assert 0.99 * report["von_mises"]["value"] <= arrays["von Mises stress (MPa)"].max() <= report["von_mises"]["value"]
    tri = arrays["connectivity"].astype(int).reshape(-1, 3)
    edges = np.sort(np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
    assert set(np.unique(edges, axis=0, return_counts=True)[1]) == {2}


def test_cli_bad_setting_is_one_line_exit_2(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "freecad_harmonic", "stress", "--youngs-modulus", "-5",
                           "--out", str(tmp_path / "o")], cwd=REPO, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "stress.youngs_modulus" in lines[0]
    assert not (tmp_path / "o").exists()


@pytest.mark.once_on("1.0")
@needs_fem
def test_odd_tooth_count_takes_the_whole_ring_and_both_waves_agree(doc, tmp_path):
    # Z_F odd: no mirror plane through the axes, the whole ring is solved; the two waves
    # (theta and theta + 180 deg) must then carry the same stresses (point symmetry of
    # the load; the teeth sit half a pitch apart there, so roots are compared by their
    # extremes near each axis)
    d = Design(module=0.5, z_flex=61, z_circular=63)
    analysis, fig, arrays = run(doc, d, tmp_path, mesh="coarse")
    assert fig["quarter"] is False
    pts, ten = arrays["points"], arrays["tensor"]
    hoop = stress.hoop_stress(pts, ten)
    theta = np.degrees(np.arctan2(pts[:, 0], pts[:, 1]))
    r = np.hypot(pts[:, 0], pts[:, 1])
    g = fig["geometry"]
    root = (r >= g["root"] - 1e-6) & (r <= g["root"] + 0.1 * d.module)
    pitch = 360.0 / d.z_flex
    for axis, sign in ((0.0, max), (90.0, min)):
        near = [sign(hoop[root & (np.abs(((theta - a) + 180) % 360 - 180) <= pitch)]) for a in (axis, axis + 180)]
        assert near[0] == pytest.approx(near[1], rel=0.05)


@needs_fem
def test_cancel_during_the_solve_kills_calculix_and_leaves_nothing(doc, tmp_path):
    stages = []

    def progress(fraction, stage):
        stages.append(stage)

    def cancelled():  # three polls (0.3 s) into CalculiX's run, which takes over a second
        return sum(1 for s in stages if s.startswith("solving")) >= 4

    with pytest.raises(fem.Cancelled, match="solving"):
        fem.analyse(doc, Design(), None, None, stress.StressSettings(model="plain", mesh="coarse"),
                    str(tmp_path / "work"), progress, cancelled)
    assert doc.getObject("FlexsplineStress") is None and doc.getObject("StressModel") is None
    assert not [o for o in doc.Objects if o.Name.startswith(("StressMesh", "CCX_"))]
    log = (tmp_path / "work" / "ccx.log").read_text()
    assert "Job finished" not in log  # CalculiX was stopped, not waited for


@pytest.mark.once_on("1.0")
@needs_fem
def test_cup_tooth_ring_follows_the_coning(doc, tmp_path):
    # a cup's bore follows w(z) = w0 z / L_ref: the open end bends more than the rear
    # end, by the ratio of their distances from the diaphragm, L / (L - b)
    d = Design(body_type="cup")
    analysis, fig, arrays = run(doc, d, tmp_path, mesh="coarse")
    assert fig["coned"] and fig["von_mises"]["z"] == pytest.approx(d.face_width)
    pts, ten = arrays["points"], arrays["tensor"]
    hoop = stress.hoop_stress(pts, ten)
    theta = np.degrees(np.arctan2(pts[:, 0], pts[:, 1]))
    r = np.hypot(pts[:, 0], pts[:, 1])
    bore = (r <= fig["geometry"]["bore"] + 1e-6) & (np.abs(theta) < 1.0)
    ends = [np.mean(hoop[bore & (np.abs(pts[:, 2] - z) < 1e-6)]) for z in (0.0, d.face_width)]
    length = 0.8 * d.module * d.z_flex  # the default body length, 0.8 d (README)
    assert ends[1] / ends[0] == pytest.approx(length / (length - d.face_width), rel=0.1)
