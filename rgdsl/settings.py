"""Config fields set from text (``--set``, ``--option``) and the bounds configs declare.

Two command-line options set fields of frozen config dataclasses from text: ``--set`` the MPPI
controller's (:class:`rgdsl.control.config.MPPIConfig`), ``--option`` a search backend's. Both
go through :func:`parse_value`, so they read the same spellings (``flag=false`` and
``flag=False`` alike, ``none`` for an optional field), and a config declares each field's
range once, with :func:`bounded`, for :func:`check_bounds` to enforce in ``__post_init__``:
the range then holds however the config is built (CLI, Python, a stored search).
"""

from __future__ import annotations

import dataclasses
import math
import types
import typing
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from rgdsl.diag import ConfigError

__all__ = [
    "Bounds",
    "bounded",
    "check_bounds",
    "config_of",
    "describe",
    "from_fields",
    "parse_value",
]

_TRUE = ("true", "yes", "on", "1")
_FALSE = ("false", "no", "off", "0")


@dataclass(frozen=True)
class Bounds:
    """The range a number field may take: ``[low, high]``, or ``(low, high]`` when
    ``low_open`` (``None``: unbounded on that side; the value must be finite regardless)."""

    low: float | None = None
    high: float | None = None
    low_open: bool = False

    def admits(self, value: float) -> bool:
        if not math.isfinite(value):
            return False
        if self.low is not None and (value <= self.low if self.low_open else value < self.low):
            return False
        return self.high is None or value <= self.high

    def describe(self) -> str:
        low = None
        if self.low is not None:
            low = f"{'greater than' if self.low_open else 'at least'} {_num(self.low)}"
        if low and self.high is not None:
            return f"{low} and at most {_num(self.high)}"
        if low:
            return low
        if self.high is not None:
            return f"at most {_num(self.high)}"
        return "a finite number"


def config_of(cls: Any, value: object, what: str, named: Callable[[str], Any]) -> Any:
    """A config dataclass from what a caller may hold: the config itself, a name (``named``
    turns it into one), a mapping of fields (:func:`from_fields`) or ``None`` (the defaults);
    ConfigError for anything else."""
    if value is None:
        return cls()
    if isinstance(value, cls):
        return value
    if isinstance(value, str):
        return named(value)
    if isinstance(value, Mapping):
        return from_fields(cls, value, what)
    raise ConfigError(f"cannot make the {what} configuration from {value!r}.")


def from_fields(cls: Any, value: Any, what: str) -> Any:
    """``cls(**value)`` for a mapping of a config dataclass's fields (as a result or a store
    records it); ConfigError naming any unknown field and the known ones, so a record from a
    newer or foreign writer is refused in words."""
    known = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(value) - known, key=str)
    if unknown:
        raise ConfigError(
            f"unknown {what} field(s) {', '.join(map(str, unknown))}; the fields are "
            f"{', '.join(sorted(known))}."
        )
    try:
        return cls(**dict(value))
    except TypeError as err:
        raise ConfigError(
            f"cannot make the {what} configuration from {dict(value)!r}: {err}"
        ) from None


def _num(x: float) -> str:
    return f"{x:g}" if isinstance(x, float) else f"{x:,}"


def bounded(
    default: Any, low: float | None = None, high: float | None = None, *, low_open: bool = False
) -> Any:
    """A dataclass field with ``default`` whose value must lie within :class:`Bounds`."""
    return dataclasses.field(default=default, metadata={"bounds": Bounds(low, high, low_open)})


def check_bounds(config: Any, what: str) -> None:
    """ConfigError naming the first field of ``config`` outside its declared bounds.

    Numbers must also be finite (NaN compares false with every bound, so it would slip
    through otherwise). ``what`` names the config in the message (e.g. ``"MCTS setting"``).
    """
    for f in dataclasses.fields(config):
        bounds = f.metadata.get("bounds")
        if bounds is None:
            continue
        value = getattr(config, f.name)
        if isinstance(value, bool) or not isinstance(value, int | float):
            continue  # the type check is the dataclass's own; bounds apply to numbers
        if not bounds.admits(value):
            raise ConfigError(
                f"{what} {f.name!r} must be {bounds.describe()}, got {_num(value)}; "
                f"leave it out for the default ({_num(f.default)})."
            )


def describe(hint: Any) -> str:
    """What a value of type ``hint`` looks like, for messages."""
    origin = typing.get_origin(hint)
    if hint is bool:
        return "true or false"
    if hint is float:
        return "a number"
    if hint is int:
        return "an integer"
    if hint is str:
        return "text"
    if origin is tuple:
        return "a comma-separated list of numbers"
    if typing.get_args(hint):
        return " or ".join(describe(h) for h in typing.get_args(hint))
    if hint is type(None):
        return "none"
    return getattr(hint, "__name__", str(hint))


def parse_value(text: str, hint: Any, *, name: str, what: str) -> Any:
    """``text`` as a value of type ``hint`` (bool, int, float, str, tuple of floats, optional).

    ConfigError, naming ``what`` and ``name``, when the text is not such a value.
    """
    value = text.strip()
    args = typing.get_args(hint)
    if typing.get_origin(hint) in (typing.Union, types.UnionType) and type(None) in args:
        if value.lower() in ("none", "null", "auto", ""):
            return None
        inner = [a for a in args if a is not type(None)]
        return parse_value(text, inner[0] if len(inner) == 1 else str, name=name, what=what)
    try:
        if hint is bool:
            if value.lower() in _TRUE:
                return True
            if value.lower() in _FALSE:
                return False
            raise ValueError(value)
        if hint is int:
            return int(value)
        if hint is float:
            return float(value)
        if hint is str:
            return value
        if typing.get_origin(hint) is tuple:
            return tuple(float(x) for x in value.strip("()[] ").split(",") if x.strip())
    except ValueError:
        shown = value if len(value) <= 40 else value[:40] + "..."
        raise ConfigError(f"{what} {name!r} must be {describe(hint)}, got {shown!r}.") from None
    raise ConfigError(f"{what} {name!r} cannot be set from text.")
