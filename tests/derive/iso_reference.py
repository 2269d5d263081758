"""Design identity decided without rgdsl's hashing: networkx's VF2 on the labels themselves.

The tests of :func:`rgdsl.derive.canonical_hash` and of the design counts need a reference
that shares no code with the hash (not its label serialisation, not its tree encoding, not
:func:`rgdsl.derive.same_design`), so that an error in the hash cannot hide in the reference
too. "The same design" is the definition of rgdsl.derive.hashing's docstring: isomorphic as
labelled multigraphs, comparing symbols, physical attributes and mirror flags, not colours,
component-type names or order.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import replace
from typing import Any

import networkx as nx
from networkx.algorithms.isomorphism import DiGraphMatcher


def physical(label: Any) -> Any:
    """``label`` with its display-only data blanked (its colour: type names never compare)."""
    for part in ("link", "joint"):
        attrs = getattr(label, part, None)
        if attrs is not None:
            return replace(label, **{part: replace(attrs, color=(0.0, 0.0, 0.0))})
    return label


def _edge_labels(edges: dict) -> Counter:
    return Counter(physical(d["label"]) for d in edges.values())


def isomorphic(G1: nx.MultiDiGraph, G2: nx.MultiDiGraph) -> bool:
    """Whether ``G1`` and ``G2`` are the same design (VF2 with label matching)."""
    if len(G1) != len(G2) or G1.number_of_edges() != G2.number_of_edges():
        return False
    matcher = DiGraphMatcher(
        G1,
        G2,
        node_match=lambda a, b: physical(a["label"]) == physical(b["label"]),
        edge_match=lambda a, b: _edge_labels(a) == _edge_labels(b),
    )
    return matcher.is_isomorphic()


def _invariant(G: nx.MultiDiGraph) -> tuple:
    """Cheap isomorphism invariant to bucket graphs before VF2."""
    nodes = Counter(physical(d["label"]) for _, d in G.nodes(data=True))
    edges = Counter(physical(d["label"]) for _, _, d in G.edges(data=True))
    return (len(G), G.number_of_edges(), frozenset(nodes.items()), frozenset(edges.items()))


class IsoClasses:
    """Graphs grouped into isomorphism classes, each class keeping its first graph."""

    def __init__(self) -> None:
        self._buckets: dict[tuple, list[int]] = {}
        self.representatives: list[nx.MultiDiGraph] = []

    def add(self, G: nx.MultiDiGraph) -> int:
        """The class index of ``G`` (a new class if it is isomorphic to none so far)."""
        bucket = self._buckets.setdefault(_invariant(G), [])
        for i in bucket:
            if isomorphic(self.representatives[i], G):
                return i
        self.representatives.append(G)
        bucket.append(len(self.representatives) - 1)
        return bucket[-1]

    def __len__(self) -> int:
        return len(self.representatives)
