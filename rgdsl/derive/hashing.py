"""Exact design identity: a canonical form of design graphs, hashed with SHA-256.

What "the same design" means
----------------------------
Two design graphs are the same design when they are isomorphic as labelled directed
multigraphs: there is a bijection of nodes that maps every node to one with an equal label and
every edge to one with an equal label, mirror flag included. Compared are the symbol and every
physical attribute; **not** compared are display-only data (colours, component-type names,
rule-local names, provenance) and node/edge order. So two designs whose sibling subtrees are
listed in a different edge order are the same design (their robots differ only in the order
of their degrees of freedom), while joint order *along* a leg is part of the structure.

How it is computed
------------------
Every design the shipped grammars derive, partial or complete, is a rooted *multi-tree*: one
node without parents, and every other node has exactly one distinct parent (possibly through
several parallel edges, like a mirrored limb pair). For these the hash is an AHU / Merkle
encoding over the **full canonical serialisation**::

    s(v) = "(" label(v) "|" sorted( "[" sorted(labels of the edges v→c) "]" s(c) ) ")"

built bottom-up as one string and hashed once with SHA-256 at the end, so two different
designs can only share a hash through a SHA-256 collision (:func:`hash_is_exact` is ``True``).

Any other graph (several roots, a cycle, a shared child with two parents) gets a
Weisfeiler-Lehman hash: isomorphic graphs still share it, but two non-isomorphic ones may too
(``hash_is_exact`` is ``False``). :class:`ExactKeyTable` is a dict keyed by designs that
confirms such hashes with an exact isomorphism test, so it is exact for every graph.

The original's ``std::hash<Graph>`` is a local invariant that merges non-isomorphic designs
(docs/compatibility.md §6.4); :data:`HASH_VERSION` marks this scheme, which replaces it.
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterable, Iterator
from dataclasses import fields
from typing import Any

import networkx as nx

from rgdsl.derive.rule import EdgeLabel, NodeLabel

__all__ = [
    "HASH_VERSION",
    "INCREMENTAL_LIMIT",
    "ExactKeyTable",
    "canonical_hash",
    "canonical_hash_reusing",
    "canonical_string",
    "carried_subtrees",
    "design_key",
    "edge_key",
    "hash_is_exact",
    "node_key",
    "same_design",
]

#: Version of the canonical form; bumped (with a warning) whenever the hashes change.
HASH_VERSION = 1

_DISPLAY_ONLY = frozenset({"color"})
_CACHE: dict[int, tuple[Any, str]] = {}


def _value(x: Any) -> Any:
    if isinstance(x, float):
        return x + 0.0  # -0.0 == 0.0, so they must serialise alike
    if isinstance(x, tuple):
        return tuple(_value(v) for v in x)
    return x


def _attrs(record: Any) -> tuple:
    if record is None:
        return ()
    return tuple(
        (f.name, _value(getattr(record, f.name)))
        for f in fields(record)
        if f.name not in _DISPLAY_ONLY
    )


def _cached(label: Any, make: Any) -> str:
    entry = _CACHE.get(id(label))
    if entry is not None and entry[0] is label:
        return entry[1]
    if len(_CACHE) > 200_000:
        _CACHE.clear()
    text = make(label)
    _CACHE[id(label)] = (label, text)
    return text


def node_key(label: NodeLabel) -> str:
    """Canonical text of a node label (symbol and link attributes, colour excluded)."""
    return _cached(label, lambda lab: repr(("n", lab.symbol, _attrs(lab.link))))


def edge_key(label: EdgeLabel) -> str:
    """Canonical text of an edge label (symbol, joint attributes and mirror flag)."""
    return _cached(label, lambda lab: repr(("e", lab.symbol, lab.mirror, _attrs(lab.joint))))


def _multitree_root(G: nx.MultiDiGraph) -> int | None:
    """The root if ``G`` is a rooted multi-tree (see the module doc), else ``None``."""
    roots = [v for v in G if not G._pred[v]]
    if len(roots) != 1:
        return None
    if any(len(G._pred[v]) > 1 for v in G):
        return None
    seen = {roots[0]}
    stack = [roots[0]]
    while stack:
        for c in G._succ[stack.pop()]:
            if c in seen:
                return None
            seen.add(c)
            stack.append(c)
    return roots[0] if len(seen) == len(G) else None


def _tree_string(G: nx.MultiDiGraph, root: int) -> str:
    """The serialisation of the module doc, in time near-linear in the size of the design.

    Building ``s(v)`` by concatenating the children's strings copies every subtree once per
    ancestor (quadratic on a long chain: 7 s at 10k links). Instead, siblings are ordered by
    *ranks*: every piece of ``s`` (a label ``repr``, a bracketed edge list, a whole ``s(c)``)
    is self-delimiting, so no piece is a proper prefix of another and comparing two strings
    ``"(" K "|" parts ")"`` character by character is the same as comparing the tuples
    ``(K, (part, ...))``, and comparing ``"[" edges "]" s(c)`` the same as comparing
    ``("[" edges "]", s(c))`` (``")"`` sorts before ``","``, so a shorter part list sorts
    first, as tuples do). All children of one depth are ranked together (the rank order is the
    string order), then their parents are ranked by their tuples of child ranks. The string is
    written once at the end, in the ranked order: the same characters as before, so the
    hashes do not change (``tests/derive/data/hashes_v1.json`` pins them).
    """
    levels = [[root]]
    while True:
        nxt = [c for v in levels[-1] for c in G._succ[v]]
        if not nxt:
            break
        levels.append(nxt)
    rank: dict[int, int] = {}
    children: dict[int, list[tuple[str, int]]] = {}
    for level in reversed(levels):
        keys: dict[int, tuple] = {}
        for v in level:
            parts = []
            for c, edges in G._succ[v].items():
                labels = sorted(edge_key(d["label"]) for d in edges.values())
                parts.append(("[" + ",".join(labels) + "]", rank[c], c))
            parts.sort(key=lambda p: (p[0], p[1]))
            children[v] = [(p[0], p[2]) for p in parts]
            keys[v] = (node_key(G._node[v]["label"]), tuple((p[0], p[1]) for p in parts))
        distinct = sorted(set(keys.values()))
        position = {key: i for i, key in enumerate(distinct)}
        for v in level:
            rank[v] = position[keys[v]]
    out = [f"rgdsl-tree-v{HASH_VERSION}:"]
    stack: list[tuple[str, int] | str] = [("", root)]
    while stack:
        item = stack.pop()
        if isinstance(item, str):
            out.append(item)
            continue
        prefix, v = item
        out.append(prefix + "(" + node_key(G._node[v]["label"]) + "|")
        stack.append(")")
        kids = children[v]
        for i in range(len(kids) - 1, -1, -1):
            bracket, c = kids[i]
            stack.append(("," + bracket if i else bracket, c))
    return "".join(out)


#: :func:`canonical_hash_reusing` keeps per-subtree strings only for designs up to this many
#: nodes: a subtree's string holds its whole subtree, so their total length grows with size
#: times depth (quadratic on a long chain), where :func:`_tree_string` stays near-linear.
INCREMENTAL_LIMIT = 256


def canonical_hash_reusing(
    G: nx.MultiDiGraph, known: dict[int, str] | None = None
) -> tuple[str, dict[int, str] | None]:
    """:func:`canonical_hash` of ``G`` and the serialisation ``s(v)`` of every subtree, reusing
    the subtrees in ``known`` (node → ``s(node)`` of *this* graph, e.g. from
    :func:`carried_subtrees`).

    A search hashes every next state of every state it walks, and a rewrite changes one
    subtree's ancestors only: the other subtrees' strings carry over, so a next state costs its
    changed path instead of its whole design. The hash is the one :func:`canonical_hash`
    gives, character for character: siblings are ordered by ``(edge labels, s(child))``, which
    is the rank order of :func:`_tree_string` (its docstring). The subtree strings are
    ``None`` (and the hash computed in full) for a design that is not a rooted multi-tree or
    has more than :data:`INCREMENTAL_LIMIT` nodes.

    Examples
    --------
    >>> from rgdsl.derive.grammar import Grammar
    >>> from rgdsl.derive.design import initial_graph
    >>> G = initial_graph(Grammar("g", "s", 1, (), ()))
    >>> h, strings = canonical_hash_reusing(G)
    >>> h == canonical_hash(G), sorted(strings)
    (True, [0])
    """
    root = _multitree_root(G) if len(G) <= INCREMENTAL_LIMIT else None
    if root is None:
        return canonical_hash(G), None
    strings = dict(known) if known else {}
    nodes, succ = G._node, G._succ
    stack = [root]
    while stack:
        v = stack[-1]
        if v in strings:
            stack.pop()
            continue
        todo = [c for c in succ[v] if c not in strings]
        if todo:
            stack.extend(todo)
            continue
        stack.pop()
        parts = sorted(
            (
                "[" + ",".join(sorted(edge_key(d["label"]) for d in edges.values())) + "]",
                strings[c],
            )
            for c, edges in succ[v].items()
        )
        strings[v] = (
            "(" + node_key(nodes[v]["label"]) + "|" + ",".join(b + t for b, t in parts) + ")"
        )
    text = f"rgdsl-tree-v{HASH_VERSION}:" + strings[root]
    return hashlib.sha256(text.encode()).hexdigest(), strings


def carried_subtrees(
    G: nx.MultiDiGraph, strings: dict[int, str], new_id: list[int], rewritten: Iterable[int]
) -> dict[int, str]:
    """The subtree strings of ``G`` that hold in the graph a rewrite of ``G`` produced,
    renumbered: every subtree except those of the ``rewritten`` nodes (the match) and their
    ancestors. ``new_id[v]`` is host node ``v``'s id in the new graph (see
    :func:`~rgdsl.derive.apply.rewrite`).

    A rule only relabels, deletes or adds edges at matched nodes, so a subtree without one is
    the same subtree, node for node, in the new graph."""
    dirty = set(rewritten)
    stack = list(dirty)
    pred = G._pred
    while stack:
        for p in pred[stack.pop()]:
            if p not in dirty:
                dirty.add(p)
                stack.append(p)
    return {new_id[v]: text for v, text in strings.items() if v not in dirty}


def _wl_string(G: nx.MultiDiGraph) -> str:
    colour = {v: node_key(d["label"]) for v, d in G._node.items()}
    for _ in range(max(1, len(G))):
        new = {}
        for v in G:
            out = sorted(
                edge_key(d["label"]) + colour[c]
                for c, es in G._succ[v].items()
                for d in es.values()
            )
            inc = sorted(
                edge_key(d["label"]) + colour[p]
                for p, es in G._pred[v].items()
                for d in es.values()
            )
            text = colour[v] + "|" + ",".join(out) + "|" + ",".join(inc)
            new[v] = hashlib.sha256(text.encode()).hexdigest()
        if len(set(new.values())) == len(set(colour.values())):
            colour = new
            break
        colour = new
    return f"rgdsl-wl-v{HASH_VERSION}:" + ",".join(sorted(colour.values()))


def canonical_string(G: nx.MultiDiGraph) -> str:
    """The canonical serialisation behind :func:`canonical_hash` (exact for multi-trees)."""
    root = _multitree_root(G)
    if root is not None:
        return _tree_string(G, root)
    return _wl_string(G)


def canonical_hash(G: nx.MultiDiGraph) -> str:
    """SHA-256 hex digest identifying the design up to labelled isomorphism.

    Isomorphic designs always share it. For rooted multi-trees (every design of the shipped
    grammars) non-isomorphic designs never do, barring a SHA-256 collision; for other graphs
    see :func:`hash_is_exact` and :class:`ExactKeyTable`.

    Examples
    --------
    >>> from rgdsl.derive.grammar import Grammar
    >>> g = Grammar("g", "s", 1, (), ())
    >>> from rgdsl.derive.design import initial_graph
    >>> canonical_hash(initial_graph(g)) == canonical_hash(initial_graph(g))
    True
    """
    return hashlib.sha256(canonical_string(G).encode()).hexdigest()


def design_key(G: nx.MultiDiGraph) -> tuple[str, bool]:
    """``(canonical_hash(G), hash_is_exact(G))`` in one pass."""
    root = _multitree_root(G)
    text = _tree_string(G, root) if root is not None else _wl_string(G)
    return hashlib.sha256(text.encode()).hexdigest(), root is not None


def hash_is_exact(G: nx.MultiDiGraph) -> bool:
    """True when :func:`canonical_hash` of ``G`` is a canonical form (not just an invariant)."""
    return _multitree_root(G) is not None


def same_design(G1: nx.MultiDiGraph, G2: nx.MultiDiGraph) -> bool:
    """Exact test: ``G1`` and ``G2`` are isomorphic as labelled multigraphs (VF2)."""
    if len(G1) != len(G2) or G1.number_of_edges() != G2.number_of_edges():
        return False

    def nm(a: dict, b: dict) -> bool:
        return node_key(a["label"]) == node_key(b["label"])

    def em(a: dict, b: dict) -> bool:
        return sorted(edge_key(d["label"]) for d in a.values()) == sorted(
            edge_key(d["label"]) for d in b.values()
        )

    return nx.is_isomorphic(G1, G2, node_match=nm, edge_match=em)


class ExactKeyTable:
    """A dict keyed by design graphs, exact for every graph.

    Multi-tree designs are keyed by their canonical hash directly; any other graph is bucketed
    by its WL hash and compared with :func:`same_design` within the bucket.
    """

    def __init__(self) -> None:
        self._exact: dict[str, Any] = {}
        self._buckets: dict[str, list[tuple[nx.MultiDiGraph, Any]]] = {}

    def _find(self, G: nx.MultiDiGraph) -> tuple[str, bool, int]:
        h, exact = design_key(G)
        if exact:
            return h, True, -1
        for i, (H, _) in enumerate(self._buckets.get(h, ())):
            if same_design(G, H):
                return h, False, i
        return h, False, -1

    def __setitem__(self, G: nx.MultiDiGraph, value: Any) -> None:
        h, exact, i = self._find(G)
        if exact:
            self._exact[h] = value
        elif i >= 0:
            self._buckets[h][i] = (self._buckets[h][i][0], value)
        else:
            self._buckets.setdefault(h, []).append((G, value))

    def __getitem__(self, G: nx.MultiDiGraph) -> Any:
        h, exact, i = self._find(G)
        if exact:
            return self._exact[h]
        if i < 0:
            raise KeyError(h)
        return self._buckets[h][i][1]

    def get(self, G: nx.MultiDiGraph, default: Any = None) -> Any:
        try:
            return self[G]
        except KeyError:
            return default

    def __contains__(self, G: object) -> bool:
        try:
            self[G]  # type: ignore[index]
        except KeyError:
            return False
        return True

    def __len__(self) -> int:
        return len(self._exact) + sum(len(b) for b in self._buckets.values())

    def values(self) -> Iterator[Any]:
        yield from self._exact.values()
        for bucket in self._buckets.values():
            for _, v in bucket:
                yield v
