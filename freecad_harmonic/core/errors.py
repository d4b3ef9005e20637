"""The one error type the core raises for bad input, and its warning."""


class DesignError(ValueError):
    """A design parameter is invalid.

    ``parameter`` names the offending key (as in the design JSON) so that the
    command line, the FreeCAD property editor and the task panel can point at it.
    The message always says the allowed range.
    """

    def __init__(self, parameter, message):
        self.parameter = parameter
        super().__init__(f"{parameter}: {message}")


class DesignWarning(UserWarning):
    """A valid design outside the recommended range, or an input the core changed to
    use it (a trimmed outline); printed as one line."""


class Cancelled(Exception):
    """The user cancelled the work (a study's ``cancel()`` returned True, or the stress
    analysis's Cancel); the one class the runner, the FEM and the GUI share."""


class Refusal(DesignError):
    """A valid design the engine will not vouch for; ``finding`` says which kind:

    - ``"no_mesh"``: the teeth do not mesh (meshing depth <= 0, a flank without
      contact, a tooth space shallower than the tip circle);
    - ``"interference"``: the flexspline tooth penetrates the final curves beyond the
      check's limit, or is too wide for the circular-spline pitch;
    - ``"unverified"``: the final curves leave their band or fold back (the fit
      cannot follow the envelope).

    The design verdict (:mod:`.verdict`) turns each into a failing finding.
    """

    def __init__(self, parameter, message, finding):
        self.finding = finding
        super().__init__(parameter, message)
