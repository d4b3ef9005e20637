"""Shared test set-up: the repository on sys.path, the package imported before any
test module imports numpy (so that its BLAS runs on one thread, as the command line's
does: freecad_harmonic.threads); FreeCAD found where Debian puts it."""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

import freecad_harmonic  # noqa: E402,F401  (before numpy)
import pytest  # noqa: E402
for lib in ("/usr/lib/freecad-python3/lib", "/usr/lib/freecad/lib"):
    if os.path.isdir(lib) and lib not in sys.path:
        sys.path.append(lib)


@pytest.fixture(autouse=True, scope="session")
def fem_cache(tmp_path_factory):
    """The FEM checks cache in a folder of this run only (cad.fem_checks.CACHE_ENV): a
    test never reads a figure an earlier run or the user's own cache stored; the
    programs the tests start inherit it."""
    os.environ["FH_FEM_CACHE"] = str(tmp_path_factory.mktemp("fem-cache"))
    return os.environ["FH_FEM_CACHE"]


def _children_of(pid):
    """The pids whose parent is ``pid``, read from /proc (the FreeCAD 1.0 chroot has no
    pgrep)."""
    out = []
    for name in os.listdir("/proc"):
        if name.isdigit():
            try:
                with open(f"/proc/{name}/stat") as fh:
                    fields = fh.read().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                out.append(int(name))
    return out


@pytest.fixture
def child_pids():
    """The function :func:`_children_of`, for the tests of process trees."""
    return _children_of


#: the FreeCAD version whose run of tests/run_all.sh takes the tests marked ``once_on``
#: for another version ("0.20" on the host, "1.0" in the chroot); unset, every test runs
SHARE_ENV = "FH_SHARE"


def pytest_configure(config):
    config.addinivalue_line(
        "markers", "once_on(version): tests/run_all.sh runs this test (or this case of a parametrized "
        "test) on that FreeCAD version only: its subject does not change with FreeCAD's version "
        "(CalculiX's physics, one more size of a solid the other cases build on both), and the "
        "same code runs on the other version in a twin; a run of one version alone runs both")


def pytest_collection_modifyitems(config, items):
    """Under tests/run_all.sh (SHARE_ENV set), the ``once_on`` tests of the other
    FreeCAD version are deselected: each runs once a suite, on one version."""
    share = os.environ.get(SHARE_ENV)
    if not share:
        return
    keep, drop = [], []
    for item in items:
        mark = item.get_closest_marker("once_on")
        (drop if mark is not None and mark.args[0] != share else keep).append(item)
    if drop:
        config.hook.pytest_deselected(items=drop)
        items[:] = keep
