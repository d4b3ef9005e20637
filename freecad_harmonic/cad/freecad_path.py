"""Make ``import FreeCAD`` work from Debian's /usr/bin/python3 (library use)."""
import os
import sys

CANDIDATES = ("/usr/lib/freecad-python3/lib", "/usr/lib/freecad/lib", "/usr/share/freecad/lib")


def ensure():
    """Import and return the FreeCAD module, adding Debian's library folder if needed."""
    try:
        import FreeCAD  # noqa: F401
    except ImportError:
        for path in CANDIDATES:
            if os.path.isdir(path) and path not in sys.path:
                sys.path.append(path)
        import FreeCAD  # noqa: F401
    return sys.modules["FreeCAD"]


def add_resource_paths(*folders):
    """Put FreeCAD's Mod/<folder> (and Ext, for its PySide shim) on sys.path, as
    freecadcmd does itself: library use needs them for FEM's and Assembly's Python."""
    import FreeCAD

    for sub in [("Mod", f) for f in folders] + [("Ext",)]:
        path = os.path.join(FreeCAD.getResourceDir(), *sub)
        if os.path.isdir(path) and path not in sys.path:
            sys.path.append(path)
