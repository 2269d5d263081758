"""Derivations: sequences of rule applications, replayed deterministically.

A :class:`Derivation` names each step's rule and the *index* of the match used among that
step's applicable matches (:func:`~rgdsl.derive.match.applicable_matches` order). The
original's rule-index sequences are the special case "every match index is 0" and are read
with :func:`replay_indices`. A derivation records its grammar's name and content hash, so
replaying it against a changed grammar is refused unless forced.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass

import networkx as nx
import numpy as np

from rgdsl.derive.apply import apply_rule
from rgdsl.derive.design import initial_graph, is_complete
from rgdsl.derive.grammar import Grammar
from rgdsl.derive.limits import MAX_DERIVATION_STEPS, MAX_DERIVED_NODES
from rgdsl.derive.match import (
    HostIndex,
    Match,
    applicable_matches,
    first_applicable_match,
    is_applicable,
    iter_matches,
)
from rgdsl.derive.rule import Rule
from rgdsl.diag import DeriveError, NoMatchError

__all__ = [
    "Derivation",
    "Step",
    "derive",
    "iter_derivation",
    "iter_next_states",
    "random_derivation",
    "replay",
    "replay_indices",
]


@dataclass(frozen=True)
class Step:
    """Apply rule ``rule`` (by name) at its ``match``-th applicable match."""

    rule: str
    match: int = 0


@dataclass(frozen=True)
class Derivation:
    """A replayable derivation: the grammar it belongs to and its steps."""

    grammar_name: str
    grammar_hash: str
    steps: tuple[Step, ...]

    @classmethod
    def for_grammar(cls, grammar: Grammar, steps: Iterable[Step]) -> Derivation:
        return cls(grammar.name, grammar.content_hash, tuple(steps))

    def rule_indices(self, grammar: Grammar) -> list[int]:
        """The steps as rule indices (meaningful as the original's sequence only if all
        match indices are 0)."""
        return [grammar.rule_index(s.rule) for s in self.steps]

    def __len__(self) -> int:
        return len(self.steps)


def _rule(grammar: Grammar, name: str, number: int) -> Rule:
    try:
        return grammar.rule(name)
    except KeyError:
        raise DeriveError(
            f"step {number}: grammar {grammar.name!r} has no rule {name!r}. "
            f"Available: {', '.join(grammar.rule_names)}"
        ) from None


def _nth_applicable(rule: Rule, G: nx.MultiDiGraph, index: int) -> Match | None:
    if index < 0:
        return None
    seen = 0
    for m in iter_matches(rule, G):
        if is_applicable(rule, G, m):
            if seen == index:
                return m
            seen += 1
    return None


def _check_size(grammar: Grammar, G: nx.MultiDiGraph, number: int) -> None:
    if len(G) > MAX_DERIVED_NODES:
        raise DeriveError(
            f"step {number}: the design has grown to {len(G)} nodes, more than the "
            f"{MAX_DERIVED_NODES} a derivation may make (deriving costs time quadratic in the "
            f"design's size); grammar {grammar.name!r} grows designs without bound here. "
            f"Use fewer steps, or a grammar whose rules do not multiply nonterminals"
        )


def _check_steps(grammar: Grammar, number: int) -> None:
    if number > MAX_DERIVATION_STEPS:
        raise DeriveError(
            f"step {number}: a derivation has at most {MAX_DERIVATION_STEPS} steps (the limit "
            f"of a grammar's max_steps); grammar {grammar.name!r} cannot derive this"
        )


def iter_derivation(
    grammar: Grammar, steps: Iterable[Step]
) -> Iterator[tuple[int, Step, Match, nx.MultiDiGraph]]:
    """Lazily yield ``(step number from 1, step, match used, graph after the step)``.

    Raises :class:`NoMatchError` naming the step and rule when a step's match does not exist,
    and :class:`DeriveError` past :data:`~rgdsl.derive.limits.MAX_DERIVATION_STEPS` steps or
    :data:`~rgdsl.derive.limits.MAX_DERIVED_NODES` nodes.
    """
    G = initial_graph(grammar)
    for number, step in enumerate(steps, start=1):
        _check_steps(grammar, number)
        rule = _rule(grammar, step.rule, number)
        match = _nth_applicable(rule, G, step.match)
        if match is None:
            count = len(applicable_matches(rule, G))
            raise NoMatchError(
                f"step {number}: rule {step.rule!r} has no applicable match number "
                f"{step.match} (it has {count}); the derivation does not fit this grammar "
                f"or was edited"
            )
        G = apply_rule(G, rule, match, step=number, check=False)
        _check_size(grammar, G, number)
        yield number, step, match, G


def derive(grammar: Grammar, steps: Iterable[Step]) -> nx.MultiDiGraph:
    """The design graph the steps derive from the grammar's start symbol."""
    G = initial_graph(grammar)
    for _, _, _, G in iter_derivation(grammar, steps):  # noqa: B007
        pass
    return G


