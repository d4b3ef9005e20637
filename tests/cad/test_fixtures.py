"""Files saved by FreeCAD 0.20 and by 1.0 open on the running version, keep their
shape, and recompute to the same solid."""
import glob
import json
import os

import pytest

from .conftest import freecad

App = freecad()

# Debian's FreeCAD blocks imports of modules outside FreeCAD and its Mod folders while
# a document is restored: a script imports the package first (test_install.py shows
# the installed workbench opening the same files with nothing imported)
import freecad_harmonic.cad  # noqa: E402,F401

HERE = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "fixtures")
FIXTURES = sorted(glob.glob(os.path.join(HERE, "drive_*.json")))


@pytest.mark.parametrize("meta_path", FIXTURES, ids=[os.path.basename(p)[:-5] for p in FIXTURES])
def test_fixture_opens_and_recomputes(meta_path, tmp_path):
    import shutil

    meta = json.load(open(meta_path))
    fcstd = str(tmp_path / os.path.basename(meta_path).replace(".json", ".FCStd"))
    shutil.copy(meta_path.replace(".json", ".FCStd"), fcstd)
    doc = App.openDocument(fcstd)
    try:
        obj = doc.getObject(meta["name"])
        assert obj is not None and obj.Proxy is not None
        assert obj.Shape.Volume == pytest.approx(meta["volume"], rel=1e-9)
        obj.touch()
        doc.recompute()
        assert obj.Status == "ok", obj.Status
        assert obj.Shape.isValid()
        # the same solid as a drive built now from the same properties (the engine may
        # have improved since the file was written; the file must still drive it)
        fresh = App.newDocument("fresh")
        try:
            from freecad_harmonic.cad import make_harmonic_drive
            from freecad_harmonic.cad.schema import design_properties
            saved = {name: getattr(obj, name) for name, *_ in design_properties()}  # as the file holds them
            saved.update(ToothForm=obj.ToothForm, FaceWidth=obj.FaceWidth)
            ref = make_harmonic_drive(fresh, **saved)
            assert obj.Shape.Volume == pytest.approx(ref.Shape.Volume, rel=1e-9)
        finally:
            App.closeDocument(fresh.Name)
        for name in ("MeshingOutGap", "ShowFlexspline", "WaveGeneratorAngle"):  # restored idempotently
            assert name in obj.PropertiesList
    finally:
        App.closeDocument(doc.Name)
