"""The ``rgc`` command group.

Commands live one per module (``cli/cmd_<name>.py``) and are imported only when invoked, so
``rgc --help`` stays fast and never imports MuJoCo or torch. Library errors (:class:`RgError`)
become one clear paragraph on stderr and exit code 1; usage errors exit 2 (click's codes).
Plugin commands register under the ``rgdsl.commands`` entry-point group.
"""

from __future__ import annotations

import importlib
import importlib.util
import os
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
    "pareto": "cmd_pareto:pareto",
    "eval-store": "cmd_eval_store:eval_store",
    "plot": "cmd_plot:plot",
    "lsp": "cmd_lsp:lsp",
    "explain": "cmd_explain:explain",
    "report": "cmd_report:report",
}


#: each built-in command's one-line help, so ``rgc --help`` lists them without importing a
#: single command module (tests/rgc/test_help.py keeps it equal to the commands' own)
SHORT_HELP: dict[str, str] = {
    "check": "Check FILES (paths or shipped grammar names) and report all diagnostics.",
    "fmt": "Format FILES (paths, or shipped grammar names with --check/--diff).",
    "import-dot": "Import DOT_FILE (the original RoboGrammar format) and print it as .rg source.",
    "derive": "Derive a design from GRAMMAR (a shipped name, a .rg file or an original .dot...",
    "inspect": "Describe the robot of DESIGN (a design file written by `rgc derive -o`).",
    "count": "Count the distinct complete designs GRAMMAR derives in at most --max-steps...",
    "show": "Draw SOURCE: a grammar's rules (or its RULE), or a design file (.json).",
    "export": "Export DESIGN (a design .json from `rgc derive`) as MuJoCo MJCF.",
    "render": "Render DESIGN (a design .json) offscreen: a still, a video, a time-lapse.",
    "terrains": "List shipped terrains.",
    "eval": "Evaluate DESIGN (a design file, or a grammar with --rules/--indices).",
    "search": "Search GRAMMAR's designs for the best robot on --terrain.",
    "results": "Summarise or export a results store, or `import` original CSV logs into a new...",
    "best": "List the top designs of STORE (and write them with -o DIR).",
    "pareto": "Pareto-optimal designs over several terrains: search GRAMMAR, or read STORE.",
    "eval-store": "Evaluate every design in STORE on more --terrain(s), adding the results.",
    "plot": "Plot the cumulative best reward of each STORE (and GHS training curves).",
    "lsp": "Run the .rg language server for an editor (LSP over stdio).",
    "explain": "Explain a diagnostic CODE: what it means, a bad example and the fix.",
    "report": "Write one self-contained HTML report (plots, tables, renders, gaits) of STORE.",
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

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        """The command list from :data:`SHORT_HELP`: only plug-ins are imported to ask."""
        names = self.list_commands(ctx)
        limit = formatter.width - 6 - max((len(name) for name in names), default=0)
        rows = []
        for name in names:
            if name in COMMANDS:
                text = _shorten(SHORT_HELP[name], limit)
            else:
                command = self.get_command(ctx, name)
                if command is None or command.hidden:
                    continue
                text = command.get_short_help_str(limit)
            rows.append((name, text))
        if rows:
            with formatter.section("Commands"):
                formatter.write_dl(rows)

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        target = _available().get(cmd_name)
        if target is None:
            return None
        module_name, attr = target.split(":")
        try:
            return getattr(importlib.import_module(module_name), attr)
        except Exception as err:  # a broken plugin must not break `rgc --help`
            click.echo(
                f"rgc: the command '{cmd_name}' ({target}) could not be loaded "
                f"({type(err).__name__}: {err}); reinstall the package that provides it.",
                err=True,
            )
            return None

    def invoke(self, ctx: click.Context) -> object:
        try:
            return super().invoke(ctx)
        except (click.ClickException, click.exceptions.Exit, click.Abort):
            raise  # usage errors and exits: click prints and sets the code itself
        except RgError as err:
            click.echo(f"error: {err}", err=True)
            sys.exit(1)
        except Exception as err:  # the last line of defence against tracebacks
            if os.environ.get(TRACEBACK_ENV):
                raise
            click.echo(f"error: {unexpected_message(err, ctx.invoked_subcommand)}", err=True)
            sys.exit(1)


def _shorten(text: str, limit: int) -> str:
    """``text`` cut at a word to fit ``limit`` columns, as click shortens a command's help."""
    if len(text) <= limit:
        return text
    cut = text[: max(limit - 3, 1)].rsplit(" ", 1)[0]
    return cut.rstrip(" .,;:") + "..."


#: set this environment variable to see the traceback of an unexpected error
TRACEBACK_ENV = "RGDSL_TRACEBACK"


def unexpected_message(err: BaseException, command: str | None) -> str:
    """One paragraph for an exception no rgdsl code raised on purpose.

    The environment's own failures (a file that vanished, the disk, memory) say what happened;
    anything else is a bug in rgdsl and says so, with how to get the traceback for a report.
    """
    where = f"rgc {command}" if command else "rgc"
    if isinstance(err, MemoryError):
        return (
            f"{where} ran out of memory. The input is too large for this machine; try a smaller "
            f"one (fewer steps, samples or links)."
        )
    if isinstance(err, OSError):
        target = f" {err.filename}" if err.filename else ""
        reason = (err.strerror or str(err) or type(err).__name__).lower()
        return f"{where} could not use{target}: {reason}. Check the path and its permissions."
    detail = str(err) or "no message"
    return (
        f"{where} stopped on an internal error ({type(err).__name__}: {detail}). This is a bug "
        f"in rgdsl, not a problem with your input; please report it with the command line. "
        f"Run again with {TRACEBACK_ENV}=1 to see the traceback."
    )


@click.group(cls=LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(package_name="rgdsl", prog_name="rgc")
def main() -> None:
    """rgc: design robots with graph grammars (RoboGrammar's method, on MuJoCo)."""


if __name__ == "__main__":
    main()