def replay(grammar: Grammar, derivation: Derivation, *, force: bool = False) -> nx.MultiDiGraph:
    """Replay a recorded derivation, refusing one made with another grammar unless ``force``.

    A derivation longer than the grammar's ``max_steps`` is refused even with ``force``: the
    grammar bounds its designs, and a recorded derivation is no way around that.
    """
    if len(derivation.steps) > grammar.max_steps:
        raise DeriveError(
            f"the derivation has {len(derivation.steps)} steps, more than grammar "
            f"{grammar.name!r} allows (max_steps {grammar.max_steps}); it was not made by "
            f"this grammar, or was edited"
        )
    if not force and derivation.grammar_name != grammar.name:
        raise DeriveError(
            f"the derivation belongs to grammar {derivation.grammar_name!r}, not "
            f"{grammar.name!r}; load that grammar (or pass force=True / --force)"
        )
    if not force and derivation.grammar_hash != grammar.content_hash:
        raise DeriveError(
            f"grammar {grammar.name!r} changed since the derivation was recorded (content hash "
            f"{grammar.content_hash[:12]} != recorded {derivation.grammar_hash[:12]}); "
            f"re-derive, or pass force=True / --force to replay anyway"
        )
    return derive(grammar, derivation.steps)


def replay_indices(grammar: Grammar, indices: Sequence[int]) -> Derivation:
    """Read an original-style rule-index sequence (each rule at its first applicable match)."""
    G = initial_graph(grammar)
    steps = []
    for number, index in enumerate(indices, start=1):
        _check_steps(grammar, number)
        if not 0 <= index < len(grammar.rules):
            raise DeriveError(
                f"step {number}: rule index {index} is out of range; grammar "
                f"{grammar.name!r} has rules 0..{len(grammar.rules) - 1}"
            )
        rule = grammar.rules[index]
        match = first_applicable_match(rule, G)
        if match is None:
            raise NoMatchError(
                f"step {number}: rule {index} ({rule.name!r}) has no applicable match; "
                f"the sequence does not fit grammar {grammar.name!r}"
            )
        G = apply_rule(G, rule, match, step=number, check=False)
        _check_size(grammar, G, number)
        steps.append(Step(rule.name, 0))
    return Derivation.for_grammar(grammar, steps)


def iter_next_states(
    grammar: Grammar, G: nx.MultiDiGraph, *, step: int | None = None
) -> Iterator[tuple[int, Match, nx.MultiDiGraph]]:
    """The original's search successors: ``(rule index, first applicable match, next graph)``
    for every applicable rule, in rule order (lazy: each graph is built when reached)."""
    index = HostIndex(G)
    for i, rule in enumerate(grammar.rules):
        m = first_applicable_match(rule, G, index=index)
        if m is not None:
            yield i, m, apply_rule(G, rule, m, step=step, check=False)


def random_derivation(
    grammar: Grammar, rng: np.random.Generator, max_steps: int | None = None
) -> Derivation:
    """A random walk: each step a uniform choice among applicable rules, at its first match.

    Stops when the design is complete, no rule applies, or after ``max_steps`` steps
    (default: the grammar's ``max_steps``). The result may therefore be partial; check with
    :func:`~rgdsl.derive.design.is_complete` on the derived graph. Raises
    :class:`DeriveError` when ``max_steps`` exceeds
    :data:`~rgdsl.derive.limits.MAX_DERIVATION_STEPS` or the design grows past
    :data:`~rgdsl.derive.limits.MAX_DERIVED_NODES` nodes (a supercritical grammar).
    """
    limit = grammar.max_steps if max_steps is None else max_steps
    if limit > MAX_DERIVATION_STEPS:
        raise DeriveError(
            f"a random derivation of up to {limit} steps was asked for; the limit is "
            f"{MAX_DERIVATION_STEPS} steps (the largest max_steps a grammar may declare)"
        )
    G = initial_graph(grammar)
    steps = []
    while len(steps) < limit and not is_complete(G):
        options = []
        index = HostIndex(G)
        for rule in grammar.rules:
            m = first_applicable_match(rule, G, index=index)
            if m is not None:
                options.append((rule, m))
        if not options:
            break
        rule, m = options[int(rng.integers(len(options)))]
        G = apply_rule(G, rule, m, step=len(steps) + 1, check=False)
        steps.append(Step(rule.name, 0))
        _check_size(grammar, G, len(steps))
    return Derivation.for_grammar(grammar, steps)
