"""The feature's one property table (cad.schema): every property a drive carries is a
row of it, a design survives the round trip design -> properties -> design for every
tooth form, and a design key added to the engine's table becomes a property with its
group and unit, read into the design, with no other change."""
import pytest

from .conftest import freecad

App = freecad()

from freecad_harmonic.cad import schema  # noqa: E402
from freecad_harmonic.cad.feature import HarmonicDrive  # noqa: E402
from freecad_harmonic.core import design as core_design  # noqa: E402
from freecad_harmonic.core.params import Param  # noqa: E402
from freecad_harmonic.core.teeth import FORMS  # noqa: E402


def _bare(doc):
    obj = doc.addObject("Part::FeaturePython", "Drive")
    HarmonicDrive(obj)  # the proxy adds its properties; no recompute
    return obj


def test_every_property_of_a_drive_is_a_row_of_the_table(doc):
    obj = _bare(doc)
    table = {name for name, *_ in schema.rows()} | {name for name, *_ in schema.HIDDEN}
    own = set(obj.PropertiesList) - set(doc.addObject("Part::FeaturePython", "Plain").PropertiesList)
    own -= {p for p in own if p.startswith("Attach") or p in ("MapMode", "MapReversed", "MapPathParameter",
                                                             "Support", "AttachmentSupport", "AttachmentOffset")}
    assert own == table
    for name in schema.output_names():
        assert obj.getEditorMode(name) == ["ReadOnly"], name
    assert obj.getEditorMode("SketchSignature") == ["Hidden"]


@pytest.mark.parametrize("form", [f for f in FORMS if f != "custom"])
def test_a_design_survives_the_round_trip_for_every_form(doc, form):
    params = FORMS[form].PARAMS
    data = {"module": 0.5, "z_flex": 100, "z_circular": 102, "omega_star": 1.1, "body_type": "cup",
            "tooth": {"form": form, **{p.key: (p.low + p.high) / 2 if p.low is not None and p.high is not None
                                       else p.default for p in params}}}
    obj = _bare(doc)
    for name, v in schema.properties_from_design(data).items():
        setattr(obj, name, v)
    back = schema.design_dict(obj)
    assert back["tooth"] == pytest.approx(data["tooth"]) if params else back["tooth"] == data["tooth"]
    for key in ("module", "z_flex", "z_circular", "omega_star", "body_type"):
        assert back[key] == pytest.approx(data[key]) if key != "body_type" else back[key] == data[key]
    assert set(back) - {"tooth"} == {p.key for p in core_design.PARAMS}


def test_inline_custom_points_and_a_file_round_trip(doc):
    obj = _bare(doc)
    pts = [[-0.2, -0.3], [-0.1, 0.1], [0.1, 0.1], [0.2, -0.3]]
    for name, v in schema.properties_from_design({"tooth": {"form": "custom", "points": pts, "mirror": False}}).items():
        setattr(obj, name, v)
    assert schema.design_dict(obj)["tooth"] == {"form": "custom", "points": pts}
    obj.CustomPointList = []
    obj.CustomPoints = "/tmp/tooth.csv"
    assert schema.design_dict(obj)["tooth"] == {"form": "custom", "file": "/tmp/tooth.csv"}


def test_a_new_design_key_is_one_row_of_the_engine_table(doc, monkeypatch):
    """A Param appended to core.design.PARAMS is a Distance property in its group, with
    its default, its doc and range as the tooltip, read into the design dict and
    written back; the task panel and the drawings take the same design_properties."""
    extra = Param("test_shim", 0.125, "mm", "shim under the test", low=0.0, high=2.0, group="Gear")
    monkeypatch.setattr(core_design, "PARAMS", core_design.PARAMS + [extra])
    monkeypatch.setattr(schema, "PARAMS", core_design.PARAMS)
    obj = _bare(doc)
    assert obj.getTypeIdOfProperty("TestShim") == "App::PropertyDistance"
    assert obj.getGroupOfProperty("TestShim") == "Gear"
    assert obj.TestShim.Value == pytest.approx(0.125)
    assert "0 <= test_shim <= 2" in obj.getDocumentationOfProperty("TestShim")
    assert schema.design_dict(obj)["test_shim"] == pytest.approx(0.125)
    assert schema.properties_from_design({"test_shim": 0.5})["TestShim"] == 0.5


def test_apply_is_one_undo_step_and_sets_only_what_changed(doc):
    obj = _bare(doc)
    doc.UndoMode = 1
    before = obj.OmegaStar
    changed = schema.apply(obj, {"OmegaStar": 1.15, "Module": obj.Module.Value}, "Edit")
    assert changed == ["OmegaStar"]
    assert obj.OmegaStar == pytest.approx(1.15)
    doc.undo()
    assert obj.OmegaStar == pytest.approx(before)


def test_a_length_of_an_older_file_becomes_a_distance_and_a_negative_module_is_named(doc):
    """An older file's Module was an App::PropertyLength (it clamps -1 to 0): restored,
    it is a Distance with its value and expression kept; -1 mm typed is refused as -1,
    in one line, the shape kept."""
    obj = _bare(doc)
    obj.removeProperty("Module")
    obj.addProperty("App::PropertyLength", "Module", "Gear", "old")
    obj.Module = 0.25
    obj.setExpression("Module", "0.125 * 2")
    obj.Proxy.onDocumentRestored(obj)
    assert obj.getTypeIdOfProperty("Module") == "App::PropertyDistance"
    doc.recompute()
    assert obj.Module.Value == pytest.approx(0.25) and ("Module", "0.125 * 2") in obj.ExpressionEngine
    assert obj.Status.startswith("ok")
    volume = obj.Shape.Volume
    obj.setExpression("Module", None)
    obj.Module = -1
    doc.recompute()
    assert obj.Status == "error: module: -1 is out of range: a number, 0.05 <= module <= 50 mm"
    assert obj.Shape.Volume == pytest.approx(volume)
