"""Counting a grammar's designs: which method answers, when it falls back, how it is checked.

Two exact methods count distinct complete designs (up to labelled isomorphism, each credited
with its minimal derivation length): generating polynomials over derivation trees
(:func:`rgdsl.derive.count_dp.count_designs_dp`, fast, for grammars in its class) and the
breadth-first state search (:func:`rgdsl.derive.count.count_designs`, the reference, the only
one for first-match semantics). The policy lives here so that ``rgc count`` and a script give
the same answer by the same route:

- the default is the polynomials; a grammar outside their class falls back to the state search
  with a note saying why;
- ``first_match`` needs the state search (the polynomials count the language, all matches);
- when both ran (``enumerate``) they must agree, else it is a bug in rgdsl (DeriveError);
- ``enumerate`` also walks every derivation one by one (exponential: small budgets only) and
  checks the state search's designs against it by isomorphism (:func:`naive_check`).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any, Literal

from rgdsl.diag import ConfigError, DeriveError

if TYPE_CHECKING:
    import networkx as nx

    from rgdsl.derive.count import CountResult
    from rgdsl.derive.count_dp import DPCountResult
    from rgdsl.derive.grammar import Grammar

__all__ = ["CountReport", "NaiveCheck", "count", "naive_check"]

Method = Literal["dp", "states"]


@dataclass(frozen=True)
class CountReport:
    """The answer of :func:`count` and the route to it.

    ``dp`` is the polynomials' result (``None`` when they did not run or fell back),
    ``states`` the state search's (``None`` when it was not needed); ``fallback`` says why
    the polynomials gave way to the state search, or is ``""``.
    """

    max_steps: int
    first_match: bool
    dp: DPCountResult | None
    states: CountResult | None
    fallback: str = ""

    @property
    def count(self) -> int:
        return self.dp.count if self.dp is not None else self.states.count  # type: ignore[union-attr]

    @property
    def by_steps(self) -> dict[int, int]:
        return self.dp.by_steps if self.dp is not None else self.states.by_steps  # type: ignore[union-attr]


@dataclass(frozen=True)
class NaiveCheck:
    """What walking every derivation one by one found: how many derivations, and how many
    distinct complete designs among them (told apart by isomorphism, not by hash)."""

    walked: int
    designs: int


def count(
    grammar: Grammar,
    max_steps: int,
    *,
    method: Method | None = None,
    first_match: bool = False,
    enumerate: bool = False,
    verify_steps: int = 7,
    max_states: int | None = 100_000,
    max_memory: int | None = 2048 * 2**20,
    progress: Callable[[int, int], None] | None = None,
    note: Callable[[str], None] | None = None,
) -> CountReport:
    """Count ``grammar``'s distinct complete designs within ``max_steps`` (see the module
    docstring for the policy). ``note`` hears the fallback reason when it happens, before the
    state search starts; ``progress(depth, states)`` is the state search's."""
    from rgdsl.derive.count import count_designs
    from rgdsl.derive.count_dp import NotDecomposableError, count_designs_dp

    if first_match and method == "dp":
        raise ConfigError(
            "--method dp counts the grammar's language (all matches); --first-match needs "
            "--method states"
        )
    dp = None
    fallback = ""
    if not first_match and method != "states":
        try:
            dp = count_designs_dp(grammar, max_steps, verify_steps=verify_steps)
        except NotDecomposableError as exc:
            fallback = str(exc)
            if note is not None:
                note(fallback)
    states = None
    if dp is None or enumerate:
        states = count_designs(
            grammar,
            max_steps,
            mode="first" if first_match else "all",
            keep_derivations=enumerate,
            max_states=max_states,
            max_memory=max_memory,
            progress=progress,
        )
    if dp is not None and states is not None and dp.by_steps != states.by_steps:
        raise DeriveError(
            f"count mismatch: generating polynomials give {_fmt(dp.by_steps)} designs by "
            f"minimal steps, the state search {_fmt(states.by_steps)}; this is a bug in rgdsl, "
            "please report it"
        )
    return CountReport(max_steps, first_match, dp, states, fallback)


