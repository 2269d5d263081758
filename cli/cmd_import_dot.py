"""``rgc import-dot``: convert an original RoboGrammar ``.dot`` grammar into ``.rg`` source.

The DOT file is imported (every problem reported as ``file:line:col: error[RGxxx]: ...``) and
the compiled grammar printed back as canonical ``.rg`` text, to stdout or to ``-o OUT.rg``.
Warnings (an ignored attribute, a rule whose semantics may differ) go to stderr and do not
change the exit code; any error exits 1 and writes nothing. The printed text is compiled
again and must give the imported grammar back before anything is written
(:func:`rgdsl.lang.dot.to_rg.dot_grammar_to_rg`).
"""

from __future__ import annotations

import sys
from pathlib import Path

import click

from rgdsl.diag import GrammarError
from rgdsl.lang import dot
from rgdsl.lang.dot.to_rg import dot_grammar_to_rg


@click.command("import-dot")
@click.argument("dot_file", type=click.Path(exists=True, dir_okay=False, path_type=Path))
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Write the .rg source here instead of stdout.",
)
@click.option("--name", default=None, help="Grammar name (default: the DOT file's stem).")
@click.option(
    "--start", default=None, help="Start symbol (default: robot, as in the original's search)."
)
def import_dot_cmd(
    dot_file: Path, output: Path | None, name: str | None, start: str | None
) -> None:
    """Import DOT_FILE (the original RoboGrammar format) and print it as .rg source."""
    from rgdsl.cli.paths import check_output, write_text

    if output is not None:
        check_output(output, "-o")
    text, diagnostics = dot.read_dot(dot_file)
    if text is None:
        for diagnostic in diagnostics:
            click.echo(str(diagnostic), err=True)
        click.echo(f"{dot_file}: nothing written", err=True)
        sys.exit(1)
    grammar, diagnostics = dot.import_dot(text, path=str(dot_file), name=name, start=start)
    for diagnostic in diagnostics:
        click.echo(str(diagnostic), err=True)
    if grammar is None:
        errors = sum(1 for d in diagnostics if d.is_error)
        click.echo(f"{dot_file}: {errors} error(s); nothing written", err=True)
        sys.exit(1)
    try:
        source = dot_grammar_to_rg(grammar, str(dot_file))
    except GrammarError as error:
        shown = [str(d) for d in error.diagnostics]
        for line in shown:
            click.echo(line, err=True)
        if str(error) not in shown:
            click.echo(str(error), err=True)
        sys.exit(1)
    if output is None:
        click.echo(source, nl=False)
    else:
        write_text(output, source, "-o")
        click.echo(f"wrote {output} ({len(grammar.rules)} rules)", err=True)


#: The name cli/main.py's COMMANDS table looks up.
import_dot = import_dot_cmd
