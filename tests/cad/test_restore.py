"""A drive saved where the workbench was missing comes back alive; a FreeCAD without
the workbench reads in Status that the workbench is missing."""
import os
import subprocess
import sys
import textwrap

import pytest

from .conftest import freecad

App = freecad()

from freecad_harmonic.cad import make_harmonic_drive, restore  # noqa: E402

LIB = os.path.dirname(App.__file__) if getattr(App, "__file__", None) else "/usr/lib/freecad-python3/lib"


def _without_workbench(script, cwd):
    """Run a script in a Python that has FreeCAD but not this package."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH",)}
    code = "import sys\nsys.path = [p for p in sys.path if 'freecad_harmonic' not in p and p not in ('', '.')]\n" \
           f"sys.path.append({LIB!r})\nimport FreeCAD as App\n" + textwrap.dedent(script)
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=cwd, env=env,
                          timeout=300)


def test_lost_proxy_is_rebuilt_and_status_names_the_missing_workbench(doc, tmp_path):
    drive = make_harmonic_drive(doc, ZFlex=60, ZCircular=62, Module=0.5, FaceWidth=3.0, OmegaStar=1.1)
    assert drive.Status == "ok"
    saved = str(tmp_path / "with.FCStd")
    doc.saveAs(saved)
    assert drive.Status == "ok"  # the live status is back after the write
    dead = str(tmp_path / "without.FCStd")
    proc = _without_workbench(f"""
        doc = App.openDocument({saved!r})
        obj = doc.getObject("HarmonicDrive")
        print("PROXY", obj.Proxy is None)
        print("STATUS", obj.Status)
        doc.saveAs({dead!r})
    """, str(tmp_path))
    out = proc.stdout + proc.stderr
    assert "PROXY True" in out, out
    assert "STATUS " + restore.MISSING in out
    reopened = App.openDocument(dead)
    try:
        obj = reopened.getObject("HarmonicDrive")
        assert obj.Proxy is not None and obj.Status.startswith("revived")
        reopened.recompute()
        assert obj.Status == "ok" and obj.OmegaStar == pytest.approx(1.1) and obj.Shape.isValid()
    finally:
        App.closeDocument(reopened.Name)
