"""The canonical hash is a stored identity: its values never change within HASH_VERSION.

``data/hashes_v1.json`` pins the hashes of the original's FrozenLake design and of seeded
random designs of every shipped grammar, recorded before the serialisation was made
near-linear. The property test compares the serialisation with the definition of the module
doc, written out the direct (quadratic) way, on trees whose siblings differ in depth, share
prefixes and carry awkward symbols, the cases where ordering by ranks could go wrong.
"""

from __future__ import annotations

import json
from pathlib import Path

import networkx as nx
import pytest
from derive_fixtures import large_design
from hypothesis import given, settings
from hypothesis import strategies as st

from rgdsl.derive import HASH_VERSION, canonical_hash, derive, replay_indices
from rgdsl.derive.attrs import JointAttrs, LinkAttrs
from rgdsl.derive.design import from_records
from rgdsl.derive.hashing import canonical_string, edge_key, node_key
from rgdsl.derive.rule import EdgeLabel, NodeLabel
from rgdsl.lang import load_grammar

PINNED = json.loads((Path(__file__).parent / "data" / "hashes_v1.json").read_text())


def definition_string(G: nx.MultiDiGraph, root: int) -> str:
    """``s(v)`` exactly as the module doc defines it, by recursion on subtrees."""

    def s(v: int) -> str:
        parts = sorted(
            "[" + ",".join(sorted(edge_key(d["label"]) for d in es.values())) + "]" + s(c)
            for c, es in G._succ[v].items()
        )
        return "(" + node_key(G._node[v]["label"]) + "|" + ",".join(parts) + ")"

    return f"rgdsl-tree-v{HASH_VERSION}:" + s(root)


def test_hash_version_is_still_1() -> None:
    assert HASH_VERSION == 1


@pytest.mark.parametrize("row", PINNED, ids=lambda r: f"{r['grammar']}-{len(r['indices'])}")
def test_hashes_of_recorded_designs_are_unchanged(row: dict) -> None:
    grammar = load_grammar(row["grammar"])
    G = derive(grammar, replay_indices(grammar, row["indices"]).steps)
    assert canonical_hash(G) == row["hash"]


SYMBOLS = st.sampled_from(["a", "b", "a(", "b|", "x]", "x,", "'", "a)b", ""])
NODE_LABELS = st.one_of(
    SYMBOLS.map(NodeLabel),
    st.floats(0.01, 2.0).map(lambda x: NodeLabel("link", LinkAttrs(length=x))),
)
EDGE_LABELS = st.one_of(
    st.builds(EdgeLabel, st.one_of(st.none(), SYMBOLS), st.none(), st.booleans()),
    st.floats(-1.0, 1.0).map(lambda x: EdgeLabel("j", JointAttrs(offset=x))),
)


@st.composite
def trees(draw: st.DrawFn) -> nx.MultiDiGraph:
    n = draw(st.integers(1, 14))
    labels = [draw(NODE_LABELS) for _ in range(n)]
    edges = []
    for v in range(1, n):
        parent = draw(st.integers(0, v - 1))
        for _ in range(draw(st.integers(1, 2))):
            edges.append((parent, v, draw(EDGE_LABELS)))
    order = draw(st.permutations(range(len(edges))))
    return from_records([(lab, "", {}) for lab in labels], [edges[i] for i in order])


@settings(max_examples=300, deadline=None)
@given(trees())
def test_serialisation_is_the_documented_string(G: nx.MultiDiGraph) -> None:
    assert canonical_string(G) == definition_string(G, 0)


def test_a_large_design_serialises_as_defined() -> None:
    G = large_design(40)
    assert canonical_string(G) == definition_string(G, 0)
