"""``rgc derive``: derive a design from a grammar and print a summary or write a design file.

Three ways to choose the steps: ``--rules`` (rule names, each optionally ``NAME@MATCH`` for the
MATCH-th applicable match, default the first), ``--indices`` (the original's rule-index
sequences, each at its first applicable match) and ``--random --seed N`` (a uniform random walk
over the applicable rules). Grammars are named (``standard``) or given as paths (``.rg``, or an
original ``.dot`` file); both are read by :mod:`rgdsl.app` (grammar and design arguments).
"""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import TYPE_CHECKING

import click
from rgdsl.cli.options import STEPS, seed_option

from rgdsl.app.designs import build_derivation
from rgdsl.app.grammars import load_grammar_arg
from rgdsl.derive.derivation import Derivation
from rgdsl.diag import ConfigError

if TYPE_CHECKING:
    import networkx as nx

__all__ = ["derive", "summary_lines"]


def summary_lines(G: nx.MultiDiGraph, derivation: Derivation) -> list[str]:
    """The human summary of a derived design."""
    from rgdsl.derive.design import is_complete, nonterminals
    from rgdsl.derive.hashing import canonical_hash

    nodes, edges = nonterminals(G)
    left = Counter(G.nodes[v]["label"].symbol for v in nodes)
    left.update(
        lab.symbol or "(connector)"
        for _, _, k, lab in G.edges(keys=True, data="label")
        if k in set(edges)
    )
    symbols = ", ".join(f"{s} x{n}" for s, n in sorted(left.items())) or "none"
    steps = " ".join(s.rule + ("" if s.match == 0 else f"@{s.match}") for s in derivation.steps)
    return [
        f"grammar   {derivation.grammar_name} ({derivation.grammar_hash[:12]})",
        f"steps     {len(derivation)}: {steps}",
        f"graph     {len(G)} nodes, {G.number_of_edges()} edges",
        f"left      {symbols}",
        f"complete  {'yes' if is_complete(G) else 'no'}",
        f"hash      {canonical_hash(G)}",
    ]


@click.command("derive")
@click.argument("grammar")
@click.option("--rules", default=None, help="Rule names, comma-separated (NAME or NAME@MATCH).")
@click.option("--indices", default=None, help="Original-style rule indices, e.g. 0,7,6,3.")
@click.option("--random", "random_", is_flag=True, help="A random derivation (see --seed).")
@seed_option("Seed for --random.")
@click.option("--max-steps", type=STEPS, default=None, help="Step limit (default: the grammar's).")
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Write a design file (JSON) here.",
)
@click.option("--force", is_flag=True, help="Overwrite an existing output file.")
def derive(
    grammar: str,
    rules: str | None,
    indices: str | None,
    random_: bool,
    seed: int,
    max_steps: int | None,
    output: Path | None,
    force: bool,
) -> None:
    """Derive a design from GRAMMAR (a shipped name, a .rg file or an original .dot file)."""
    from rgdsl.cli.paths import atomic_output, check_output

    from rgdsl.derive.derivation import replay
    from rgdsl.derive.designfile import save_design

    if output is not None:
        if output.exists() and not force:
            raise ConfigError(f"-o {output}: the file exists; pass --force to overwrite it.")
        check_output(output, "-o")
    g = load_grammar_arg(grammar)
    d = build_derivation(g, rules, indices, random_, seed, max_steps)
    G = replay(g, d)
    if output is not None:
        with atomic_output(output, "-o") as temp:
            save_design(temp, g, d, G)
    for line in summary_lines(G, d):
        click.echo(line)
    if output is not None:
        click.echo(f"wrote     {output}")