def naive_check(grammar: Grammar, report: CountReport) -> NaiveCheck:
    """Walk every derivation of ``grammar`` within the budget and check the state search
    against it: each design it found must be isomorphic to exactly one distinct design of the
    walk, and the walk may have no other (DeriveError, a bug in rgdsl, when not).

    Designs are told apart by networkx's VF2 on their labels (colours blanked), never by
    :func:`~rgdsl.derive.hashing.canonical_hash`, which the state search dedupes with: a
    check that used it could not catch an error in it.
    """
    from rgdsl.derive.count import iter_derivations
    from rgdsl.derive.derivation import derive
    from rgdsl.derive.design import is_complete

    states = report.states
    if states is None or any(steps is None for steps in states.designs.values()):
        raise ConfigError("the naive check needs the state search's derivations (enumerate)")
    mode = "first" if report.first_match else "all"
    walk = _IsoClasses()
    walked = 0
    for _, G in iter_derivations(grammar, report.max_steps, mode=mode):
        walked += 1
        if is_complete(G):
            walk.add(G)
    found = {walk.find(derive(grammar, steps or ())) for steps in states.designs.values()}
    if None in found or len(found) != len(states.designs) or len(walk) != len(found):
        raise DeriveError(
            f"count mismatch: the state search found {len(states.designs)} designs, naive "
            f"enumeration {len(walk)} (by isomorphism); this is a bug in rgdsl, please "
            f"report it"
        )
    return NaiveCheck(walked, len(walk))


def _physical(label: Any) -> Any:
    """``label`` without its display-only colour (type names never compare)."""
    for part in ("link", "joint"):
        attrs = getattr(label, part, None)
        if attrs is not None:
            return replace(label, **{part: replace(attrs, color=(0.0, 0.0, 0.0))})
    return label


def _edge_labels(edges: dict[Any, Any]) -> Counter[Any]:
    return Counter(_physical(d["label"]) for d in edges.values())


class _IsoClasses:
    """Design graphs grouped by labelled isomorphism (VF2), bucketed by a cheap invariant."""

    def __init__(self) -> None:
        self._buckets: dict[tuple[Any, ...], list[nx.MultiDiGraph]] = {}

    def __len__(self) -> int:
        return sum(len(b) for b in self._buckets.values())

    @staticmethod
    def _invariant(G: nx.MultiDiGraph) -> tuple[Any, ...]:
        nodes = Counter(_physical(d["label"]) for _, d in G.nodes(data=True))
        edges = Counter(_physical(d["label"]) for _, _, d in G.edges(data=True))
        return (len(G), G.number_of_edges(), frozenset(nodes.items()), frozenset(edges.items()))

    def _match(self, G: nx.MultiDiGraph) -> tuple[list[nx.MultiDiGraph], int | None]:
        from networkx.algorithms.isomorphism import DiGraphMatcher

        bucket = self._buckets.setdefault(self._invariant(G), [])
        for i, H in enumerate(bucket):
            matcher = DiGraphMatcher(
                H,
                G,
                node_match=lambda a, b: _physical(a["label"]) == _physical(b["label"]),
                edge_match=lambda a, b: _edge_labels(a) == _edge_labels(b),
            )
            if matcher.is_isomorphic():
                return bucket, i
        return bucket, None

    def add(self, G: nx.MultiDiGraph) -> None:
        bucket, i = self._match(G)
        if i is None:
            bucket.append(G)

    def find(self, G: nx.MultiDiGraph) -> tuple[int, int] | None:
        """An identifier of ``G``'s class, or ``None`` when it is in no class."""
        bucket, i = self._match(G)
        return None if i is None else (id(bucket), i)


def _fmt(counts: dict[int, int]) -> str:
    return ", ".join(f"{k}: {n}" for k, n in sorted(counts.items())) or "none"
