# freecad-harmonic: FreeCAD loads this at start-up, with or without the GUI.
# Kept thin: the workbench's code lives in the freecad_harmonic package.
from freecad_harmonic.cad import restore as _restore  # noqa: E402  (light: no numpy)

_restore.install()  # revives drives saved without the workbench; Status says when it is missing
