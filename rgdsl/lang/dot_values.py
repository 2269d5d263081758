"""The DOT attribute value parsers, kept apart so the accepted forms and ranges read as one table.

The ranges match what the ``.rg`` compiler accepts, so every imported grammar can be printed
as ``.rg`` and compiled back (original-semantics §1.2).
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Callable
from typing import Any

__all__ = ["EDGE_ATTRS", "NODE_ATTRS", "BadValue"]


class BadValue(ValueError):
    def __init__(self, message: str, hint: str | None = None) -> None:
        super().__init__(message)
        self.hint = hint


def _float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise BadValue("expected a number") from None
    if not math.isfinite(value):
        raise BadValue("expected a finite number")
    return value


def _floats(n: int, what: str) -> Callable[[str], tuple[float, ...]]:
    def parse(text: str) -> tuple[float, ...]:
        parts = text.split()
        if len(parts) != n:
            raise BadValue(f"expected {n} numbers ({what}), found {len(parts)}")
        return tuple(_float(p) for p in parts)

    return parse


def _bool(text: str) -> bool:
    if text in ("true", "yes"):
        return True
    if text in ("false", "no"):
        return False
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


_COLOR = _checked(
    _floats(3, "r g b"), lambda c: all(0.0 <= x <= 1.0 for x in c), "color components lie in [0, 1]"
)
_AXIS = _checked(_floats(3, "x y z"), any, "the axis cannot be the zero vector")
_AXIS_ANGLE = _checked(
    _floats(4, "x y z degrees"),
    lambda v: v[3] == 0.0 or any(v[:3]),
    "the rotation axis cannot be the zero vector",
)
_LIMITS = _checked(
    _floats(2, "low high, in degrees"), lambda v: v[0] <= v[1], "the lower limit exceeds the upper"
)


NODE_ATTRS: dict[str, Callable[[str], Any]] = {
    "label": _string,
    "require_label": _string,
    "shape": _choice("capsule", "cylinder"),
    "length": _non_negative("a length"),
    "radius": _checked(_float, lambda v: v > 0.0, "a radius must be positive"),
    "density": _non_negative("a density"),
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
    "torque": _non_negative("a torque"),
    "limits": _LIMITS,
    "control_mode": _choice("position", "velocity"),
    "scale": _float,
    "mirror": _bool,
    "color": _COLOR,
}
