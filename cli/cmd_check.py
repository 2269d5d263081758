"""``rgc check``: compile grammars and report every problem, for people or for CI.

Each FILE is a path or the name of a shipped grammar (``rgc check standard``); a ``.rg`` file
is compiled, an original ``.dot`` file imported (:func:`rgdsl.app.grammars.check_grammar_file`),
and both get the grammar analyses (RG320-RG330). All files are
checked and all their diagnostics reported (``--format human|json|sarif|github``).

Exit codes: 0 clean (warnings allowed), 1 when any file has errors — or warnings, with
``--strict`` — and 2 for usage errors, including a FILE that is neither a file nor a shipped
grammar (click's usage-error code; nothing is checked then). A file that exists but cannot be
read or decoded is a diagnostic (RG118/RG110), exit 1.
"""

from __future__ import annotations

import click

from rgdsl.diag import ConfigError


@click.command("check")
@click.argument("files", nargs=-1, required=True)
@click.option("--strict", is_flag=True, help="Fail (exit 1) on warnings too.")
@click.option(
    "--format",
    "fmt",
    type=click.Choice(["human", "json", "sarif", "github"]),
    default="human",
    show_default=True,
    help="Output format: text with source snippets, JSON, SARIF 2.1.0, or GitHub annotations.",
)
def check(files: tuple[str, ...], strict: bool, fmt: str) -> None:
    """Check FILES (paths or shipped grammar names) and report all diagnostics."""
    from rgdsl.app.grammars import check_grammar_file
    from rgdsl.diag.render import (
        render_github,
        render_human,
        render_json,
        render_sarif,
    )
    from rgdsl.lang.codes import summary
    from rgdsl.resources import resolve

    paths = []
    for spec in files:
        try:
            paths.append(str(resolve("grammars", spec)))
        except ConfigError as err:
            raise click.BadParameter(str(err), param_hint="FILES") from None
    reports = [check_grammar_file(path) for path in paths]

    if fmt == "json":
        click.echo(render_json(reports), nl=False)
    elif fmt == "sarif":
        click.echo(render_sarif(reports, summary=summary), nl=False)
    elif fmt == "github":
        click.echo(render_github(reports), nl=False)
    else:
        out = render_human(reports)
        if out:
            click.echo(out)
        errors = sum(r.errors for r in reports)
        warnings = sum(r.warnings for r in reports)
        for r in reports:
            if r.grammar is not None:
                g = r.grammar
                click.echo(
                    f"{r.path}: ok: grammar '{g.name}', {len(g.rules)} "
                    f"rule{'s' if len(g.rules) != 1 else ''}, "
                    f"hash {g.content_hash[:12]}"
                    + (
                        f" ({r.warnings} warning{'s' if r.warnings != 1 else ''})"
                        if r.warnings
                        else ""
                    )
                )
        click.echo(
            f"{len(reports)} file{'s' if len(reports) != 1 else ''} checked: "
            f"{errors} error{'s' if errors != 1 else ''}, "
            f"{warnings} warning{'s' if warnings != 1 else ''}"
        )
    failed = any(r.errors for r in reports) or (strict and any(r.warnings for r in reports))
    raise SystemExit(1 if failed else 0)
