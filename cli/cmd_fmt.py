"""``rgc fmt``: rewrite ``.rg`` files in the canonical layout (see :mod:`rgdsl.lang.fmt`).

An original ``.dot`` grammar is not formatted: it is reported (exit 1) with the command that
prints it as ``.rg`` (``rgc import-dot``), since rewriting it in place would change its format.
``--check`` writes nothing and exits 1 if any file would change; ``--diff`` prints a unified
diff instead of writing. A file is only ever written after the formatter's safety check passed
(same content hash, same comments, stable output); a file with errors is reported and left
alone. Exit codes: 0 done (or nothing to change), 1 a file would change (``--check``) or could
not be formatted, 2 usage errors (a FILE that is neither a file nor a shipped grammar).
"""

from __future__ import annotations

import difflib
from pathlib import Path

import click

from rgdsl.diag import ConfigError, RgError


@click.command("fmt")
@click.argument("files", nargs=-1, required=True)
@click.option("--check", "check_only", is_flag=True, help="Only report files that would change.")
@click.option("--diff", "show_diff", is_flag=True, help="Print a diff instead of writing.")
def fmt(files: tuple[str, ...], check_only: bool, show_diff: bool) -> None:
    """Format FILES (paths, or shipped grammar names with --check/--diff)."""
    from rgdsl.app.grammars import is_dot
    from rgdsl.lang.compile import read_source
    from rgdsl.lang.fmt import format_text
    from rgdsl.resources import resolve

    paths: list[Path] = []
    for spec in files:
        try:
            paths.append(resolve("grammars", spec))
        except ConfigError as err:
            raise click.BadParameter(str(err), param_hint="FILES") from None
    failed = changed = 0
    for path in paths:
        if is_dot(path):
            click.echo(
                f"error: {path} is an original DOT grammar; rgc fmt formats .rg files. Print it "
                f"as .rg with `rgc import-dot {path} -o {path.with_suffix('.rg').name}`.",
                err=True,
            )
            failed += 1
            continue
        text, diags = read_source(path)
        if text is None:
            click.echo(f"error: {diags[0]}", err=True)
            failed += 1
            continue
        try:
            out = format_text(text, path=str(path))
        except RgError as err:
            click.echo(f"error: {err}", err=True)
            failed += 1
            continue
        if out == text:
            continue
        changed += 1
        if show_diff:
            click.echo(
                "".join(
                    difflib.unified_diff(
                        text.splitlines(True),
                        out.splitlines(True),
                        f"{path} (original)",
                        f"{path} (formatted)",
                    )
                ),
                nl=False,
            )
        elif check_only:
            click.echo(f"would reformat {path}")
        else:
            from rgdsl.cli.paths import write_text

            try:  # atomically: a failed write leaves the file as it was, never truncated
                write_text(path, out, "rgc fmt")
            except RgError as err:
                click.echo(f"error: {err}", err=True)
                failed += 1
                changed -= 1
                continue
            click.echo(f"reformatted {path}")
    if not show_diff:
        verb = "would be reformatted" if check_only else "reformatted"
        click.echo(
            f"{changed} file{'s' if changed != 1 else ''} {verb}, "
            f"{len(paths) - changed - failed} unchanged" + (f", {failed} failed" if failed else ""),
            err=True,
        )
    raise SystemExit(1 if failed or (check_only and changed) else 0)
