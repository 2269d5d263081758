"""The ``rgc`` command group.

Commands live one per module (``cli/cmd_<name>.py``) and are imported only when invoked, so
``rgc --help`` stays fast and never imports MuJoCo or torch. Library errors (:class:`RgError`)
become one clear paragraph on stderr and exit code 1; usage errors exit 2 (click's codes).
Plugin commands register under the ``rgdsl.commands`` entry-point group.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
from importlib.metadata import entry_points

import click

from rgdsl.diag import RgError

#: command name -> "module:attribute"; modules are relative to ``rgdsl.cli``.
COMMANDS: dict[str, str] = {
    "check": "cmd_check:check",
    "fmt": "cmd_fmt:fmt",
    "import-dot": "cmd_import_dot:import_dot",
    "derive": "cmd_derive:derive",
    "inspect": "cmd_inspect:inspect_cmd",
    "count": "cmd_count:count",
    "show": "cmd_show:show",
    "export": "cmd_export:export",
    "render": "cmd_render:render",
    "terrains": "cmd_terrains:terrains",
    "eval": "cmd_eval:eval_cmd",
    "search": "cmd_search:search",
    "results": "cmd_results:results",
    "best": "cmd_best:best",
    "plot": "cmd_plot:plot",
}


def _available() -> dict[str, str]:
    found = {}
    for name, target in COMMANDS.items():
        module = target.split(":")[0]
        if importlib.util.find_spec(f"rgdsl.cli.{module}") is not None:
            found[name] = f"rgdsl.cli.{target}"
    for ep in entry_points(group="rgdsl.commands"):
        found.setdefault(ep.name, ep.value)
    return found


class LazyGroup(click.Group):
    """A click group whose subcommands are imported on first use (click's LazyGroup recipe)."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted(_available())

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        target = _available().get(cmd_name)
        if target is None:
            return None
        module_name, attr = target.split(":")
        try:
            return getattr(importlib.import_module(module_name), attr)
        except Exception as err:  # a broken plugin must not break `rgc --help`
            click.echo(f"rgc: command {cmd_name!r} failed to load: {err}", err=True)
            return None

    def invoke(self, ctx: click.Context) -> object:
        try:
            return super().invoke(ctx)
        except RgError as err:
            click.echo(f"error: {err}", err=True)
            sys.exit(1)


@click.group(cls=LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="rgdsl", prog_name="rgc")
def main() -> None:
    """rgc: design robots with graph grammars (RoboGrammar's method, on MuJoCo)."""


if __name__ == "__main__":
    main()
