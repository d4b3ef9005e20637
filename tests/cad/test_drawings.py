"""TechDraw pages (cad.drawings): the drawings command of docs/engine.md builds them, the saved
document reopens with them, every view has edges, the outlines are the parts' real
sections, and an edit of the drive reaches the gear data table."""
import math
import os
import re
import subprocess
import sys

import pytest

from .conftest import freecad

App = freecad()

from freecad_harmonic.cad import drawings, shapes  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _cells(view):
    """The texts of a DrawViewSpreadsheet's symbol, in order."""
    return re.findall(r">([^<>]+)</text>", view.Symbol)


def _table(page):
    return next(v for v in page.Views if v.isDerivedFrom("TechDraw::DrawViewSpreadsheet"))


def _value(page, label):
    """The table's value cell of the row ``label``."""
    cells = _cells(_table(page))
    half = len(cells) // 2
    return cells[half + cells[:half].index(label)]


@pytest.mark.parametrize("size, space, expected", [(44.44, 130, 2.0), (400.0, 130, 0.2), (0.94, 110, 100.0),
                                                   (130.0, 130, 1.0), (27.0, 130, 2.0), (1300.0, 130, 0.1)])
def test_nice_scale_is_the_largest_preferred_scale_that_fits(size, space, expected):
    scale = drawings.nice_scale(size, space)
    assert scale == pytest.approx(expected)
    mantissa = scale / 10 ** math.floor(math.log10(scale) + 1e-12)
    assert round(mantissa, 9) in (1.0, 2.0, 5.0)
    assert size * scale <= space * (1 + 1e-12)


def test_the_readmes_drawings_command_makes_pages_that_reopen_and_follow_the_drive(tmp_path):
    """The drawings line of docs/engine.md (the README's contents lead there):
    drive.FCStd holds the circular-spline and flexspline pages; reopened, every part view has visible edges; the outline faces are the
    parts' sections (area x length = the solid's volume, one outer and one inner wire,
    no sector seams); the detail holds the teeth near +Y only; the table shows the
    drive's module, tooth counts and gauge pins dimension, and after a backlash edit
    the new pins dimension."""
    text = open(os.path.join(ROOT, "docs", "engine.md"), encoding="utf-8").read()
    line = next(l for l in text.splitlines() if " build " in l and "--drawings" in l)
    command = line.split()
    out = tmp_path / "drawings"
    command[command.index("--out") + 1] = str(out)
    proc = subprocess.run([sys.executable] + command[1:], cwd=ROOT, capture_output=True, text=True, timeout=900,
                          env=dict(os.environ, PYTHONPATH=ROOT))
    assert proc.returncode == 0, proc.stderr
    doc = App.openDocument(str(out / "drive.FCStd"))
    try:
        drive = doc.getObject("HarmonicDrive")
        pages = {p.Name: p for p in doc.findObjects("TechDraw::DrawPage")}
        for page in pages.values():  # a view's lines are not saved: drawn again from the saved outlines
            for view in page.Views:
                view.touch()
        doc.recompute()
        assert set(pages) == {"CircularSplineDrawing", "FlexsplineDrawing"}
        for page in pages.values():
            assert drawings.page_problem(page) is None
        d = drive.Proxy.result(drive).design
        cs = doc.getObject("CircularSplineOutline")
        fs = doc.getObject("FlexsplineOutline")
        assert len(cs.Shape.Faces) == 1 and len(cs.Shape.Wires) == 2
        # the outline's area (Green's rule on every knot span; OCC's Area of these faces is
        # 6 % off) times the length is the solid's volume: every tooth space is in it
        assert shapes.section_area(cs.Shape) * cs.Length.Value == pytest.approx(drive.CircularSplineVolume.Value, rel=1e-9)
        made, volume = drive.Proxy.flexspline_shape(drive, drive.Proxy.result(drive))
        assert shapes.section_area(fs.Shape) * fs.Length.Value == pytest.approx(volume, rel=1e-9)
        assert len(fs.Shape.Faces) == 1 and len(fs.Shape.Wires) == 2
        # the detail: edges within a pitch and a half of the tooth space on +Y only
        detail = doc.getObject("CircularSplineProfileOutline")
        reach = drawings.DETAIL_PITCHES * math.pi * d.module
        for edge in detail.Shape.Edges:
            mid = edge.valueAt((edge.FirstParameter + edge.LastParameter) / 2)
            assert math.hypot(mid.x, mid.y - d.r_g) < reach
        assert 3 <= len(detail.Shape.Edges) < len(cs.Shape.Edges) / 10
        page = pages["CircularSplineDrawing"]
        assert _value(page, "Module m") == f"{d.module:g} mm"
        assert _value(page, "Teeth Z_R") == str(d.z_circular)
        assert _value(page, "Mating flexspline teeth Z_F") == str(d.z_flex)
        before = drive.GaugePinsCircularSpline.Value
        assert float(_value(page, "Dimension between 2 pins").split()[0]) == pytest.approx(before, abs=6e-5)
        assert float(_value(page, "Outer diameter").split()[0]) == pytest.approx(cs.Shape.BoundBox.XLength, abs=6e-4)
        fpage = pages["FlexsplineDrawing"]
        assert float(_value(fpage, "Dimension over 2 pins (as made)").split()[0]) == pytest.approx(
            drive.GaugePinsFlexspline.Value, abs=6e-5)
        drive.Backlash = 0.02
        doc.recompute()
        after = drive.GaugePinsCircularSpline.Value
        assert after > before + 0.01  # a wider tooth space: the pins sit deeper
        assert float(_value(page, "Dimension between 2 pins").split()[0]) == pytest.approx(after, abs=6e-5)
        assert drawings.page_problem(page) is None
    finally:
        App.closeDocument(doc.Name)
