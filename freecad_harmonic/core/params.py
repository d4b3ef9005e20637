"""Parameter specifications: one table serves validation, the command-line help,
the report and (in the CAD layer) the FreeCAD properties.

A :class:`Param` knows its JSON key, default, unit, meaning and allowed range,
and turns a raw value into a checked one or raises :class:`DesignError` naming
the key and the range.
"""
import math
import re
from dataclasses import dataclass

from .errors import DesignError


@dataclass(frozen=True)
class Param:
    key: str
    default: object
    unit: str
    doc: str
    kind: type = float
    low: float = None
    high: float = None
    low_open: bool = False
    high_open: bool = False
    choices: tuple = None
    #: the group of the FreeCAD property (cad.schema): where the key is shown
    group: str = "Engine"

    def label(self):
        """A short label in words with its unit, from the doc: parentheses and "/ m"
        dropped, cut at the first ';', ' = ' or ', ', a leading symbol ("e: ...") moved
        to the end; e.g. "Convex arc centre, distance left of the tooth axis [x module]"."""
        text = re.sub(r" \([^)]*\)", "", self.doc).replace(" / m", "")
        for cut in ("; ", " = ", ", "):
            text = text.split(cut, 1)[0]
        symbol = re.match(r"^(\w{1,3}): (.*)$", text)
        text = f"{symbol.group(2)} {symbol.group(1)}" if symbol else text.replace(": ", ", ")
        text = text[:1].upper() + text[1:]
        unit = {"mm": " [mm]", "deg": " [°]", "m": " [x module]", "h": " [x tooth height]"}.get(self.unit, "")
        return text + unit

    def words(self):
        """The label without its unit: what messages name the parameter by."""
        return re.sub(r" \[[^]]*\]$", "", self.label())

    def range_text(self):
        """Human-readable allowed range, used in every error message."""
        if self.choices:
            return "one of " + ", ".join(repr(c) for c in self.choices)
        lo = "" if self.low is None else f"{self.low:g} {'<' if self.low_open else '<='} "
        hi = "" if self.high is None else f" {'<' if self.high_open else '<='} {self.high:g}"
        unit = {"": "", "1": "", "m": " (multiples of the module)", "h": " (fractions of the flexspline tooth height)",
                "Z_F": " (share of the flexspline teeth)"}.get(self.unit, f" {self.unit}")
        kind = "an integer" if self.kind is int else "a number"
        if not lo and not hi:
            return kind
        return f"{kind}, {lo}{self.key}{hi}{unit}"

    def check(self, value):
        """Return ``value`` coerced to the parameter's kind, or raise DesignError."""
        if self.choices:
            if value not in self.choices:
                raise DesignError(self.key, f"{value!r} is not allowed: {self.range_text()}")
            return value
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise DesignError(self.key, f"{str(value)[:40]!r} is not {self.range_text()}")
        try:
            finite = math.isfinite(float(value))
        except OverflowError:  # an integer too large for a float
            finite = False
        if not finite:
            raise DesignError(self.key, f"{str(value)[:20]} is not a finite number: {self.range_text()}")
        if self.kind is int:
            if float(value) != int(value):
                raise DesignError(self.key, f"{value!r} is not {self.range_text()}")
            value = int(value)
        else:
            value = float(value)
            if not math.isfinite(value):
                raise DesignError(self.key, f"{value!r} is not finite: {self.range_text()}")
        bad_low = self.low is not None and (value <= self.low if self.low_open else value < self.low)
        bad_high = self.high is not None and (value >= self.high if self.high_open else value > self.high)
        if bad_low or bad_high:
            raise DesignError(self.key, f"{value:g} is out of range: {self.range_text()}")
        return value


def check_all(specs, values, where):
    """Check a dict against a list of specs; unknown keys are errors.

    Returns a new dict with every key of ``specs`` (defaults filled in).
    ``where`` prefixes the parameter name in errors (``"tooth."`` for tooth keys).
    """
    known = {p.key: p for p in specs}
    for key in values:
        if key not in known:
            raise DesignError(where + key, "unknown key; allowed keys: " + ", ".join(sorted(known)))
    out = {}
    for p in specs:
        raw = values.get(p.key, p.default)
        try:
            out[p.key] = p.check(raw)
        except DesignError as exc:
            raise DesignError(where + p.key, str(exc).split(": ", 1)[1]) from None
    return out


def module_share(name, value, module, divisor, low, high):
    """A length (mm) that follows the module, such as a tolerance: ``value``, or
    m / ``divisor`` when it is 0; outside ``low`` m .. ``high`` m one DesignError line
    naming ``name``, both forms of the default and the range in mm."""
    if not value:
        return module / divisor
    lo, hi = low * module, high * module
    if not lo <= value <= hi:
        raise DesignError(name, f"{value:g} mm: allowed 0 (= m / {divisor:g}) or "
                          f"{low:g} m <= {name} <= {high:g} m ({lo:g} to {hi:g} mm)")
    return value
