"""The design a command line describes: a design file, or a grammar with a derivation.

A derivation is given one of three ways: rule names (``NAME`` or ``NAME@MATCH``, the MATCH-th
applicable match, default the first), the original's rule indices (each at its first
applicable match), or a random walk from a seed. ``rgc derive`` and ``rgc eval`` read them
with the same rules, so a derivation that one accepts the other accepts too.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from rgdsl.app.grammars import load_grammar_arg
from rgdsl.derive.derivation import Derivation, Step
from rgdsl.diag import ConfigError, DeriveError, DesignFileError

if TYPE_CHECKING:
    import networkx as nx

    from rgdsl.derive.grammar import Grammar

__all__ = ["DesignArg", "build_derivation", "design_arg", "parse_indices", "parse_rules"]


@dataclass(frozen=True)
class DesignArg:
    """A complete design graph and how the command line named it (for results and messages)."""

    graph: nx.MultiDiGraph
    label: str


def _split(text: str, option: str) -> list[str]:
    items = [t.strip() for t in text.split(",") if t.strip()]
    if not items:
        raise ConfigError(f"{option}: give at least one item, separated by commas")
    return items


def parse_rules(text: str) -> list[Step]:
    """``--rules a,b@1,c`` as steps (``@MATCH``: the MATCH-th applicable match, default 0)."""
    steps = []
    for item in _split(text, "--rules"):
        name, _, match = item.partition("@")
        try:
            steps.append(Step(name.strip(), int(match) if match else 0))
        except ValueError:
            raise ConfigError(
                f"--rules: {item!r} is not NAME or NAME@MATCH (MATCH a number, e.g. "
                f"make_body_with_legs@1)"
            ) from None
    return steps


def parse_indices(text: str) -> list[int]:
    """``--indices 0,7,6,3`` (the original's rule-index sequences) as integers."""
    try:
        return [int(t) for t in _split(text, "--indices")]
    except ValueError:
        raise ConfigError(
            f"--indices: {text!r} is not a comma-separated list of rule indices"
        ) from None


def build_derivation(
    grammar: Grammar,
    rules: str | None = None,
    indices: str | None = None,
    random: bool = False,
    seed: int = 0,
    max_steps: int | None = None,
) -> Derivation:
    """The derivation the arguments ask for (exactly one of rules / indices / random)."""
    from rgdsl.derive.derivation import random_derivation, replay_indices

    chosen = [x for x in (rules is not None, indices is not None, random) if x]
    if len(chosen) != 1:
        raise ConfigError("choose exactly one of --rules, --indices or --random")
    if random:
        import numpy as np

        return random_derivation(grammar, np.random.default_rng(seed), max_steps=max_steps)
    if indices is not None:
        d = replay_indices(grammar, parse_indices(indices))
    else:
        d = Derivation.for_grammar(grammar, parse_rules(rules or ""))
    if max_steps is not None and len(d) > max_steps:
        raise DeriveError(f"the derivation has {len(d)} steps, more than --max-steps {max_steps}")
    return d


def design_arg(source: str, rules: str | None = None, indices: str | None = None) -> DesignArg:
    """The complete design ``source`` names: a design file (``.json``), or a grammar with
    ``rules`` or ``indices``. A derivation that leaves nonterminals is a DesignFileError:
    there is no robot to evaluate."""
    from rgdsl.derive import is_complete, replay

    if source.endswith(".json"):
        if rules or indices:
            raise ConfigError("--rules/--indices apply to a grammar, not to a design file.")
        from rgdsl.derive.designfile import load_design

        return DesignArg(load_design(source, require_complete=True).graph, source)
    if not (rules or indices):
        raise ConfigError(
            f"{source!r} is a grammar: give the derivation with --rules a,b,c or "
            f"--indices 0,1,2 (or pass a design file from `rgc derive -o FILE`)."
        )
    grammar = load_grammar_arg(source)
    if indices:
        derivation = build_derivation(grammar, indices=indices)
        label = f"{source} --indices {indices}"
    else:
        derivation = build_derivation(grammar, rules=rules)
        label = f"{source} --rules {rules}"
    graph = replay(grammar, derivation)
    if not is_complete(graph):
        raise DesignFileError(
            f"{label}: the derivation leaves nonterminals, so there is no robot to evaluate; "
            f"add rules until the design is complete."
        )
    return DesignArg(graph, label)
