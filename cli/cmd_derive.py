"""``rgc derive``: derive a design from a grammar and print a summary or write a design file.

Three ways to choose the steps: ``--rules`` (rule names, each optionally ``NAME@MATCH`` for the
MATCH-th applicable match, default the first), ``--indices`` (the original's rule-index
sequences, each at its first applicable match) and ``--random --seed N`` (a uniform random walk
over the applicable rules). Grammars are named (``standard``) or given as paths (``.rg``, or an
original ``.dot`` file).
"""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import TYPE_CHECKING

import click
from rgdsl.cli.options import SEED, STEPS

from rgdsl.derive.derivation import Derivation, Step
from rgdsl.derive.grammar import Grammar
from rgdsl.diag import ConfigError, DeriveError

if TYPE_CHECKING:
    import networkx as nx

__all__ = ["derive", "load_grammar_arg", "summary_lines"]


def load_grammar_arg(name_or_path: str) -> Grammar:
    """A grammar from a CLI argument: a shipped name, an ``.rg`` path or an original ``.dot``."""
    if name_or_path.endswith(".dot"):
        from rgdsl.lang.dot import load_dot

        return load_dot(name_or_path)
    import rgdsl.lang

    load = getattr(rgdsl.lang, "load_grammar", None)
    if load is None:
        raise ConfigError(
            "this rgdsl cannot compile .rg grammars yet (rgdsl.lang.load_grammar is missing); "
            "pass an original .dot grammar instead"
        )
    return load(name_or_path)


def _split(text: str, what: str) -> list[str]:
    items = [t.strip() for t in text.split(",") if t.strip()]
    if not items:
        raise ConfigError(f"{what}: give at least one item, separated by commas")
    return items


def _rule_steps(text: str) -> list[Step]:
    steps = []
    for item in _split(text, "--rules"):
        name, _, match = item.partition("@")
        try:
            steps.append(Step(name, int(match) if match else 0))
        except ValueError:
            raise ConfigError(
                f"--rules: {item!r} is not NAME or NAME@MATCH (MATCH a number, e.g. "
                f"make_body_with_legs@1)"
            ) from None
    return steps


def _indices(text: str) -> list[int]:
    try:
        return [int(t) for t in _split(text, "--indices")]
    except ValueError:
        raise ConfigError(
            f"--indices: {text!r} is not a comma-separated list of rule indices"
        ) from None


def build_derivation(
    grammar: Grammar,
    rules: str | None,
    indices: str | None,
    random: bool,
    seed: int,
    max_steps: int | None,
) -> Derivation:
    """The derivation the options ask for (exactly one of rules / indices / random)."""
    from rgdsl.derive.derivation import random_derivation, replay_indices

    chosen = [x for x in (rules is not None, indices is not None, random) if x]
    if len(chosen) != 1:
        raise ConfigError("choose exactly one of --rules, --indices or --random")
    if random:
        import numpy as np

        return random_derivation(grammar, np.random.default_rng(seed), max_steps=max_steps)
    if indices is not None:
        d = replay_indices(grammar, _indices(indices))
    else:
        d = Derivation.for_grammar(grammar, _rule_steps(rules or ""))
    if max_steps is not None and len(d) > max_steps:
        raise DeriveError(f"the derivation has {len(d)} steps, more than --max-steps {max_steps}")
    return d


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
@click.option("--seed", type=SEED, default=0, show_default=True, help="Seed for --random.")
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
