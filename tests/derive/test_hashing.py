"""Exact design identity: invariance under renumbering, separation, agreement with VF2."""

from __future__ import annotations

from dataclasses import replace

import networkx as nx
import numpy as np
from derive_fixtures import nt, nt_edge, standard_grammar
from hypothesis import given, settings
from hypothesis import strategies as st

from rgdsl.derive import (
    ExactKeyTable,
    Step,
    canonical_hash,
    derive,
    hash_is_exact,
    random_derivation,
    replay,
    replay_indices,
    same_design,
)
from rgdsl.derive.design import from_records

GRAMMAR = standard_grammar()


def random_design(seed: int, max_steps: int):
    d = random_derivation(GRAMMAR, np.random.default_rng(seed), max_steps=max_steps)
    return replay(GRAMMAR, d)


def permuted(G: nx.MultiDiGraph, perm: list[int], edge_perm: list[int]) -> nx.MultiDiGraph:
    """The same graph with node ids and edge keys renumbered."""
    H = nx.MultiDiGraph()
    for v in sorted(G, key=lambda v: perm[v]):
        H.add_node(perm[v], **G.nodes[v])
    es = sorted(G.edges(keys=True, data=True), key=lambda e: edge_perm[e[2]])
    for u, v, k, d in es:
        H.add_edge(perm[u], perm[v], key=edge_perm[k], **d)
    return H


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 10_000), st.integers(1, 30), st.randoms(use_true_random=False))
def test_renumbering_nodes_and_edges_never_changes_the_hash(seed, steps, rnd) -> None:
    G = random_design(seed, steps)
    perm = list(range(len(G)))
    rnd.shuffle(perm)
    edge_perm = list(range(G.number_of_edges()))
    rnd.shuffle(edge_perm)
    assert canonical_hash(permuted(G, perm, edge_perm)) == canonical_hash(G)


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 10_000), st.integers(0, 10_000), st.integers(1, 12))
def test_equal_hash_iff_isomorphic(seed_a, seed_b, steps) -> None:
    a = random_design(seed_a, steps)
    b = random_design(seed_b, steps)
    assert (canonical_hash(a) == canonical_hash(b)) == same_design(a, b)


def test_every_standard_design_has_an_exact_hash() -> None:
    for seed in range(30):
        assert hash_is_exact(random_design(seed, 40))


def leg(joints: list[int]):
    # one segment, one leg with len(joints) links of normal type, limb joints as given
    seq = [0, 7, 6, 2] + [4] * (len(joints) - 1) + [5] + [8] * len(joints) + joints
    return replay(GRAMMAR, replay_indices(GRAMMAR, seq))


def test_joint_order_along_a_leg_is_part_of_the_identity() -> None:
    assert canonical_hash(leg([16, 18])) != canonical_hash(leg([18, 16]))


def test_same_design_reached_by_different_orders_shares_the_hash() -> None:
    a = derive(
        GRAMMAR,
        [Step("make_robot"), Step("end_head"), Step("end_tail"), Step("make_body_without_legs")],
    )
    b = derive(
        GRAMMAR,
        [Step("make_robot"), Step("make_body_without_legs"), Step("end_tail"), Step("end_head")],
    )
    assert canonical_hash(a) == canonical_hash(b)


def with_node_label(G, v, label):
    H = G.copy()
    H.nodes[v]["label"] = label
    return H


def test_any_physical_attribute_separates_designs() -> None:
    G = leg([16])
    v = next(v for v in G if G.nodes[v]["label"].link.radius == 0.025)
    lab = G.nodes[v]["label"]
    for field, value in [
        ("length", 0.11),
        ("radius", 0.02),
        ("density", 2.0),
        ("friction", 0.5),
        ("shape", "cylinder"),
        ("base", True),
    ]:
        other = with_node_label(G, v, replace(lab, link=lab.link.with_values(**{field: value})))
        assert canonical_hash(other) != canonical_hash(G), field


def test_colour_and_type_name_are_display_only() -> None:
    G = leg([16])
    lab = G.nodes[0]["label"]
    other = with_node_label(
        G, 0, replace(lab, link=lab.link.with_values(color=(1.0, 0.0, 0.0)), type_name="red")
    )
    assert canonical_hash(other) == canonical_hash(G)


def test_mirror_flag_is_part_of_the_identity() -> None:
    G = leg([16])
    H = G.copy()
    u, v, k = next((u, v, k) for u, v, k, d in H.edges(keys=True, data="label") if d.mirror)
    H.edges[u, v, k]["label"] = replace(H.edges[u, v, k]["label"], mirror=False)
    assert canonical_hash(H) != canonical_hash(G)


def cycles(*lengths: int):
    nodes, edges, base = [], [], 0
    for n in lengths:
        nodes += [(nt("x"), "x", {}) for _ in range(n)]
        edges += [(base + i, base + (i + 1) % n, nt_edge("e")) for i in range(n)]
        base += n
    return from_records(nodes, edges)


def test_non_tree_graphs_fall_back_to_a_non_exact_hash() -> None:
    two, one = cycles(3, 3), cycles(6)
    assert not hash_is_exact(two)
    # Weisfeiler-Lehman cannot tell two triangles from a hexagon ...
    assert canonical_hash(two) == canonical_hash(one)
    # ... but the exact table can.
    table = ExactKeyTable()
    table[two] = "two"
    table[one] = "one"
    assert len(table) == 2 and table[cycles(3, 3)] == "two" and table[one] == "one"


def test_exact_table_keys_trees_by_hash() -> None:
    table = ExactKeyTable()
    table[leg([16])] = 1
    table[leg([16])] = 2
    assert len(table) == 1 and table[leg([16])] == 2 and leg([17]) not in table
