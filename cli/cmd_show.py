"""``rgc show``: Graphviz pictures of rules, designs and derivations.

``rgc show GRAMMAR`` draws every rule (``rgc show GRAMMAR RULE`` one), GROOVE-style: L and R
side by side, kept black, deleted blue dashed, created green bold. ``rgc show design.json``
draws the design graph; with ``--steps`` it draws every state of the file's derivation (the
grammar is the file's own, or ``--grammar``). The DOT text goes to stdout, or with
``-o out.png|svg|pdf`` is rendered by Graphviz's ``dot`` program (several pictures become
``out-000.png``, ``out-001.png``, ...); ``-o out.dot`` writes the text.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import click

from rgdsl.diag import ConfigError

__all__ = ["render", "show"]

FORMATS = ("png", "svg", "pdf")


def render(dots: list[str], output: Path) -> list[Path]:
    """Write the pictures to ``output`` (numbered when there are several); returns the paths."""
    from rgdsl.cli.paths import atomic_output, check_output, write_text

    suffix = output.suffix.lstrip(".").lower()
    if len(dots) == 1:
        paths = [output]
    else:
        paths = [
            output.with_name(f"{output.stem}-{i:03d}{output.suffix}") for i in range(len(dots))
        ]
    for path in paths:
        check_output(path, "-o")
    if suffix == "dot":
        for text, path in zip(dots, paths, strict=True):
            write_text(path, text, "-o")
        return paths
    if suffix not in FORMATS:
        raise ConfigError(
            f"-o {output}: unknown picture format {suffix!r}; use .dot, .png, .svg or .pdf"
        )
    exe = shutil.which("dot")
    if exe is None:
        raise ConfigError(
            "rendering needs Graphviz's `dot` program, which is not installed (e.g. "
            "`apt-get install graphviz`); or write DOT text with -o FILE.dot"
        )
    for text, path in zip(dots, paths, strict=True):
        with atomic_output(path, "-o") as temp:
            done = subprocess.run(
                [exe, f"-T{suffix}", "-o", str(temp)],
                input=text.encode(),
                capture_output=True,
                check=False,
            )
            if done.returncode != 0:
                raise ConfigError(
                    f"-o {path}: Graphviz's dot could not draw the picture "
                    f"({done.stderr.decode().strip() or f'exit code {done.returncode}'})."
                )
    return paths


def _rule_dots(grammar_arg: str, rule: str | None) -> list[str]:
    from rgdsl.app.grammars import load_grammar_arg
    from rgdsl.derive.show import rule_to_dot

    g = load_grammar_arg(grammar_arg)
    if rule is None:
        return [rule_to_dot(r) for r in g.rules]
    try:
        return [rule_to_dot(g.rule(rule))]
    except KeyError:
        raise ConfigError(
            f"grammar {g.name!r} has no rule {rule!r}. Available: {', '.join(g.rule_names)}"
        ) from None


def _design_dots(path: str, steps: bool, grammar_arg: str | None, force: bool) -> list[str]:
    from rgdsl.derive.designfile import load_design
    from rgdsl.derive.show import derivation_to_dots, design_to_dot

    design = load_design(path)
    if not steps:
        return [design_to_dot(design.graph, title=Path(path).name)]
    from rgdsl.app.grammars import grammar_of_design

    g = grammar_of_design(design, grammar_arg)
    load_design(path, g, force=force)  # the derivation must replay to this very design
    return list(derivation_to_dots(g, list(design.derivation.steps)))


@click.command("show")
@click.argument("source")
@click.argument("rule", required=False)
@click.option("--steps", is_flag=True, help="For a design file: one picture per derivation step.")
@click.option("--grammar", default=None, help="With --steps: the grammar (default: the file's).")
@click.option("--force", is_flag=True, help="With --steps: accept a changed grammar hash.")
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Write .dot text, or render .png/.svg/.pdf with Graphviz.",
)
def show(
    source: str,
    rule: str | None,
    steps: bool,
    grammar: str | None,
    force: bool,
    output: Path | None,
) -> None:
    """Draw SOURCE: a grammar's rules (or its RULE), or a design file (.json)."""
    if output is not None:
        from rgdsl.cli.paths import check_output

        check_output(output, "-o")
    if source.endswith(".json"):
        if rule is not None:
            raise ConfigError("a RULE argument only makes sense with a grammar, not a design file")
        dots = _design_dots(source, steps, grammar, force)
    else:
        if steps:
            raise ConfigError("--steps needs a design file (.json), not a grammar")
        dots = _rule_dots(source, rule)
    if output is None:
        click.echo("".join(dots), nl=False)
        return
    for path in render(dots, output):
        click.echo(f"wrote {path}")
