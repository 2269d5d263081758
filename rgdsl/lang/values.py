"""Attribute schemas and unit conversion: ``.rg`` values → SI field values of the attrs records.

Each attribute a link or joint accepts is described by an :class:`AttrSpec` (its record field,
its kind of value, its dimension). :func:`convert` checks one written value against its spec
and returns the SI value, or a diagnostic: RG202 unknown attribute, RG203 wrong type, RG204
missing unit, RG205 wrong unit dimension, RG206 unknown unit, RG214 value out of range, RG216
an empty or inverted joint range.

The ranges are those MuJoCo accepts (measured: a zero torque is an "invalid force range", a
hinge range with ``lo >= hi`` is refused, links thinner or shorter than about 1e-6 m get a
singular inertia, a 1e300 m link overflows), rounded to round numbers with a wide margin, so a
grammar that passes ``rgc check`` never builds a robot the simulator refuses.

Every number is stored as a Python ``float`` (never an ``int``), because the grammar's content
hash distinguishes ``1`` from ``1.0``; angles go through :func:`math.radians`, so a ``.rg``
file and a DOT file with the same degrees compile to bit-identical radians.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Literal

from rgdsl.derive.attr_rules import (  # the one table of value rules, shared with design files
    JOINT_RULES,
    LINK_RULES,
    MAX_MAGNITUDE,
    MIN_AXIS_NORM,
    MIN_DENSITY,
    MIN_SIZE,
    FieldRule,
)
from rgdsl.diag import Diagnostic, Severity, Span
from rgdsl.lang import ast

__all__ = [
    "DIMENSION_NAMES",
    "EDGE_ONLY_ATTRS",
    "JOINT_ATTRS",
    "LINK_ATTRS",
    "MAX_MAGNITUDE",
    "MIN_AXIS_NORM",
    "MIN_DENSITY",
    "MIN_SIZE",
    "SI_UNITS",
    "UNITS",
    "WRITTEN_UNITS",
    "AttrSpec",
    "convert",
    "did_you_mean",
    "units_of",
]

Dimension = Literal["length", "angle", "linear_density", "torque"]

#: unit spelling -> (dimension, function to SI)
UNITS: dict[str, tuple[Dimension, Callable[[float], float]]] = {
    "m": ("length", lambda v: v),
    "cm": ("length", lambda v: v / 100.0),
    "mm": ("length", lambda v: v / 1000.0),
    "deg": ("angle", math.radians),
    "rad": ("angle", lambda v: v),
    "kg/m": ("linear_density", lambda v: v),
    "g/m": ("linear_density", lambda v: v / 1000.0),
    "N*m": ("torque", lambda v: v),
    "Nm": ("torque", lambda v: v),
}
#: The unit each dimension is stored in: what the attrs records hold and messages quote.
SI_UNITS: dict[Dimension, str] = {
    "length": "m",
    "angle": "rad",
    "linear_density": "kg/m",
    "torque": "N*m",
}
#: The unit values are written in (by the ``.rg`` printer, the examples of messages and the
#: editor): SI, but degrees for angles, which people read (the printer falls back to ``rad``
#: where degrees would not give the same radians back).
WRITTEN_UNITS: dict[Dimension, str] = {**SI_UNITS, "angle": "deg"}
#: Each dimension in words, for messages and hovers.
DIMENSION_NAMES: dict[Dimension, str] = {
    "length": "a length",
    "angle": "an angle",
    "linear_density": "a mass per length",
    "torque": "a torque",
}


def units_of(dimension: Dimension) -> tuple[str, ...]:
    """Every unit spelling of ``dimension``, in the order of :data:`UNITS`."""
    return tuple(unit for unit, (unit_dim, _) in UNITS.items() if unit_dim == dimension)


_DIMENSION_WORDS = {d: f"{name} ({', '.join(units_of(d))})" for d, name in DIMENSION_NAMES.items()}

Kind = Literal["number", "enum", "bool", "vec3", "color", "rotation", "angle_pair"]


@dataclass(frozen=True)
class AttrSpec:
    """How one ``.rg`` attribute is written and which record field it fills."""

    field: str
    kind: Kind
    dimension: Dimension | None = None
    choices: tuple[str, ...] = ()
    minimum: float | None = None
    positive: bool = False
    #: Shown with ``minimum`` in messages (``"1 mm"``); the SI value otherwise.
    minimum_text: str | None = None


def _shared(
    rules: dict[str, FieldRule],
    field: str,
    kind: Kind,
    dimension: Dimension | None = None,
    minimum_text: str | None = None,
) -> AttrSpec:
    """An attribute whose choices and bounds are the shared rule of its record field."""
    rule = rules[field]
    return AttrSpec(field, kind, dimension, rule.choices, rule.minimum, rule.positive, minimum_text)


LINK_ATTRS: dict[str, AttrSpec] = {
    "shape": _shared(LINK_RULES, "shape", "enum"),
    "length": _shared(LINK_RULES, "length", "number", "length", "1 mm"),
    "radius": _shared(LINK_RULES, "radius", "number", "length", "1 mm"),
    "density": _shared(LINK_RULES, "density", "number", "linear_density", "1 g/m"),
    "friction": _shared(LINK_RULES, "friction", "number"),
    "color": AttrSpec("color", "color"),
    "base": _shared(LINK_RULES, "base", "bool"),
}

JOINT_ATTRS: dict[str, AttrSpec] = {
    "type": _shared(JOINT_RULES, "type", "enum"),
    "offset": _shared(JOINT_RULES, "offset", "number"),
    "rotation": AttrSpec("rotation", "rotation"),
    "axis": _shared(JOINT_RULES, "axis", "vec3"),
    "kp": _shared(JOINT_RULES, "kp", "number"),
    "kd": _shared(JOINT_RULES, "kd", "number"),
    "torque": _shared(JOINT_RULES, "torque", "number", "torque"),
    "control": _shared(JOINT_RULES, "control", "enum"),
    "limits": _shared(JOINT_RULES, "limits", "angle_pair"),
    "color": AttrSpec("color", "color"),
}

#: Attributes of a rule's right-hand edge that belong to the edge, not to its joint.
EDGE_ONLY_ATTRS: dict[str, AttrSpec] = {"mirror": AttrSpec("mirror", "bool")}


def did_you_mean(word: str, choices: list[str] | tuple[str, ...] | set[str]) -> str | None:
    """``"did you mean 'x'?"`` for the closest choice, if any is close."""
    close = difflib.get_close_matches(word, sorted(choices), n=1, cutoff=0.6)
    return f"did you mean '{close[0]}'?" if close else None


def _err(code: str, message: str, span: Span | None, help: str | None = None) -> Diagnostic:
    return Diagnostic(code, Severity.ERROR, message, span, help=help)


class _Bad(Exception):
    """Internal: carries the diagnostic of a rejected value."""

    def __init__(self, diag: Diagnostic) -> None:
        super().__init__(diag.message)
        self.diag = diag


def _number(q: ast.Value, name: str, dimension: Dimension | None) -> float:
    if not isinstance(q, ast.Quantity):
        raise _Bad(_err("RG203", f"'{name}' takes a number", q.span, _example(dimension)))
    value = q.number
    if not math.isfinite(value):
        raise _Bad(_err("RG203", f"'{name}' must be a finite number, not {_shown(q.text)}", q.span))
    si = _to_si(q, name, dimension, value)
    if abs(si) > MAX_MAGNITUDE:
        unit = _si_unit(dimension)
        raise _Bad(
            _err(
                "RG214",
                f"'{name}' is too large in magnitude: {_shown(q.text)}"
                + (f" {q.unit}" if q.unit else "")
                + f" is beyond the limit of {MAX_MAGNITUDE:,.0f}{unit}",
                q.span,
                "no robot part is anywhere near this size; is a unit or an exponent wrong?",
            )
        )
    return si


def _shown(text: str, limit: int = 24) -> str:
    """A number as quoted in a message: a literal of thousands of digits is not repeated."""
    return text if len(text) <= limit else f"{text[: limit - 8]}...{text[-5:]} ({len(text)} chars)"


def _si_unit(dimension: Dimension | None) -> str:
    return f" {SI_UNITS[dimension]}" if dimension else ""


def _to_si(q: ast.Quantity, name: str, dimension: Dimension | None, value: float) -> float:
    if dimension is None:
        if q.unit is not None:
            raise _Bad(
                _err(
                    "RG205",
                    f"'{name}' is a plain number and takes no unit (got '{q.unit}')",
                    q.unit_span or q.span,
                    f"write `{name}: {_shown(q.text)}`",
                )
            )
        return float(value)
    if q.unit is None:
        raise _Bad(
            _err(
                "RG204",
                f"'{name}' is {_DIMENSION_WORDS[dimension]} and needs a unit",
                q.span,
                f"write e.g. `{_shown(q.text)} {_default_unit(dimension)}`",
            )
        )
    if q.unit not in UNITS:
        # Suggest only units of the attribute's own dimension: the closest spelling of all
        # units turned `radius: 2 kg` into `kg/m`, a density, which is wrong for a radius.
        hint = did_you_mean(q.unit, units_of(dimension))
        raise _Bad(
            _err(
                "RG206",
                f"unknown unit '{q.unit}'",
                q.unit_span or q.span,
                hint or f"'{name}' is {_DIMENSION_WORDS[dimension]}",
            )
        )
    unit_dim, to_si = UNITS[q.unit]
    if unit_dim != dimension:
        raise _Bad(
            _err(
                "RG205",
                f"'{name}' is {_DIMENSION_WORDS[dimension]}, but '{q.unit}' is "
                f"{_DIMENSION_WORDS[unit_dim].split(' (')[0]}",
                q.unit_span or q.span,
                f"use {_DIMENSION_WORDS[dimension].split('(')[1].rstrip(')')}",
            )
        )
    return float(to_si(value))


def _minimum_help(name: str) -> str | None:
    return {
        "length": "MuJoCo cannot simulate a link shorter than this; use at least `1 mm`",
        "radius": "MuJoCo cannot simulate a link thinner than this; use at least `1 mm`",
        "density": "a lighter link has no usable inertia; use at least `1 g/m`",
    }.get(name)


def _default_unit(dimension: Dimension | None) -> str:
    return WRITTEN_UNITS[dimension] if dimension else ""


def _example(dimension: Dimension | None) -> str | None:
    return f"e.g. `0.1 {_default_unit(dimension)}`" if dimension else None


def _vector(v: ast.Value, name: str, n: int, dimension: Dimension | None) -> tuple[float, ...]:
    if not isinstance(v, ast.Vector) or len(v.items) != n:
        got = f"{len(v.items)} components" if isinstance(v, ast.Vector) else "a single value"
        raise _Bad(
            _err("RG203", f"'{name}' takes a vector of {n} numbers, got {got}", v.span, None)
        )
    return tuple(_number(q, name, dimension) for q in v.items)


def _check_axis(vec: tuple[float, ...], what: str, span: Span | None) -> None:
    if not any(vec):
        raise _Bad(_err("RG214", f"{what} cannot be the zero vector", span))
    if math.hypot(*vec) < MIN_AXIS_NORM:
        raise _Bad(
            _err(
                "RG214",
                f"{what} is too short to give a direction (its length is below {MIN_AXIS_NORM:g})",
                span,
                "write a unit vector such as [0, 0, 1]",
            )
        )


def _convert(spec: AttrSpec, name: str, v: ast.Value) -> Any:
    if spec.kind == "number":
        value = _number(v, name, spec.dimension)
        if spec.positive and value <= 0.0:
            raise _Bad(
                _err(
                    "RG214",
                    f"'{name}' must be positive, got {value:g}{_si_unit(spec.dimension)}",
                    v.span,
                    "MuJoCo refuses a motor without torque; use a `fixed` joint for none"
                    if name == "torque"
                    else None,
                )
            )
        if spec.minimum is not None and value < spec.minimum:
            if spec.minimum == 0.0:
                message = f"'{name}' cannot be negative, got {value:g}"
            else:
                least = spec.minimum_text or f"{spec.minimum:g}{_si_unit(spec.dimension)}"
                message = (
                    f"'{name}' must be at least {least}, got {value:g}{_si_unit(spec.dimension)}"
                )
            raise _Bad(_err("RG214", message, v.span, _minimum_help(name)))
        return value
    if spec.kind == "enum":
        if not isinstance(v, ast.Word) or v.text not in spec.choices:
            got = v.text if isinstance(v, ast.Word) else None
            hint = did_you_mean(got, spec.choices) if got else None
            raise _Bad(
                _err(
                    "RG203",
                    f"'{name}' is one of {', '.join(spec.choices)}"
                    + (f"; got '{got}'" if got else ""),
                    v.span,
                    hint,
                )
            )
        return v.text
    if spec.kind == "bool":
        if not isinstance(v, ast.Boolean):
            raise _Bad(_err("RG203", f"'{name}' is true or false", v.span, f"write `{name}: true`"))
        return v.value
    if spec.kind == "vec3":
        vec = _vector(v, name, 3, None)
        _check_axis(vec, f"'{name}'", v.span)
        return vec
    if spec.kind == "color":
        vec = _vector(v, name, 3, None)
        if any(c < 0.0 or c > 1.0 for c in vec):
            raise _Bad(_err("RG214", f"'{name}' components lie between 0 and 1", v.span))
        return vec
    if spec.kind == "angle_pair":
        lo, hi = _vector(v, name, 2, "angle")
        if lo >= hi:
            what = (
                "an empty range (both limits are equal)"
                if lo == hi
                else "an inverted range (the lower limit is above the upper)"
            )
            raise _Bad(
                _err(
                    "RG216",
                    f"'{name}' is {what}; a joint range needs its lower limit below its "
                    "upper limit",
                    v.span,
                    f"write e.g. `{name}: [-45 deg, 45 deg]`, or leave '{name}' out for an "
                    "unlimited hinge",
                )
            )
        return (lo, hi)
    # rotation
    if not isinstance(v, ast.Rotation):
        raise _Bad(
            _err(
                "RG203",
                f"'{name}' is written `ANGLE about [x, y, z]`",
                v.span,
                "e.g. `rotation: 90 deg about [0, 1, 0]`",
            )
        )
    angle = _number(v.angle, name, "angle")
    axis = _vector(v.axis, name, 3, None)
    _check_axis(axis, f"'{name}': the rotation axis", v.axis.span)
    if angle == 0.0:
        return {"rotation_axis": (0.0, 0.0, 1.0), "rotation_angle": 0.0}
    return {"rotation_axis": axis, "rotation_angle": angle}


def convert(
    attrs: ast.AttrBlock,
    schema: dict[str, AttrSpec],
    diags: list[Diagnostic],
    *,
    what: str,
    extra: dict[str, AttrSpec] | None = None,
) -> dict[str, Any]:
    """Checked SI field values of ``attrs`` (fields of the record, plus any ``extra`` ones).

    Problems are appended to ``diags``; bad attributes are left out of the result.
    ``what`` names the thing being described in messages (``"link 'body_segment'"``).
    """
    extra = extra or {}
    out: dict[str, Any] = {}
    seen: dict[str, Span | None] = {}
    for attr in attrs.attrs:
        key = attr.key.text
        if key in seen:
            diags.append(
                _err(
                    "RG208",
                    f"attribute '{key}' is given twice in {what}",
                    attr.key.span,
                    f"first given at {seen[key]}" if seen[key] else None,
                )
            )
            continue
        seen[key] = attr.key.span
        spec = schema.get(key) or extra.get(key)
        if spec is None:
            known = [*schema, *extra]
            hint = did_you_mean(key, known)
            diags.append(
                _err(
                    "RG202",
                    f"unknown attribute '{key}' for {what}",
                    attr.key.span,
                    hint or f"known attributes: {', '.join(known)}",
                )
            )
            continue
        try:
            value = _convert(spec, key, attr.value)
        except _Bad as bad:
            diags.append(bad.diag)
            continue
        if isinstance(value, dict):
            out.update(value)
        else:
            out[spec.field] = value
    return out
