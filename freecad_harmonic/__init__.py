"""freecad-harmonic: conjugate circular splines for strain wave gears.

Layers: :mod:`freecad_harmonic.core` (numpy/scipy, no FreeCAD),
:mod:`freecad_harmonic.report` (files and plots), :mod:`freecad_harmonic.cad`
(FreeCAD shapes and the feature, headless), and the GUI layer (loaded only with
the GUI).
"""
from .threads import single_threaded

#: how the BLAS was held to one thread (:mod:`.threads`), before numpy is imported
BLAS_THREADS = single_threaded()

from .core.version import VERSION as __version__  # noqa: E402,F401

#: functions called with every new Harmonic Drive object; the GUI start-up
#: (InitGui.py) registers the view provider here, so that the CAD layer never
#: imports the GUI layer
def make_harmonic_drive(doc=None, **properties):
    """Create a parametric Harmonic Drive in a FreeCAD document (see cad.feature)."""
    from .cad import make_harmonic_drive as make

    return make(doc, **properties)

