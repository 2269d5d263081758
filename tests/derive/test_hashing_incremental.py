"""A next state's hash from its parent's subtrees: the same hash as computing it in full."""

from __future__ import annotations

import numpy as np
import pytest
from derive_fixtures import nt, nt_edge

from rgdsl.derive import (
    INCREMENTAL_LIMIT,
    canonical_hash,
    canonical_hash_reusing,
    carried_subtrees,
    first_applicable_match,
    initial_graph,
    rewrite,
)
from rgdsl.derive.design import from_records
from rgdsl.lang import load_grammar
from rgdsl.search import GrammarSpace

SHIPPED = ["standard", "legged", "simple", "wheel", "headtail", "asymmetric"]


def every_next_state(name: str, walks: int, seed: int):
    """(parent, child) for every action of every state along random walks, stepped as a
    search steps them."""
    space = GrammarSpace(load_grammar(name))
    rng = np.random.default_rng(seed)
    for _ in range(walks):
        state = space.initial()
        while actions := space.actions(state):
            children = [space.step(state, a) for a in actions]
            yield from ((state, c) for c in children)
            state = children[int(rng.integers(len(children)))]


@pytest.mark.parametrize("name", SHIPPED)
def test_a_search_step_hashes_every_next_state_as_canonical_hash_does(name) -> None:
    pairs = list(every_next_state(name, walks=12, seed=0))
    assert len(pairs) > 100
    for _, child in pairs:
        assert child.key == canonical_hash(child.graph)


def test_carried_subtrees_are_the_rewritten_graphs_own() -> None:
    grammar = load_grammar("standard")
    reused = 0
    for parent, child in every_next_state("standard", walks=4, seed=1):
        rule = grammar.rules[child.rules[-1]]
        match = first_applicable_match(rule, parent.graph)
        graph, new_id = rewrite(parent.graph, rule, match)
        _, before = canonical_hash_reusing(parent.graph)
        carried = carried_subtrees(parent.graph, before, new_id, match.nodes)
        _, after = canonical_hash_reusing(graph)
        assert all(after[v] == text for v, text in carried.items())
        assert not any(new_id[v] in carried for v in match.nodes if new_id[v] >= 0)
        reused += len(carried)
    assert reused > 100


def test_wrong_subtrees_would_change_the_hash() -> None:
    """The reused strings really are used (a test of the test): stale ones give another hash."""
    child = next(c for _, c in every_next_state("standard", 3, 2) if len(c.graph) > 3)
    _, strings = canonical_hash_reusing(child.graph)
    leaf = next(v for v in child.graph if not child.graph._succ[v])
    stale = {leaf: strings[leaf].replace("|", "|x", 1)}
    assert canonical_hash_reusing(child.graph, stale)[0] != child.key


def test_a_graph_that_is_not_a_tree_is_hashed_in_full_without_subtrees() -> None:
    nodes = [(nt("x"), "x", {}) for _ in range(3)]
    triangle = from_records(nodes, [(i, (i + 1) % 3, nt_edge("e")) for i in range(3)])
    key, strings = canonical_hash_reusing(triangle)
    assert key == canonical_hash(triangle) and strings is None


def test_a_design_past_the_limit_is_hashed_in_full_without_subtrees() -> None:
    n = INCREMENTAL_LIMIT + 1
    chain = from_records(
        [(nt("x"), "x", {}) for _ in range(n)], [(i, i + 1, nt_edge("e")) for i in range(n - 1)]
    )
    key, strings = canonical_hash_reusing(chain)
    assert key == canonical_hash(chain) and strings is None


def test_the_initial_graph_has_one_subtree() -> None:
    G = initial_graph(load_grammar("standard"))
    key, strings = canonical_hash_reusing(G)
    assert key == canonical_hash(G) and list(strings) == [0]
