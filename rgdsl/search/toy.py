"""A small string grammar with a known optimum, for testing and benchmarking search backends.

The design is a string over ``a b c`` with at most one nonterminal ``S``. Rules, in order::

    0  S -> a S      (prepend a)
    1  S -> S a      (append a: with rule 0 this makes transpositions, e.g. "aSa")
    2  S -> b S
    3  S -> c        (finish)
    4  S -> ""       (finish)

:func:`toy_reward` scores a complete string
``1 - 0.1·((n_a - 3)² + (n_b - 2)²) - 0.2·[does not end with c]`` (rewards of order 1, like the
original's) and calls any string containing ``bb`` invalid (the toy's "self-collision"), so
the optimum is 1.0 (three a's, two separated b's, a final c). It is a real
:class:`DesignSpace`, exercising everything a backend uses (actions, first-match steps,
transpositions, depth limit, features), at microseconds per step.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from rgdsl.search.base import Outcome
from rgdsl.search.space import DesignState

__all__ = ["TOY_OPTIMUM", "ToySpace", "toy_reward"]

_RULES: tuple[tuple[str, str], ...] = (
    ("prepend_a", "aS"),
    ("append_a", "Sa"),
    ("prepend_b", "bS"),
    ("finish_c", "c"),
    ("finish", ""),
)
_ALPHABET = "Sabc"
TOY_OPTIMUM = 1.0


class ToySpace:
    """The toy string grammar (module docstring) with search depth ``max_depth``."""

    rule_names = tuple(name for name, _ in _RULES)
    feature_width = len(_ALPHABET)

    def __init__(self, *, max_depth: int = 12) -> None:
        self.max_depth = max_depth

    def initial(self) -> DesignState:
        return DesignState("S", (), "S")

    def actions(self, state: DesignState) -> list[int]:
        if state.depth >= self.max_depth or "S" not in state.graph:
            return []
        return list(range(len(_RULES)))

    def step(self, state: DesignState, action: int) -> DesignState:
        graph = state.graph.replace("S", _RULES[action][1], 1)
        return DesignState(graph, (*state.rules, action), graph)

    def is_complete(self, state: DesignState) -> bool:
        return "S" not in state.graph

    def min_steps_to_complete(self, state: DesignState) -> float:
        return 1 if "S" in state.graph else 0

    def features(self, state: DesignState) -> tuple[np.ndarray, np.ndarray]:
        """One node per character (at least one), one-hot, chained in order."""
        text = state.graph or "S"
        n = len(text)
        x = np.zeros((n, len(_ALPHABET)))
        for i, ch in enumerate(text):
            x[i, _ALPHABET.index(ch)] = 1.0
        adj = np.zeros((n, n))
        idx = np.arange(n - 1)
        adj[idx, idx + 1] = adj[idx + 1, idx] = 1.0
        return x, adj

    def identity(self) -> dict[str, Any]:
        return {"grammar": "toy", "grammar_hash": "toy-v1", "max_depth": self.max_depth}


def toy_reward(state: DesignState, seed: int = 0) -> Outcome:
    """The toy evaluator (module docstring); ``seed`` is accepted and ignored (deterministic)."""
    text = state.graph
    if "S" in text:
        return Outcome(None, "incomplete design")
    if "bb" in text:
        return Outcome(None, "self-collision (toy: 'bb')")
    miss = (text.count("a") - 3) ** 2 + (text.count("b") - 2) ** 2
    return Outcome(1.0 - 0.1 * miss - (0.0 if text.endswith("c") else 0.2), "")
