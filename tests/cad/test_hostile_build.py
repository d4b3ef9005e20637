"""Body keys and odd properties on the FreeCAD side: every body key checked before
anything is built (one line, exit 2, nothing written), invalid solids never written,
inline custom points built and carried by the document, and a saved drive whose
properties were edited to nonsense keeps its last good shape with the reason in
Status."""
import json
import os
import subprocess
import sys

import pytest

from .conftest import freecad

App = freecad()

from freecad_harmonic.cad import feature  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def build(tmp_path, design, *extra):
    cfg = tmp_path / "design.json"
    cfg.write_text(json.dumps(design))
    out = tmp_path / "out"
    proc = subprocess.run([sys.executable, "-m", "freecad_harmonic", "build", "--config", str(cfg), "--out", str(out),
                           *extra], cwd=ROOT, capture_output=True, text=True, timeout=600)
    return proc, out


@pytest.mark.parametrize("design, starts", [
    ({"outer_diameter": 1}, "outer_diameter"),
    ({"outer_diameter": 40.5}, "outer_diameter"),
    ({"body_type": "cup", "bore_diameter": 30, "hub_diameter": 10}, "bore_diameter"),
    ({"body_type": "cup", "hub_diameter": 45}, "hub_diameter"),
    ({"body_type": "cup", "bolts": 2.7}, "bolts"),
    ({"body_type": "cup", "bolts": 40, "bolt_diameter": 2}, "bolts"),
    ({"body_type": "hat", "flange_diameter": 41}, "flange_diameter"),
    ({"body_type": "cup", "diaphragm_thickness": 50}, "diaphragm_thickness"),
])
def test_body_keys_are_refused_in_one_line_and_nothing_is_written(tmp_path, design, starts):
    proc, out = build(tmp_path, design, "--flexspline")
    assert proc.returncode == 2, proc.stdout + proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"error: {starts}: "), proc.stderr
    assert "Traceback" not in proc.stderr and not out.exists()


def test_inline_custom_points_are_built_and_carried_by_the_document(tmp_path):
    with open(os.path.join(ROOT, "docs", "examples", "straight.json")) as fh:
        design = json.load(fh)
    proc, out = build(tmp_path, design)
    assert proc.returncode == 0, proc.stderr
    doc = App.openDocument(str(out / "drive.FCStd"))
    try:
        drive = doc.getObject("HarmonicDrive")
        got = [c for v in drive.CustomPointList for c in (v.x, v.y)]
        assert got == pytest.approx([c for p in design["tooth"]["points"] for c in p])
        drive.touch()
        doc.recompute()
        assert drive.Status.startswith("ok") and drive.Shape.isValid()
    finally:
        App.closeDocument(doc.Name)


@pytest.fixture(scope="module")
def saved_cup(tmp_path_factory):
    """(the FCStd of a cup drive with its flexspline, built and saved once for every
    nonsense below, its solid's volume)."""
    doc = App.newDocument("nonsense")
    try:
        drive = feature.make_harmonic_drive(doc, BodyType="cup", ShowFlexspline=True)
        assert drive.Status.startswith("ok")
        path = str(tmp_path_factory.mktemp("cup") / "drive.FCStd")
        doc.saveAs(path)
        return path, drive.Shape.Volume
    finally:
        App.closeDocument(doc.Name)


@pytest.mark.parametrize("prop, bad", [("OmegaStar", float("nan")), ("Bolts", -3), ("BoltDiameter", 30.0),
                                       ("OuterDiameter", 40.5), ("LoadTorque", float("inf"))])
def test_nonsense_properties_keep_the_last_good_shape(tmp_path, saved_cup, prop, bad):
    import shutil

    path = str(tmp_path / "drive.FCStd")
    shutil.copyfile(saved_cup[0], path)  # each nonsense on its own copy of the good document
    volume = saved_cup[1]
    doc = App.openDocument(path)
    name = doc.Name
    try:
        drive = doc.getObject("HarmonicDrive")
        setattr(drive, prop, bad)
        doc.recompute()
        assert "error" in drive.Status or "load:" in drive.Status, drive.Status
        assert drive.Shape.Volume == pytest.approx(volume)
        doc.save()  # the document still saves and reopens
    finally:
        App.closeDocument(doc.Name)
    doc = App.openDocument(path)
    App.closeDocument(doc.Name)
    assert name


def _edited(path, name, edit):
    """The FCStd at ``path`` with the XML of property ``name`` in Document.xml replaced
    by edit(xml): a file edited by hand or by another program."""
    import re
    import zipfile

    with zipfile.ZipFile(path) as z:
        items = {n: z.read(n) for n in z.namelist()}
    xml = items["Document.xml"].decode("utf-8")
    found = re.search(r'<Property name="%s" type="[^"]+"[^>]*>.*?</Property>' % name, xml, re.S)
    assert found, name
    xml = xml[:found.start()] + edit(found.group(0)) + xml[found.end():]
    items["Document.xml"] = xml.encode("utf-8")
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        for n, data in items.items():
            z.writestr(n, data)


def _saved(tmp_path, **props):
    doc = App.newDocument("edited")
    try:
        drive = feature.make_harmonic_drive(doc, ZFlex=60, ZCircular=62, Module=0.5, **props)
        assert drive.Status.startswith("ok"), drive.Status
        path = str(tmp_path / "drive.FCStd")
        doc.saveAs(path)
        return path, drive.Shape.Volume
    finally:
        App.closeDocument(doc.Name)


