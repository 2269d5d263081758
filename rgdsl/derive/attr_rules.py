"""The value rules of link and joint attributes: one table for ``.rg`` files and design files.

A value may reach a :class:`~rgdsl.derive.attrs.LinkAttrs` or
:class:`~rgdsl.derive.attrs.JointAttrs` record from a grammar (``rgdsl.lang.values`` converts
the written value to SI units, then applies these rules) or from a design file (whose graph
section stores the SI values; :mod:`rgdsl.derive.design_check` applies the same rules). Both
read this table, so a negative density or a zero axis is refused the same way wherever it
comes from. The table lives here, below the language, because the design layer may not import
the language.

:func:`value_problem` checks one SI value of a record field and says what is wrong in a phrase
that completes "'length' ..." (``"cannot be negative, got -1"``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

__all__ = [
    "JOINT_RULES",
    "LINK_RULES",
    "MAX_MAGNITUDE",
    "MIN_AXIS_NORM",
    "MIN_DENSITY",
    "MIN_SIZE",
    "FieldRule",
    "value_problem",
]

#: Largest magnitude of any number, in SI units (m, rad, kg/m, N*m, or plain): far above any
#: robot, far below where products of lengths and densities overflow.
MAX_MAGNITUDE = 1e6
#: Smallest link length and radius, in metres (1 mm).
MIN_SIZE = 1e-3
#: Smallest link density, in kg/m (1 g/m): a lighter link has a singular inertia.
MIN_DENSITY = 1e-3
#: Shortest hinge or rotation axis; a shorter one is too close to zero to have a direction.
MIN_AXIS_NORM = 1e-6

RuleKind = Literal["number", "enum", "bool", "vec3", "color", "angle_pair"]


@dataclass(frozen=True)
class FieldRule:
    """What one record field accepts (SI units).

    Every number is finite and within ±:data:`MAX_MAGNITUDE`. ``vec3`` is a direction (three
    numbers, length at least :data:`MIN_AXIS_NORM`), ``color`` three numbers in [0, 1],
    ``angle_pair`` a (lower, upper) pair with lower < upper (``None``, no limits, when
    ``nullable``).
    """

    kind: RuleKind
    choices: tuple[str, ...] = ()
    minimum: float | None = None
    positive: bool = False
    nullable: bool = False


LINK_RULES: dict[str, FieldRule] = {
    "shape": FieldRule("enum", choices=("capsule", "cylinder")),
    "length": FieldRule("number", minimum=MIN_SIZE),
    "radius": FieldRule("number", minimum=MIN_SIZE),
    "density": FieldRule("number", minimum=MIN_DENSITY),
    "friction": FieldRule("number", minimum=0.0),
    "color": FieldRule("color"),
    "base": FieldRule("bool"),
}

JOINT_RULES: dict[str, FieldRule] = {
    "type": FieldRule("enum", choices=("hinge", "fixed", "free")),
    "offset": FieldRule("number"),
    "rotation_axis": FieldRule("vec3"),
    "rotation_angle": FieldRule("number"),
    "axis": FieldRule("vec3"),
    "kp": FieldRule("number", minimum=0.0),
    "kd": FieldRule("number", minimum=0.0),
    "torque": FieldRule("number", positive=True),
    "control": FieldRule("enum", choices=("position", "velocity")),
    "limits": FieldRule("angle_pair", nullable=True),
    "color": FieldRule("color"),
}


def _is_number(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool)


def _number_problem(rule: FieldRule, x: Any) -> str | None:
    if not _is_number(x):
        return f"takes a number, got {_describe(x)}"
    if not math.isfinite(x):
        return f"must be a finite number, got {x}"
    if abs(x) > MAX_MAGNITUDE:
        return f"must lie within ±{MAX_MAGNITUDE:g}, got {x:g}"
    if rule.positive and x <= 0.0:
        return f"must be positive, got {x:g}"
    if rule.minimum is not None and x < rule.minimum:
        if rule.minimum == 0.0:
            return f"cannot be negative, got {x:g}"
        return f"must be at least {rule.minimum:g}, got {x:g}"
    return None


def _vector_problem(x: Any, n: int) -> str | None:
    if not isinstance(x, (list, tuple)) or len(x) != n:
        got = f"{len(x)} components" if isinstance(x, (list, tuple)) else _describe(x)
        return f"takes a vector of {n} numbers, got {got}"
    for item in x:
        problem = _number_problem(FieldRule("number"), item)
        if problem is not None:
            return f"has a component that {problem}"
    return None


def value_problem(rule: FieldRule, x: Any) -> str | None:
    """What is wrong with SI value ``x`` for a field with ``rule``, or ``None``."""
    if rule.kind == "number":
        return _number_problem(rule, x)
    if rule.kind == "enum":
        if not isinstance(x, str) or x not in rule.choices:
            return f"is one of {', '.join(rule.choices)}; got {_describe(x)}"
        return None
    if rule.kind == "bool":
        return None if isinstance(x, bool) else f"is true or false, got {_describe(x)}"
    if rule.kind == "angle_pair":
        if x is None and rule.nullable:
            return None
        problem = _vector_problem(x, 2)
        if problem is not None:
            return problem
        if x[0] >= x[1]:
            return "is an empty or inverted range; the lower limit must be below the upper"
        return None
    problem = _vector_problem(x, 3)
    if problem is not None:
        return problem
    if rule.kind == "vec3" and math.hypot(*x) < MIN_AXIS_NORM:
        return f"is too short to give a direction (its length is below {MIN_AXIS_NORM:g})"
    if rule.kind == "color" and any(c < 0.0 or c > 1.0 for c in x):
        return "components lie between 0 and 1"
    return None


def _describe(x: Any) -> str:
    if x is None:
        return "null"
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, str):
        return repr(x[:40])
    if isinstance(x, (list, tuple)):
        return f"a list of {len(x)}"
    if isinstance(x, dict):
        return "an object"
    return repr(x)
