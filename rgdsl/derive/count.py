"""Counting the distinct designs a grammar derives within a step budget.

"Distinct" is exact design identity (:mod:`rgdsl.derive.hashing`: labelled isomorphism); a
design counts when *some* derivation of at most ``max_steps`` steps yields it.

Method: dynamic programming over the state graph
-------------------------------------------------
Derivations are far more numerous than the states they pass through: the same design is
reached by every interleaving of independent rule applications (transpositions). So instead of
walking derivations one by one, :func:`count_designs` runs a breadth-first search over
*distinct states*, merged by exact identity. A state is expanded once, at the first (hence
smallest) depth it is reached, so every design is credited with its minimal derivation
length. States that cannot be finished in the remaining budget are pruned with an admissible
bound: every nonterminal node needs a rule application that relabels or deletes it, and one
application handles at most ``k`` of them (``k`` read off the grammar's rules).

Two action models:

- ``mode="all"`` (default): any applicable match of any rule, i.e. the grammar's language.
  Isomorphic states have the same futures here, so merging by canonical hash is exact.
- ``mode="first"``: the original's search action space, each rule at its first applicable
  match only. "First" depends on node order, so states are merged by their exact *ordered*
  form instead.

Cost grows with the number of distinct states within the budget. For the standard grammar
that is about ×3.5 per step (1,664 states at 8 steps, 5,289 at 9, 20,886 at 10: 2 s, 5 s and
30 s on one core), so budgets up to ~12 steps are practical; the full 40-step space holds
300,239,975,158,033 designs and no state-by-state method can reach it. The naive walk over
derivations is far worse (4,009,245 derivations for 7 steps against 481 states).
:func:`iter_derivations` is that naive reference (every derivation, no merging), used to
cross-check the count for small budgets.

For large budgets use :func:`rgdsl.derive.count_dp.count_designs_dp` (generating polynomials
over derivation trees, milliseconds at 40 steps; ``rgc count``'s default). This module stays
the exact reference it is checked against, and the only method for ``mode="first"`` and for
grammars outside the DP's class (docs/count.md).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Literal

import networkx as nx

from rgdsl.derive.apply import apply_rule
from rgdsl.derive.bounds import CompletionBound
from rgdsl.derive.derivation import Step
from rgdsl.derive.design import initial_graph, is_complete, ordered_edges
from rgdsl.derive.grammar import Grammar
from rgdsl.derive.hashing import ExactKeyTable, canonical_hash, design_key, edge_key, node_key
from rgdsl.derive.match import HostIndex, applicable_matches, first_applicable_match
from rgdsl.diag import ConfigError

__all__ = [
    "BYTES_PER_ELEMENT",
    "DEFAULT_MAX_MEMORY",
    "DEFAULT_MAX_STATES",
    "CountResult",
    "count_designs",
    "iter_derivations",
    "ordered_key",
]

#: Distinct states the search stores by default (each costs about 1-2 ms to expand).
DEFAULT_MAX_STATES = 100_000
#: Memory the held frontier may take by default, estimated from its nodes and edges.
DEFAULT_MAX_MEMORY = 2 * 1024**3
#: Bytes one node or edge of a held state costs (networkx's dicts; measured about 540).
BYTES_PER_ELEMENT = 600

Mode = Literal["all", "first"]


@dataclass
class CountResult:
    """What :func:`count_designs` found.

    ``designs`` maps each complete design's canonical hash to one shortest derivation of it
    (``None`` unless derivations were kept). ``by_steps[k]`` is how many designs need exactly
    ``k`` steps at least. ``states`` counts the distinct states expanded.
    """

    max_steps: int
    mode: Mode
    designs: dict[str, tuple[Step, ...] | None] = field(default_factory=dict)
    by_steps: dict[int, int] = field(default_factory=dict)
    states: int = 0

    @property
    def count(self) -> int:
        return len(self.designs)


def ordered_key(G: nx.MultiDiGraph) -> str:
    """Exact text of ``G`` *with* its node and edge order (for first-match semantics)."""
    nodes = ";".join(node_key(G.nodes[v]["label"]) for v in range(len(G)))
    edges = ";".join(f"{u}>{v}:{edge_key(lab)}" for u, v, _, lab in ordered_edges(G))
    return nodes + "||" + edges


class _Seen:
    """Exact set of states: by canonical hash, or by ordered form in first-match mode."""

    def __init__(self, mode: Mode) -> None:
        self.mode = mode
        self.keys: set[str] = set()
        self.other = ExactKeyTable()

    @property
    def size(self) -> int:
        return len(self.keys) + len(self.other)

    def add(self, G: nx.MultiDiGraph) -> bool:
        """Add ``G``; False if an equal state was there already."""
        if self.mode == "first":
            key = ordered_key(G)
        else:
            key, exact = design_key(G)
            if not exact:
                if G in self.other:
                    return False
                self.other[G] = True
                return True
        if key in self.keys:
            return False
        self.keys.add(key)
        return True


def _successors(
    grammar: Grammar, G: nx.MultiDiGraph, mode: Mode
) -> Iterator[tuple[Step, nx.MultiDiGraph]]:
    index = HostIndex(G)
    for rule in grammar.rules:
        if mode == "first":
            m = first_applicable_match(rule, G, index=index)
            if m is not None:
                yield Step(rule.name, 0), apply_rule(G, rule, m, check=False)
        else:
            for i, m in enumerate(applicable_matches(rule, G, index=index)):
                yield Step(rule.name, i), apply_rule(G, rule, m, check=False)


def count_designs(
    grammar: Grammar,
    max_steps: int,
    *,
    mode: Mode = "all",
    keep_derivations: bool = False,
    max_states: int | None = DEFAULT_MAX_STATES,
    max_memory: int | None = DEFAULT_MAX_MEMORY,
    progress: Callable[[int, int], None] | None = None,
) -> CountResult:
    """Count the distinct complete designs derivable in at most ``max_steps`` steps.

    Parameters
    ----------
    grammar, max_steps
        The grammar and the step budget.
    mode
        ``"all"`` matches or the original's ``"first"`` match per rule (see the module doc).
    keep_derivations
        Record one shortest derivation per design (more memory).
    max_states
        Refuse (:class:`ConfigError`) as soon as more distinct states than this are stored,
        instead of running for hours (``None``: no limit).
    max_memory
        Refuse as soon as the states held for the next step would take more than this many
        bytes (estimated at :data:`BYTES_PER_ELEMENT` per node and edge), well before the
        process runs out of memory (``None``: no limit).
    progress
        Called as ``progress(depth, states)`` after each step, so a caller can show that a
        long count is moving.
    """
    if max_steps < 0:
        raise ConfigError(f"max_steps must be >= 0, not {max_steps}")
    if mode not in ("all", "first"):
        raise ConfigError(f"mode must be 'all' or 'first', not {mode!r}")
    result = CountResult(max_steps, mode)
    bound = CompletionBound(grammar)
    seen = _Seen(mode)
    G0 = initial_graph(grammar)
    seen.add(G0)
    frontier: list[tuple[nx.MultiDiGraph, tuple[Step, ...] | None]] = [
        (G0, () if keep_derivations else None)
    ]

    def record(G: nx.MultiDiGraph, steps: tuple[Step, ...] | None, depth: int) -> None:
        if is_complete(G):
            h = canonical_hash(G)
            if h not in result.designs:
                result.designs[h] = steps
                result.by_steps[depth] = result.by_steps.get(depth, 0) + 1

    def too_many(depth: int) -> ConfigError:
        return ConfigError(
            f"counting {grammar.name!r} within {max_steps} steps needs more than the limit of "
            f"{max_states} distinct states (reached at step {depth + 1}; each costs about "
            f"1-2 ms); lower --max-steps, or raise --max-states (max_states=) to go on"
        )

    def too_big(depth: int, held: int) -> ConfigError:
        return ConfigError(
            f"counting {grammar.name!r} within {max_steps} steps would hold more than "
            f"{max_memory / 2**20:,.0f} MiB of partial designs (about {held:,} nodes and "
            f"edges at step {depth + 1}); lower --max-steps, or raise --max-memory "
            f"(max_memory=) if this machine has the memory"
        )

    record(G0, frontier[0][1], 0)
    held_limit = None if max_memory is None else max_memory // BYTES_PER_ELEMENT
    held = len(G0)  # nodes and edges of the frontier and of the next one, both alive
    for depth in range(max_steps):
        remaining = max_steps - depth - 1
        nxt: list[tuple[nx.MultiDiGraph, tuple[Step, ...] | None]] = []
        held_next = 0
        for G, steps in frontier:
            result.states += 1
            for step, H in _successors(grammar, G, mode):
                if bound(H) > remaining or not seen.add(H):
                    continue
                if max_states is not None and seen.size > max_states:
                    raise too_many(depth)
                held_next += len(H) + H.number_of_edges()
                if held_limit is not None and held + held_next > held_limit:
                    raise too_big(depth, held + held_next)
                path = None if steps is None else (*steps, step)
                record(H, path, depth + 1)
                nxt.append((H, path))
        frontier, held = nxt, held_next
        if progress is not None:
            progress(depth + 1, seen.size)
    result.states += len(frontier)
    return result


def iter_derivations(
    grammar: Grammar, max_steps: int, *, mode: Mode = "all"
) -> Iterator[tuple[tuple[Step, ...], nx.MultiDiGraph]]:
    """Every derivation of at most ``max_steps`` steps, one by one (the naive reference).

    Lazily yields ``(steps, graph)`` in depth-first order, the empty derivation first.
    Exponential in ``max_steps``: only for small budgets and for cross-checking.
    """

    def walk(G: nx.MultiDiGraph, steps: tuple[Step, ...]) -> Iterator:
        yield steps, G
        if len(steps) < max_steps:
            for step, H in _successors(grammar, G, mode):
                yield from walk(H, (*steps, step))

    yield from walk(initial_graph(grammar), ())
