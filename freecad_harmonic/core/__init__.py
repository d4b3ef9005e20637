"""Pure numerical core of freecad-harmonic (numpy/scipy only, never FreeCAD).

Layers inside the core, each module with one job:

- :mod:`.design`      the design parameters, their validation and derived values
- :mod:`.teeth`       flexspline tooth outlines in the neutral-layer frame
- :mod:`.kinematics`  wave-generator models: the pose of a tooth at angle phi
- :mod:`.thinring`    thin-ring shapes of roller and disc wave generators
- :mod:`.envelope`    the swept family and its outer boundary (polar / Cartesian)
- :mod:`.toothspace`  tip circle, root clearance and backlash: the final space
- :mod:`.fitting`     polynomial, B-spline and interpolating-spline fits
- :mod:`.figures`     the meshing figures a designer reads
- :mod:`.pipeline`    one call that runs all of the above
- :mod:`.study`       studies of any parameter, and maps of two
- :mod:`.load`, :mod:`.ratings`  the loaded mesh and what it is rated by
"""
from .errors import DesignError
from .design import Design
from .pipeline import run_design

__all__ = ["DesignError", "Design", "run_design"]
