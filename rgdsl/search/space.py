"""The design space a search walks: states, actions, and the step from one to the next.

Terms (docs/compatibility.md §1.7)
-------------------------------
state
    A design graph (partial or complete) together with the rule indices applied to reach it
    from the initial graph, and its exact design hash (:attr:`DesignState.key`).
action
    A rule *index*. The actions of a state are the rules, in rule order, that have at least one
    applicable match, and only while fewer than ``max_depth`` rules have been applied (the
    original's search depth, 40).
step
    Applying an action at its *first* applicable match (the original never chooses a match).

Backends see only this protocol, so they run unchanged over the real grammar
(:class:`GrammarSpace`) or over the small :class:`~rgdsl.search.toy.ToySpace` their tests use.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol, runtime_checkable

import numpy as np

from rgdsl.diag import DeriveError

__all__ = ["DEFAULT_MAX_DEPTH", "DesignSpace", "DesignState", "GrammarSpace"]

#: The original's ``-d40`` search depth.
DEFAULT_MAX_DEPTH = 40
#: states whose rules' first matches a :class:`GrammarSpace` keeps (see ``actions``)
MATCH_CACHE = 64
#: states whose subtree strings a :class:`GrammarSpace` keeps (see ``step``): a GHS design
#: phase steps every action of each of its walks' states in one round (16 walks, ~10 actions
#: each) and walks on from one of those next states in the next round
SUBTREE_CACHE = 1024


@dataclass(frozen=True)
class DesignState:
    """One point of the design space.

    ``graph`` is whatever the space derives (a networkx graph for :class:`GrammarSpace`);
    ``rules`` the rule indices applied from the initial graph; ``key`` the exact design hash
    (equal keys ⇔ isomorphic designs), used for transpositions and lookup tables.
    """

    graph: Any = field(compare=False, repr=False)
    rules: tuple[int, ...]
    key: str

    @property
    def depth(self) -> int:
        return len(self.rules)


@runtime_checkable
class DesignSpace(Protocol):
    """What a search backend needs from a grammar (see the module docstring)."""

    rule_names: tuple[str, ...]
    max_depth: int
    #: width C of :meth:`features` rows (the GNN input width)
    feature_width: int

    def initial(self) -> DesignState:
        """The start state (the original's single ``robot`` node)."""

    def actions(self, state: DesignState) -> list[int]:
        """Applicable rule indices, ascending; empty when complete or at ``max_depth``."""

    def step(self, state: DesignState, action: int) -> DesignState:
        """``state`` with rule ``action`` applied at its first applicable match."""

    def is_complete(self, state: DesignState) -> bool:
        """True when the design has no nonterminal left."""

    def min_steps_to_complete(self, state: DesignState) -> float:
        """A lower bound on the steps that finish ``state`` (never above the truth)."""

    def features(self, state: DesignState) -> tuple[np.ndarray, np.ndarray]:
        """GNN input ``(x[n, C], adj[n, n])`` for a partial or complete design."""

    def identity(self) -> dict[str, Any]:
        """What makes two spaces the same for a results store (grammar hash, depth)."""


def replay(space: DesignSpace, rules: Sequence[int]) -> DesignState:
    """Re-derive the state reached by ``rules``; raises ``DeriveError`` naming the bad step."""
    state = space.initial()
    for step, action in enumerate(rules):
        if action not in space.actions(state):
            names = space.rule_names
            name = names[action] if 0 <= action < len(names) else "?"
            raise DeriveError(
                f"rule {action} ({name!r}) has no applicable match at step {step} of the "
                f"sequence {list(rules)}"
            )
        state = space.step(state, action)
    return state


class GrammarSpace:
    """The design space of a compiled grammar, over :mod:`rgdsl.derive`.

    Parameters
    ----------
    grammar
        A compiled :class:`~rgdsl.derive.grammar.Grammar`.
    max_depth
        At most this many rules are applied (the original's ``-d40``).
    """

    def __init__(self, grammar: Any, *, max_depth: int = DEFAULT_MAX_DEPTH) -> None:
        from rgdsl import derive
        from rgdsl.derive.match import host_index

        self._derive = derive
        self._host_index = host_index
        self.grammar = grammar
        self.max_depth = max_depth
        self.rule_names = tuple(grammar.rule_names)
        self._labels = tuple(grammar.pattern_labels)
        self._bound = derive.CompletionBound(grammar)
        from rgdsl.search.ghs.features import FEATURE_BASE_WIDTH, DesignFeatures

        self.feature_width = FEATURE_BASE_WIDTH + len(self._labels)
        self._features = DesignFeatures(self._labels)
        # the first applicable match of each rule at the latest states, as ``actions`` found
        # them: a search steps every action of a state it has just listed, and matching again
        # was a third of a step
        self._matches: OrderedDict[str, tuple[Any, dict[int, Any]]] = OrderedDict()
        # the subtree strings of the latest states' hashes: a next state's hash reuses every
        # subtree its rule did not touch, so it costs its changed path, not its design (the
        # full hash was two thirds of a step)
        self._subtrees: OrderedDict[str, tuple[Any, dict[int, str]]] = OrderedDict()

    def initial(self) -> DesignState:
        graph = self._derive.initial_graph(self.grammar)
        return DesignState(graph, (), self._hash(graph, None))

    def _hash(self, graph: Any, known: dict[int, str] | None) -> str:
        key, strings = self._derive.canonical_hash_reusing(graph, known)
        self._remember(key, graph, strings)
        return key

    def _remember(self, key: str, graph: Any, strings: dict[int, str] | None) -> None:
        if strings is None:
            return
        self._subtrees[key] = (graph, strings)
        self._subtrees.move_to_end(key)
        if len(self._subtrees) > SUBTREE_CACHE:
            self._subtrees.popitem(last=False)

    def _strings(self, state: DesignState) -> dict[int, str] | None:
        """``state``'s subtree strings, from the cache or computed (``None``: not a tree)."""
        hit = self._subtrees.get(state.key)
        if hit is not None and hit[0] is state.graph:
            self._subtrees.move_to_end(state.key)
            return hit[1]
        strings = self._derive.canonical_hash_reusing(state.graph)[1]
        self._remember(state.key, state.graph, strings)  # its other actions reuse them
        return strings

    def actions(self, state: DesignState) -> list[int]:
        if state.depth >= self.max_depth:
            return []
        return sorted(self._first_matches(state))

    def step(self, state: DesignState, action: int) -> DesignState:
        rule = self.grammar.rules[action]
        hit = self._matches.get(state.key)
        if hit is not None and hit[0] is state.graph and action in hit[1]:
            match = hit[1][action]
        else:
            match = self._derive.first_applicable_match(rule, state.graph)
        if match is None:
            raise DeriveError(f"rule {action} ({rule.name!r}) has no applicable match here")
        graph, new_id = self._derive.rewrite(state.graph, rule, match)
        strings = self._strings(state)
        known = (
            None
            if strings is None
            else self._derive.carried_subtrees(state.graph, strings, new_id, match.nodes)
        )
        return DesignState(graph, (*state.rules, action), self._hash(graph, known))

    def _first_matches(self, state: DesignState) -> dict[int, Any]:
        """Rule index → its first applicable match (``applicable_matches(...)[0]``), for the
        rules that have one; remembered for the last :data:`MATCH_CACHE` states."""
        hit = self._matches.get(state.key)
        if hit is not None and hit[0] is state.graph:
            self._matches.move_to_end(state.key)
            return hit[1]
        graph = state.graph
        index = self._host_index(graph)
        found = {}
        for i, rule in enumerate(self.grammar.rules):
            match = self._derive.first_applicable_match(rule, graph, index=index)
            if match is not None:
                found[i] = match
        self._matches[state.key] = (graph, found)
        if len(self._matches) > MATCH_CACHE:
            self._matches.popitem(last=False)
        return found

    def is_complete(self, state: DesignState) -> bool:
        return bool(self._derive.is_complete(state.graph))

    def min_steps_to_complete(self, state: DesignState) -> float:
        return self._bound(state.graph)

    def features(self, state: DesignState) -> tuple[np.ndarray, np.ndarray]:
        """``robot_features(build_robot(graph))``, without building the robot
        (:class:`~rgdsl.search.ghs.features.DesignFeatures`)."""
        return self._features(state.graph)

    def identity(self) -> dict[str, Any]:
        return {
            "grammar": self.grammar.name,
            "grammar_hash": self.grammar.content_hash,
            "max_depth": self.max_depth,
        }