@pytest.mark.parametrize("name, edit", [
    ("ToothForm", lambda x: __import__("re").sub(r'<Integer value="\d+"', '<Integer value="99"', x)),
    ("BodyType", lambda x: __import__("re").sub(r'<Integer value="\d+"', '<Integer value="-5"', x)),
    ("ZFlex", lambda x: __import__("re").sub(r'value="[^"]*"', 'value="abc"', x, count=1)),
    ("OmegaStar", lambda x: __import__("re").sub(r'value="[^"]*"', 'value="nan"', x, count=1)),
])
def test_a_file_edited_to_nonsense_opens_and_keeps_its_shape(tmp_path, name, edit):
    """Enumerations out of range, text and NaN written into the file itself: the file
    opens, the drive recomputes without a traceback and either takes a valid value or
    says what is wrong in Status, keeping its saved shape."""
    path, volume = _saved(tmp_path)
    _edited(path, name, edit)
    doc = App.openDocument(path)
    try:
        drive = doc.getObject("HarmonicDrive")
        drive.touch()
        doc.recompute()
        assert "\n" not in drive.Status and "Traceback" not in drive.Status
        if not drive.Status.startswith("ok"):
            assert "error" in drive.Status, drive.Status
            assert drive.Shape.Volume == pytest.approx(volume)
        assert drive.Shape.isValid()
        doc.save()
    finally:
        App.closeDocument(doc.Name)


def test_a_missing_tooth_file_keeps_the_shape_and_names_the_file(tmp_path):
    """A custom tooth whose points file is gone when the file is reopened elsewhere."""
    points = tmp_path / "tooth.csv"
    points.write_text("x,y\n-0.30,-0.18\n-0.20,-0.18\n-0.09,0.16\n0.09,0.16\n0.20,-0.18\n0.30,-0.18\n")
    doc = App.newDocument("missing")
    try:
        drive = feature.make_harmonic_drive(doc, ToothForm="custom", CustomPoints=str(points))
        assert drive.Status.startswith("ok"), drive.Status
        path = str(tmp_path / "drive.FCStd")
        doc.saveAs(path)
        volume = drive.Shape.Volume
    finally:
        App.closeDocument(doc.Name)
    points.unlink()
    doc = App.openDocument(path)
    try:
        drive = doc.getObject("HarmonicDrive")
        drive.touch()
        doc.recompute()
        assert "error" in drive.Status and "tooth.csv" in drive.Status and "\n" not in drive.Status, drive.Status
        assert drive.Shape.Volume == pytest.approx(volume) and drive.Shape.isValid()
    finally:
        App.closeDocument(doc.Name)


def test_the_readmes_first_command_writes_what_it_says(tmp_path):
    """The build of the README's first command, as written there (from a fresh folder):
    exit 0 and every file its comment names in ./out/default, the wave generator as
    its cam and bearing."""
    import re
    import Part

    text = open(os.path.join(ROOT, "README.md"), encoding="utf-8").read()
    line = next(l for l in text.splitlines() if l.startswith("apt-get update"))
    command = line.split("&&")[-1].split()
    assert command[:3] == ["/usr/bin/python3", "-m", "freecad_harmonic"]
    env = dict(os.environ, PYTHONPATH=ROOT)
    proc = subprocess.run([sys.executable] + command[1:], cwd=tmp_path, capture_output=True, text=True,
                          timeout=900, env=env)
    assert proc.returncode == 0, proc.stderr
    out = tmp_path / re.search(r"--out (\S+)", line).group(1)
    for name in ("drive.FCStd", "circular_spline.step", "flexspline.step", "wave_generator.step", "bore.dxf",
                 "report.json", "envelope.png"):
        assert (out / name).stat().st_size > 0, name
    assert len(Part.read(str(out / "wave_generator.step")).Solids) == 2
    assert "interference of the solids: none" in proc.stdout


def test_the_printable_example_builds_as_the_readme_says(tmp_path):
    """docs/examples/printable.json through the build line of docs/examples.md: the flexspline's
    bore is the bearing's 90 mm outer ring, the cam's perimeter the 70 mm inner ring's
    (the bearing keeps its length on the cam), the built solids do not interfere and
    the circular spline's and flexspline's STL are closed meshes."""
    import math
    import Mesh
    from freecad_harmonic.core import Design

    data = json.load(open(os.path.join(ROOT, "docs", "examples", "printable.json")))
    assert set(data.pop("stress")) == {"youngs_modulus", "poisson_ratio", "ultimate_strength", "fatigue_limit"}
    d = Design.from_dict(data)
    assert 2 * (d.r_m + d.bore_offset) == pytest.approx(90.0, abs=1e-3)
    cam = 2 * math.pi * (d.r_m - (d.bearing - d.bore_offset))
    assert cam == pytest.approx(math.pi * 70.0, rel=1e-4)
    text = open(os.path.join(ROOT, "docs", "examples.md"), encoding="utf-8").read()
    line = next(l for l in text.splitlines() if "printable.json" in l and " build " in l)
    command = line.split()
    out = tmp_path / command[command.index("--out") + 1]
    command[command.index("--out") + 1] = str(out)  # the repository's own docs/examples, the output here
    proc = subprocess.run([sys.executable] + command[1:], cwd=ROOT, capture_output=True, text=True, timeout=900,
                          env=dict(os.environ, PYTHONPATH=ROOT))
    assert proc.returncode == 0, proc.stderr
    assert "interference of the solids: none" in proc.stdout
    for name in ("circular_spline", "flexspline", "wave_generator_cam", "wave_generator_bearing"):
        mesh = Mesh.Mesh(str(out / f"{name}.stl"))
        assert mesh.isSolid() and not mesh.hasNonManifolds(), name
        assert (out / f"{name}.stl").stat().st_size < 5e6
    assert not (out / "wave_generator.stl").exists()  # its two parts touch: one closed mesh each
