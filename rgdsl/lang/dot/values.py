"""The DOT attribute value parsers, kept apart so the accepted forms and ranges read as one table.

The ranges match what the ``.rg`` compiler accepts, so every imported grammar can be printed
as ``.rg`` and compiled back (docs/compatibility.md §1.2).
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Callable
from typing import Any

from rgdsl.lang.values import MAX_MAGNITUDE, MIN_AXIS_NORM, MIN_DENSITY, MIN_SIZE

__all__ = ["EDGE_ATTRS", "NODE_ATTRS", "BadValue"]


class BadValue(ValueError):
    def __init__(self, message: str, hint: str | None = None) -> None:
        super().__init__(message)
        self.hint = hint


def _finite(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise BadValue("expected a number") from None
    if not math.isfinite(value):
        raise BadValue("expected a finite number")
    return value


def _float(text: str) -> float:
    value = _finite(text)
    if abs(value) > MAX_MAGNITUDE:
        raise BadValue(f"the magnitude of a number is at most {MAX_MAGNITUDE:,.0f}")
    return value


def _degrees(text: str) -> float:
    """A number of degrees whose radians ``.rg`` accepts (at most MAX_MAGNITUDE rad)."""
    value = _finite(text)
    if abs(math.radians(value)) > MAX_MAGNITUDE:
        raise BadValue(f"an angle is at most {MAX_MAGNITUDE:,.0f} rad in magnitude")
    return value


def _floats(
    n: int, what: str, number: Callable[[str], float] = _float
) -> Callable[[str], tuple[float, ...]]:
    def parse(text: str) -> tuple[float, ...]:
        parts = text.split()
        if len(parts) != n:
            raise BadValue(f"expected {n} numbers ({what}), found {len(parts)}")
        return tuple(number(p) for p in parts)

    return parse


def _bool(text: str) -> bool:
    if text in ("true", "yes"):
        return True
    if text in ("false", "no"):
        return False
    if len(text) > 20:  # Python refuses int() of thousands of digits; no flag needs them
        raise BadValue("expected true, false, yes, no or a short integer")
    try:
        return int(text) != 0
    except ValueError:
        raise BadValue("expected true, false, yes, no or an integer") from None


def _choice(*choices: str) -> Callable[[str], str]:
    def parse(text: str) -> str:
        if text not in choices:
            close = difflib.get_close_matches(text, choices, n=1)
            raise BadValue(
                f"expected one of {', '.join(choices)}",
                f"did you mean {close[0]!r}?" if close else None,
            )
        return text

    return parse


def _string(text: str) -> str:
    return text


def _checked(
    parse: Callable[[str], Any], ok: Callable[[Any], bool], requirement: str
) -> Callable[[str], Any]:
    """``parse``, then reject values rgdsl's ``.rg`` language cannot hold (the original takes any).

    Keeping the importer's ranges equal to the ``.rg`` compiler's means every imported grammar
    can be printed as ``.rg`` and compiled back.
    """

    def parse_checked(text: str) -> Any:
        value = parse(text)
        if not ok(value):
            raise BadValue(requirement)
        return value

    return parse_checked


def _non_negative(what: str) -> Callable[[str], float]:
    return _checked(_float, lambda v: v >= 0.0, f"{what} cannot be negative")


def _at_least(least: float, requirement: str) -> Callable[[str], float]:
    return _checked(_float, lambda v: v >= least, requirement)


def _axis_ok(v: tuple[float, ...]) -> bool:
    return math.hypot(*v) >= MIN_AXIS_NORM


def _axis_angle(text: str) -> tuple[float, ...]:
    parts = text.split()
    if len(parts) != 4:
        raise BadValue(f"expected 4 numbers (x y z degrees), found {len(parts)}")
    return (*(_float(p) for p in parts[:3]), _degrees(parts[3]))


def _limits(text: str) -> tuple[float, ...]:
    lo, hi = _floats(2, "low high, in degrees", _degrees)(text)
    if (lo, hi) != (0.0, 0.0) and lo >= hi:  # "0 0" is the original's "unlimited"
        raise BadValue(
            "the joint range is empty (both limits are equal)"
            if lo == hi
            else "the lower limit exceeds the upper",
            "a joint range needs low < high; leave limits out (or write 0 0) for none",
        )
    return (lo, hi)


_COLOR = _checked(
    _floats(3, "r g b"), lambda c: all(0.0 <= x <= 1.0 for x in c), "color components lie in [0, 1]"
)
_AXIS = _checked(
    _floats(3, "x y z"), _axis_ok, "the axis cannot be the zero vector (or shorter than 1e-6)"
)
_AXIS_ANGLE = _checked(
    _axis_angle,
    lambda v: v[3] == 0.0 or _axis_ok(v[:3]),
    "the rotation axis cannot be the zero vector (or shorter than 1e-6)",
)
_SIZE = "must be at least 0.001 (1 mm); MuJoCo cannot simulate a smaller link"


NODE_ATTRS: dict[str, Callable[[str], Any]] = {
    "label": _string,
    "require_label": _string,
    "shape": _choice("capsule", "cylinder"),
    "length": _at_least(MIN_SIZE, f"a length {_SIZE}"),
    "radius": _at_least(MIN_SIZE, f"a radius {_SIZE}"),
    "density": _at_least(MIN_DENSITY, "a density must be at least 0.001 (1 g/m)"),
    "friction": _non_negative("friction"),
    "base": _bool,
    "color": _COLOR,
}
EDGE_ATTRS: dict[str, Callable[[str], Any]] = {
    "id": _string,
    "label": _string,
    "require_label": _string,
    "type": _choice("none", "free", "hinge", "fixed"),
    "offset": _float,
    "axis_angle": _AXIS_ANGLE,
    "joint_axis": _AXIS,
    "kp": _non_negative("kp"),
    "kd": _non_negative("kd"),
    "torque": _checked(_float, lambda v: v > 0.0, "a torque must be positive (MuJoCo needs one)"),
    "limits": _limits,
    "control_mode": _choice("position", "velocity"),
    "scale": _float,
    "mirror": _bool,
    "color": _COLOR,
}
