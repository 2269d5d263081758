"""Exact design identity: invariance under renumbering, separation, agreement with VF2."""

from __future__ import annotations

import functools
from dataclasses import replace

import networkx as nx
import numpy as np
from derive_fixtures import nt, nt_edge, standard_grammar
from hypothesis import event, given, settings
from hypothesis import strategies as st
from iso_reference import IsoClasses, isomorphic

from rgdsl.derive import (
    ExactKeyTable,
    Step,
    applicable_matches,
    apply_rule,
    canonical_hash,
    derive,
    hash_is_exact,
    initial_graph,
    is_complete,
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


def random_walk(rng: np.random.Generator, max_steps: int) -> tuple[nx.MultiDiGraph, tuple]:
    """A derivation choosing uniformly among every (rule, match) pair, not the first match."""
    G, steps = initial_graph(GRAMMAR), []
    while len(steps) < max_steps and not is_complete(G):
        options = [(r, m) for r in GRAMMAR.rules for m in applicable_matches(r, G)]
        if not options:
            break
        rule, match = options[int(rng.integers(len(options)))]
        G = apply_rule(G, rule, match, check=False)
        steps.append((rule.name, match.nodes))
    return G, tuple(steps)


@functools.cache
def derived_classes() -> tuple[tuple[tuple[nx.MultiDiGraph, tuple], ...], ...]:
    """Complete designs of 400 random walks of at most 13 steps, grouped by VF2 (the reference).

    Short walks reach few designs (16 need 7 steps, 256 need 10), so many designs are reached
    by several derivations: other rule orders and other matches of the same rules.
    """
    rng = np.random.default_rng(0)
    classes, members = IsoClasses(), {}
    for _ in range(400):
        G, steps = random_walk(rng, 13)
        if is_complete(G):
            members.setdefault(classes.add(G), []).append((G, steps))
    return tuple(tuple(m) for m in members.values())


def recoloured(G: nx.MultiDiGraph, rnd) -> nx.MultiDiGraph:
    """``G`` with display-only data changed: random colours and component-type names."""
    H = G.copy()
    for v in H:
        lab = H.nodes[v]["label"]
        if lab.link is not None:
            colour = (rnd.random(), rnd.random(), rnd.random())
            H.nodes[v]["label"] = replace(lab, link=replace(lab.link, color=colour), type_name="x")
    for u, v, k in list(H.edges(keys=True)):
        lab = H.edges[u, v, k]["label"]
        if lab.joint is not None:
            colour = (rnd.random(), rnd.random(), rnd.random())
            H.edges[u, v, k]["label"] = replace(lab, joint=replace(lab.joint, color=colour))
    return H


def near_miss(G: nx.MultiDiGraph, rnd) -> nx.MultiDiGraph:
    """``G`` with one small change that keeps its node and label counts: two node labels or
    two edge labels swapped, one mirror flag flipped, or one leaf moved to another parent.
    Usually another design, sometimes the same one (a swap of two symmetric parts)."""
    H = G.copy()
    edges = list(H.edges(keys=True))
    how = rnd.choice(["nodes", "edges", "mirror", "leaf"])
    if how == "nodes" and len(H) >= 2:
        u, v = rnd.sample(sorted(H), 2)
        H.nodes[u]["label"], H.nodes[v]["label"] = H.nodes[v]["label"], H.nodes[u]["label"]
    elif how == "edges" and len(edges) >= 2:
        a, b = rnd.sample(edges, 2)
        H.edges[a]["label"], H.edges[b]["label"] = H.edges[b]["label"], H.edges[a]["label"]
    elif how == "mirror" and edges:
        e = rnd.choice(edges)
        H.edges[e]["label"] = replace(H.edges[e]["label"], mirror=not H.edges[e]["label"].mirror)
    elif edges:
        leaves = [v for v in H if H.out_degree(v) == 0 and H.in_degree(v) > 0]
        leaf = rnd.choice(leaves)
        (parent, _, key, data) = next(iter(H.in_edges(leaf, keys=True, data=True)))
        others = [v for v in H if v not in (leaf, parent)]
        if others and H.in_degree(leaf) == 1:
            H.remove_edge(parent, leaf, key)
            H.add_edge(rnd.choice(others), leaf, **data)
    return H


#: how the second design of a pair is made (near misses twice as often)
KINDS = ["other derivation", "renumbered copy", "near miss", "near miss", "independent"]


@settings(max_examples=120, deadline=None)
@given(
    st.sampled_from(
        ["other derivation", "renumbered copy", "near miss", "near miss", "independent"]
    ),
    st.integers(0, 10_000),
    st.integers(1, 30),
    st.randoms(use_true_random=False),
)
def test_equal_hash_iff_isomorphic(kind, seed, steps, rnd) -> None:
    """Pairs drawn to be the same design about half the time, judged by networkx's VF2."""
    if kind == "other derivation":  # the same design derived in another order or match
        group = rnd.choice([g for g in derived_classes() if len(g) >= 2])
        (a, _), (b, _) = rnd.sample(group, 2)
    else:
        a = random_design(seed, steps)
        if kind == "renumbered copy":
            perm = list(range(len(a)))
            rnd.shuffle(perm)
            edge_perm = list(range(a.number_of_edges()))
            rnd.shuffle(edge_perm)
            b = permuted(recoloured(a, rnd), perm, edge_perm)
        elif kind == "near miss":
            b = near_miss(a, rnd)
        else:
            b = random_design(rnd.randrange(10_000), steps)
    same = isomorphic(a, b)
    event(f"{kind}: {'isomorphic' if same else 'different'}")
    assert (canonical_hash(a) == canonical_hash(b)) == same
    assert same_design(a, b) == same


def test_the_derived_pairs_are_other_derivations_of_one_design() -> None:
    """The "other derivation" pairs above are real: one design, several rule sequences."""
    groups = [g for g in derived_classes() if len({steps for _, steps in g}) >= 2]
    assert len(groups) >= 10
    for group in groups:
        assert len({canonical_hash(G) for G, _ in group}) == 1
    hashes = [canonical_hash(g[0][0]) for g in derived_classes()]
    assert len(set(hashes)) == len(hashes)  # one hash per VF2 class: none merged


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
