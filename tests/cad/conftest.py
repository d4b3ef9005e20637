"""FreeCAD fixtures. Without FreeCAD every test module here is skipped, each with
the reason (the core tests still run): the modules import FreeCAD through
:func:`freecad`, never at the top."""
import pytest

REASON = "FreeCAD cannot be imported (install Debian's freecad; tests/conftest.py adds its library path)"


def freecad():
    """The FreeCAD module, or skip the calling module with the reason."""
    return pytest.importorskip("FreeCAD", reason=REASON)


@pytest.fixture
def doc():
    App = freecad()
    d = App.newDocument("fh_test")
    name = d.Name
    yield d
    if name in App.listDocuments():  # a test may have closed and reopened it
        App.closeDocument(name)


@pytest.fixture
def drive(doc):
    from freecad_harmonic.cad import make_harmonic_drive
    return make_harmonic_drive(doc)
