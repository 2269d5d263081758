"""Entry-point plug-ins: search backends, controllers, commands.

rgdsl's own implementations are registered in ``pyproject.toml`` under the same groups a third
party would use, so built-ins and plug-ins are found the same way. Discovery is lazy (nothing is
imported until :func:`load`), and a plug-in may not silently replace another of the same name:
search results must stay reproducible, so a duplicate name is an error naming both providers.

Groups: ``rgdsl.search_backends``, ``rgdsl.controllers``, ``rgdsl.executors``,
``rgdsl.commands``.
"""

from __future__ import annotations

import warnings
from importlib.metadata import EntryPoint, entry_points
from typing import Any

from rgdsl.diag import PluginError

__all__ = ["available", "load"]

_KIND = {
    "rgdsl.search_backends": "search backend",
    "rgdsl.controllers": "controller",
    "rgdsl.commands": "command",
    "rgdsl.executors": "executor",
}


def available(group: str) -> dict[str, EntryPoint]:
    """Installed plug-ins of ``group`` as ``{name: EntryPoint}``, without importing them."""
    found: dict[str, EntryPoint] = {}
    for ep in entry_points(group=group):
        if not ep.name.isidentifier():
            warnings.warn(
                f"ignoring plug-in {ep.name!r} ({ep.value}): not an identifier", stacklevel=2
            )
            continue
        if ep.name in found and found[ep.name].value != ep.value:
            raise PluginError(
                f"two plug-ins are both called {ep.name!r} in {group}: {found[ep.name].value} and "
                f"{ep.value}. Uninstall one of them."
            )
        found[ep.name] = ep
    return found


def load(group: str, name: str, *, base: type | None = None) -> Any:
    """Import the plug-in ``name`` of ``group``; raise ``PluginError`` listing the alternatives."""
    eps = available(group)
    kind = _KIND.get(group, "plug-in")
    if name not in eps:
        choices = ", ".join(sorted(eps)) or "none"
        raise PluginError(f"{name!r} is not an installed {kind}. Available: {choices}.")
    try:
        obj = eps[name].load()
    except Exception as err:
        raise PluginError(
            f"the {kind} {name!r} ({eps[name].value}) failed to import: {err}"
        ) from err
    if base is not None and isinstance(obj, type) and not issubclass(obj, base):
        raise PluginError(f"the {kind} {name!r} ({eps[name].value}) is not a {base.__name__}")
    return obj
