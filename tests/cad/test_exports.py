"""The Export command's file types (cad.exports): a name without an extension takes
the type chosen in the dialog, every type writes a file that its own reader takes
back (ezdxf, FreeCAD's STEP and STL readers, the CSV's numbers), an unknown type is
one line naming the types, and each filter proposes its own file name."""
import math
import os

import pytest

from .conftest import freecad

App = freecad()

from freecad_harmonic.cad import exports  # noqa: E402
from freecad_harmonic.core.errors import DesignError  # noqa: E402


def test_each_filter_gives_back_its_extension_and_its_name():
    for f in exports.filters().split(";;"):
        ext = exports.extension_of(f)
        assert ext in exports.FORMATS and exports.default_name(f).endswith(ext)
    assert exports.default_name("DXF (*.dxf): the bore profile") == "bore.dxf"
    assert exports.with_extension("/x/mine", "CSV (*.csv): the bore profile") == "/x/mine.csv"
    assert exports.with_extension("/x/mine.STL", "CSV (*.csv): the bore profile") == "/x/mine.STL"
    assert exports.with_extension("/x/v1.2", "SVG (*.svg)") == "/x/v1.2.svg"  # ".2" is no file type


def test_every_type_writes_what_its_reader_takes_back(drive, tmp_path):
    import ezdxf
    import Mesh
    import Part

    volume = drive.Shape.Volume
    written = {}
    for f in exports.filters().split(";;"):
        path = exports.with_extension(str(tmp_path / exports.extension_of(f)[1:]), f)
        written[os.path.splitext(path)[1]] = exports.export(drive, path)
    assert {os.path.basename(p) for p in written.values()} == {"step.step", "stl.stl", "dxf.dxf", "svg.svg",
                                                               "csv.csv"}
    assert len(ezdxf.readfile(written[".dxf"]).modelspace()) > 0
    assert Part.read(written[".step"]).Volume == pytest.approx(volume, rel=1e-6)
    assert Mesh.Mesh(written[".stl"]).isSolid()
    rows = [line.split(",") for line in open(written[".csv"]).read().split("\n")[1:] if line]
    r = [(float(x) ** 2 + float(y) ** 2) ** 0.5 for x, y, *_ in rows]
    d = drive.Proxy.result(drive).design
    assert d.r_g - 2 * d.module < min(r) < d.r_g < max(r) < d.r_g + 2 * d.module  # around the pitch circle m Z_R / 2
    assert "<svg" in open(written[".svg"]).read()


def test_an_unknown_type_is_one_line_and_writes_nothing(drive, tmp_path):
    with pytest.raises(DesignError) as err:
        exports.export(drive, str(tmp_path / "drive.iges"))
    assert err.value.parameter == "export" and "\n" not in str(err.value) and ".step" in str(err.value)
    assert not os.listdir(tmp_path)


def test_the_stl_takes_the_drives_tolerance(drive, tmp_path):
    """StlTolerance (the Export group): m / 10 gives a coarser mesh than the default
    m / 50, a dozen vertices spread over each within its tolerance of the solid, both
    closed; a
    tolerance outside m / 50 .. m / 10 is one line naming StlTolerance and its range,
    and nothing is written."""
    import Mesh
    import Part

    m = drive.Proxy.result(drive).design.module
    fine = Mesh.Mesh(exports.export(drive, str(tmp_path / "fine.stl")))
    drive.StlTolerance = m / 10
    coarse = Mesh.Mesh(exports.export(drive, str(tmp_path / "coarse.stl")))
    assert fine.isSolid() and coarse.isSolid()
    assert coarse.CountFacets < 0.8 * fine.CountFacets
    faces = drive.Shape.Faces
    for mesh, tol in ((fine, m / 50), (coarse, m / 10)):
        for p in mesh.Points[::max(1, mesh.CountPoints // 12)]:  # a dozen spread over the mesh
            # the distance to the solid, from the faces whose box grown by tol holds the
            # vertex (a face nearer than tol has to be one: the whole shape's distToShape
            # took 1.4 s a point on FreeCAD 0.20); none: farther than tol
            box = App.BoundBox(p.x - tol, p.y - tol, p.z - tol, p.x + tol, p.y + tol, p.z + tol)
            vertex = Part.Vertex(p.x, p.y, p.z)
            gap = min((f.distToShape(vertex)[0] for f in faces if f.BoundBox.intersect(box)), default=math.inf)
            assert gap <= tol * 1.01
    for bad in (m / 500, m):
        drive.StlTolerance = bad
        with pytest.raises(DesignError) as err:
            exports.export(drive, str(tmp_path / "bad.stl"))
        text = str(err.value)
        assert err.value.parameter == "StlTolerance" and "\n" not in text and "m / 50" in text and "0.1 m" in text
    assert not (tmp_path / "bad.stl").exists()
    drive.StlTolerance = 0
