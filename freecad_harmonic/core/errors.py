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
