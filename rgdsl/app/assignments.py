"""``FIELD=VALUE`` settings from a command line (``--set``, ``--option``), read by one rule set.

Both options name fields of a frozen config dataclass, ``--set`` the MPPI controller's and
``--option`` a search backend's. The same rules hold for both: the text splits at the first
``=``, spaces around key and value are dropped, a key given twice keeps its last value, and a
value is read by the field's type with :func:`rgdsl.settings.parse_value` (``false``,
``False``, ``no``, ``off`` and ``0`` alike for a boolean; ``none`` for an optional field).
``--set`` values stay text until :func:`rgdsl.control.config.apply_overrides` reads them with
that same reader, because a search store records the overrides as typed on the command line.
"""

from __future__ import annotations

import typing
from collections.abc import Iterable
from dataclasses import fields
from typing import Any

from rgdsl.diag import ConfigError

__all__ = ["parse_assignments", "typed_assignments"]


def parse_assignments(items: Iterable[str], option: str) -> dict[str, str]:
    """``FIELD=VALUE`` texts as ``{field: value text}``; ConfigError naming ``option`` when one
    has no ``=`` or an empty key."""
    out: dict[str, str] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise ConfigError(
                f"{option} {item!r} is not of the form FIELD=VALUE (e.g. {option} samples=32)."
            )
        out[key.strip()] = value.strip()
    return out


def typed_assignments(items: Iterable[str], config_type: type, option: str) -> dict[str, Any]:
    """``FIELD=VALUE`` texts as typed values for the fields of ``config_type``.

    ConfigError when a key is no field (listing the fields) or a value is not of the field's
    type. The ranges are the config's own, checked when it is built.
    """
    from rgdsl.settings import parse_value

    kinds = typing.get_type_hints(config_type)
    names = [f.name for f in fields(config_type)]
    out: dict[str, Any] = {}
    for key, text in parse_assignments(items, option).items():
        if key not in names:
            raise ConfigError(
                f"{option} {key}={text}: {key!r} is not a setting here; settings: "
                f"{', '.join(names)}."
            )
        out[key] = parse_value(text, kinds[key], name=key, what=option)
    return out
