"""The pancake drive's dynamic spline.

A pancake (flat) strain wave gear has a ring flexspline between two circular splines
side by side: the fixed one with Z_R teeth (the design's circular spline) and the
dynamic one with Z_D = Z_F teeth, which turns with the flexspline and is the output.
With the wave generator as input and the fixed spline held, the output turns
-(Z_R - Z_F) / Z_F of the input: the ratio i = Z_F / (Z_R - Z_F), the output against
the input's sense.

The dynamic spline's tooth space is the envelope of the flexspline tooth in the frame
that turns with it: the kinematics of :mod:`.kinematics` with Z_D in place of Z_R, so
that the spline's rotation seen from the wave generator is phi2 = (Z_F / Z_D) phi = phi
and a tooth's pose there is gamma = phi1 - phi, psi = gamma + mu: each tooth only rocks
and swings about its own place as the wave passes. :func:`view` is the design seen with
Z_D = Z_F, which the engine runs like any design.
"""
import math

import numpy as np


class DynamicView:
    """A :class:`~.design.Design` with the dynamic spline in place of the circular spline:
    z_circular = Z_D = Z_F, r_G = r_F, pitch 2 pi / Z_F; everything else is the design's."""

    def __init__(self, design):
        self._design = design

    def __getattr__(self, name):
        if name.startswith("__") or name == "_design":  # pickling asks before _design is set
            raise AttributeError(name)
        return getattr(self._design, name)

    def __reduce__(self):
        return DynamicView, (self._design,)

    @property
    def z_circular(self):
        return self._design.z_flex

    @property
    def r_g(self):
        return self._design.r_f

    @property
    def pitch_angle(self):
        return 2 * np.pi / self._design.z_flex

    @property
    def ratio(self):
        """The dynamic spline turns with the flexspline: no reduction between them."""
        return math.inf

    def replace(self, **changes):
        return DynamicView(self._design.replace(**changes))


def view(design):
    """The design as the engine sees its dynamic spline (:class:`DynamicView`)."""
    return DynamicView(design)


def output(design):
    """What the pancake drive's report says of its output: the ratio and the sign."""
    i = design.ratio
    return {"z_dynamic": design.z_flex, "ratio": i, "output_turn_per_input_turn": -1.0 / i,
            "text": f"the dynamic spline (Z_D = Z_F = {design.z_flex}) is the output: it turns "
                    f"-(Z_R - Z_F) / Z_F = {-1.0 / i:.6g} of the wave generator's turn (ratio {i:g}:1, "
                    "against the input's sense), the fixed spline (Z_R) held"}
