"""The checks every parameter dataclass makes: a named error with the allowed range."""

from __future__ import annotations

import math
import reprlib

_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxstring, _REPR.maxother = 2, 40, 40


def excerpt(value) -> str:
    """A short repr of ``value`` for messages: nested or long values are cut (``reprlib``),
    so a hostile value (a YAML alias bomb) is never expanded into a message."""
    return _REPR.repr(value)


class ParameterError(ValueError):
    """A parameter out of its allowed range. ``field`` is the dataclass field (dotted for a
    nested one, e.g. ``roll.amplitude``) so that a caller, such as the scenario loader, can
    name its own key for it."""

    def __init__(self, name: str, allowed: str, value, field: str | None = None):
        super().__init__(f"{name} must be {allowed}; got {excerpt(value)}")
        self.field = field if field is not None else name
        self.name, self.allowed, self.value = name, allowed, value

    def within(self, owner: str, field: str) -> ParameterError:
        """The same error, said of ``owner`` (e.g. a study's ``controllers[1] (thesis)``),
        its field ``field`` (the file's key)."""
        return ParameterError(f"{owner}: {self.name}", self.allowed, self.value, field)


def require(condition: bool, name: str, allowed: str, value, field: str | None = None) -> None:
    """Raise ``ParameterError`` naming the parameter, its allowed range and the value given;
    ``field`` is the dataclass field it concerns (default: ``name``)."""
    if not condition:
        raise ParameterError(name, allowed, value, field)


def finite(x) -> bool:
    try:
        return math.isfinite(float(x))
    except (TypeError, ValueError):
        return False


def whole_multiple(value: float, period: float) -> bool:
    """Whether ``value`` is a whole number of ``period``s (to 1e-9 relative: the round-off of
    a value written in decimal), as the delay lines, the MRU's readings and the runs' windows
    need."""
    steps = value / period
    return abs(steps - round(steps)) < 1e-9 * max(1.0, steps)
