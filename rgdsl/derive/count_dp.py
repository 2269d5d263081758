"""Counting designs without enumerating them: generating polynomials over derivation trees.

Why this works
--------------
A design is derivable within N steps iff its *minimal* derivation is at most N steps long. In a
grammar whose rules are local (each rewrites one nonterminal node with the edges to its
neighbours, or relabels one nonterminal element) the nonterminal elements of a partial design
evolve independently, so a minimal derivation is a tree of rule applications and its length
is the sum of the subtrees' lengths. The designs one nonterminal can grow into, counted by
minimal cost, form a generating polynomial; a rule application multiplies the polynomials of
what it creates (convolution, truncated at N) and sums over the rules. Steps that are later
undone for free (refining a joint on an edge that a later rule deletes) never appear, which is
exactly what "minimal" asks for.

How the grammar is decomposed (all of it read off the compiled rules)
---------------------------------------------------------------------
- **Deferred symbols.** A nonterminal edge symbol whose every rule replaces the edge by one
  terminal edge between the same endpoints (``body_joint => fixed_body_joint``), and a node
  symbol whose every rule relabels the node in place to a terminal link
  (``limb_link => normal_limb_link``), is a free choice of ``c`` labels at one step each,
  whenever the element survives to the end. Nothing else may look at its label.
- **Holes.** Every other rule names exactly one nonterminal node ``X`` (its other pattern nodes
  are unrestricted neighbours of ``X``, kept unmodified; its pattern edges are unrestricted
  and touch ``X``). A *node-only* symbol's rules match ``X`` alone and keep it (``body``): its
  future ignores its edges. Any other symbol (``tail``, ``limb``, ``head``) is *edge-aware*:
  its future depends on the edges at ``X``, so its hole type is its label together with the
  labelled edges to its neighbours. Such a hole *owns* those edges (it may delete or move
  them); a pending edge no edge-aware hole owns survives and costs its refinement.
- **Local rewriting.** A hole type's outcomes are computed by really applying each rule
  (:func:`~rgdsl.derive.apply.apply_rule`) to a small graph: ``X`` and one placeholder per
  neighbour. This is exact because edge-aware holes are never adjacent to each other (checked
  for the start graph and every outcome), so nothing but ``X``'s own rules changes ``X``'s
  edges.

The result is a system ``F_t = sum_outcomes x * prod(children)`` solved by fixed-point iteration
on polynomials truncated at degree N (a rule costs one step, so N + 1 rounds suffice). With a
second variable counting finished links it also gives the counts by design size.

What is assumed and how it is guarded
-------------------------------------
The decomposition must be *unambiguous*: different derivation trees give non-isomorphic
designs. Interchangeable siblings (an outcome with a symmetry that swaps nonterminals, or
parallel pending edges with one label) would be counted as ordered and are refused; other
ambiguity is not decidable locally, so :func:`count_designs_dp` compares itself with the exact
state search (:func:`rgdsl.derive.count.count_designs`) for a few small budgets before
answering. A grammar outside the class raises :class:`NotDecomposableError`, saying which rule
breaks which condition; ``rgc count`` then falls back to the state search.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

import networkx as nx
from networkx.algorithms.isomorphism import MultiDiGraphMatcher

from rgdsl.derive.apply import apply_rule
from rgdsl.derive.design import assemble, initial_graph, ordered_edges
from rgdsl.derive.grammar import Grammar
from rgdsl.derive.hashing import canonical_string, edge_key, node_key
from rgdsl.derive.match import applicable_matches
from rgdsl.derive.rule import EdgeLabel, NodeLabel, Rule
from rgdsl.diag import ConfigError

__all__ = ["DPCountResult", "NotDecomposableError", "count_designs_dp", "decompose"]

#: Polynomial in steps (outer index, truncated) and finished links (inner dict).
Poly = list[dict[int, int]]

_CTX = "__context__"

#: Give up (the neighbourhoods of some nonterminal grow without bound) beyond this many types.
MAX_HOLE_TYPES = 5_000


class NotDecomposableError(ConfigError):
    """The grammar is outside the class the generating-polynomial count handles."""


@dataclass
class DPCountResult:
    """What :func:`count_designs_dp` found.

    ``by_steps[k]`` is how many distinct complete designs need exactly ``k`` steps at least;
    ``by_links[n]`` how many of those within the budget have ``n`` links. ``hole_types`` is
    the number of distinct local situations the DP solved; ``verified_up_to`` the largest
    budget for which it was cross-checked against the state search (-1: not checked).
    """

    max_steps: int
    by_steps: dict[int, int] = field(default_factory=dict)
    by_links: dict[int, int] = field(default_factory=dict)
    by_steps_links: dict[tuple[int, int], int] = field(default_factory=dict)
    hole_types: int = 0
    verified_up_to: int = -1

    @property
    def count(self) -> int:
        return sum(self.by_steps.values())

    def count_within(self, steps: int) -> int:
        """Designs whose minimal derivation has at most ``steps`` steps (``steps <= max``)."""
        return sum(n for k, n in self.by_steps.items() if k <= steps)


# --------------------------------------------------------------------------- polynomials


def _zero(n: int) -> Poly:
    return [{} for _ in range(n + 1)]


def _const(n: int, steps: int, links: int, c: int) -> Poly:
    p = _zero(n)
    if steps <= n and c:
        p[steps][links] = c
    return p


def _mul(a: Poly, b: Poly, n: int) -> Poly:
    out = _zero(n)
    for i, ai in enumerate(a):
        if not ai:
            continue
        for j in range(n + 1 - i):
            bj = b[j]
            if not bj:
                continue
            row = out[i + j]
            for la, ca in ai.items():
                for lb, cb in bj.items():
                    row[la + lb] = row.get(la + lb, 0) + ca * cb
    return out


def _add_into(acc: Poly, p: Poly) -> None:
    for row, prow in zip(acc, p, strict=True):
        for lk, c in prow.items():
            row[lk] = row.get(lk, 0) + c


# --------------------------------------------------------------------------- grammar analysis


def _edge_relabel(rule: Rule) -> str | None:
    """The edge symbol ``rule`` refines to a terminal joint, or None if it is not such a rule."""
    ref = rule.refinement
    if ref is None or not isinstance(ref[1], EdgeLabel) or not ref[1].is_terminal:
        return None
    return ref[0]


def _node_relabel(rule: Rule) -> str | None:
    """The node symbol ``rule`` turns into a terminal link in place, or None."""
    ref = rule.refinement
    if ref is None or not isinstance(ref[1], NodeLabel) or not ref[1].is_terminal:
        return None
    return ref[0]


@dataclass
class _Analysis:
    """The grammar split into deferred relabellings and hole rules (see the module doc)."""

    grammar: Grammar
    deferred_edges: dict[str, list[Rule]]
    deferred_nodes: dict[str, list[Rule]]
    hole_rules: dict[str, list[tuple[Rule, int]]]  # symbol -> (rule, index of X)
    node_only: set[str]
    recreated: set[str]


def _recreates(rule: Rule, x: int) -> bool:
    """True when ``rule`` replaces ``X`` by one new node that inherits every edge of ``X``.

    That is the older "delete and re-create" style of a relabelling (``body`` in headtail): X
    is deleted, every pattern edge is preserved onto the same neighbour and the one replacement
    node ``Y`` in the same direction, and whatever else the rule creates hangs off ``Y`` or
    other new nodes, never off a neighbour. Its outcome does not depend on the neighbours.
    """
    if x in rule.kept or not rule.lhs_edges:
        return False
    created = [i for i, r in enumerate(rule.rhs_nodes) if r.lhs_index is None]
    kept_rhs = {i for i, r in enumerate(rule.rhs_nodes) if r.lhs_index is not None}
    replacement: set[int] = set()
    by_name = {e.name: e for e in rule.rhs_edges if e.name is not None}
    for pe in rule.lhs_edges:
        re_ = by_name.get(pe.name) if pe.name is not None else None
        if re_ is None or re_.label is not None:
            return False
        if pe.source == x:
            ctx, end, ok = pe.target, re_.source, re_.target in kept_rhs
            ok = ok and rule.rhs_nodes[re_.target].lhs_index == ctx
        else:
            ctx, end, ok = pe.source, re_.target, re_.source in kept_rhs
            ok = ok and rule.rhs_nodes[re_.source].lhs_index == ctx
        if not ok or end not in created:
            return False
        replacement.add(end)
    if len(replacement) != 1:
        return False
    for re_ in rule.rhs_edges:
        if re_.label is not None and (re_.source in kept_rhs or re_.target in kept_rhs):
            return False
    return True


def _refuse(grammar: Grammar, rule: Rule | None, why: str) -> NotDecomposableError:
    where = f"rule {rule.name!r} of " if rule is not None else ""
    return NotDecomposableError(
        f"{where}grammar {grammar.name!r} {why}, so its designs cannot be counted by "
        "generating polynomials; use the state search (rgc count --method states)"
    )


def _analyse(grammar: Grammar) -> _Analysis:
    nonterminal = {s.name for s in grammar.symbols if not s.terminal}
    by_edge: dict[str, list[Rule]] = {}
    by_node: dict[str, list[Rule]] = {}
    for rule in grammar.rules:
        for pe in rule.lhs_edges:
            if pe.symbol is not None:
                by_edge.setdefault(pe.symbol, []).append(rule)
        for p in rule.lhs_nodes:
            if p.symbol is not None:
                by_node.setdefault(p.symbol, []).append(rule)
    deferred_edges = {
        s: rules for s, rules in by_edge.items() if all(_edge_relabel(r) == s for r in rules)
    }
    deferred_nodes = {
        s: rules for s, rules in by_node.items() if all(_node_relabel(r) == s for r in rules)
    }
    hole_rules: dict[str, list[tuple[Rule, int]]] = {}
    for rule in grammar.rules:
        if _edge_relabel(rule) in deferred_edges or _node_relabel(rule) in deferred_nodes:
            continue
        if any(pe.symbol is not None for pe in rule.lhs_edges):
            raise _refuse(grammar, rule, "requires an edge label outside a plain relabelling")
        required = [i for i, p in enumerate(rule.lhs_nodes) if p.symbol is not None]
        if len(required) != 1:
            raise _refuse(grammar, rule, "does not name exactly one nonterminal node")
        x = required[0]
        symbol = rule.lhs_nodes[x].symbol
        assert symbol is not None
        if symbol not in nonterminal:
            raise _refuse(grammar, rule, f"rewrites the terminal symbol {symbol!r}")
        for pe in rule.lhs_edges:
            if x not in (pe.source, pe.target) or pe.source == pe.target:
                raise _refuse(grammar, rule, "matches an edge that does not join X to a neighbour")
        touched = {pe.source for pe in rule.lhs_edges} | {pe.target for pe in rule.lhs_edges}
        for i in range(len(rule.lhs_nodes)):
            if i != x and i not in touched:
                raise _refuse(grammar, rule, "has a pattern node not adjacent to its nonterminal")
            if i != x and i not in rule.kept:
                raise _refuse(grammar, rule, "deletes a neighbour of its nonterminal")
        for r in rule.rhs_nodes:
            if r.lhs_index is not None and r.lhs_index != x and (r.label or r.overrides):
                raise _refuse(grammar, rule, "modifies a neighbour of its nonterminal")
        hole_rules.setdefault(symbol, []).append((rule, x))
    node_only = {
        s
        for s, rules in hole_rules.items()
        if all(not r.lhs_edges and len(r.lhs_nodes) == 1 and x in r.kept for r, x in rules)
    }
    recreated = {
        s
        for s, rules in hole_rules.items()
        if s not in node_only and all(_recreates(r, x) for r, x in rules)
    }
    return _Analysis(grammar, deferred_edges, deferred_nodes, hole_rules, node_only, recreated)


# --------------------------------------------------------------------------- local graphs


def _is_context(label: NodeLabel) -> bool:
    return label.symbol.startswith(_CTX)


class _Solver:
    """Discovers hole types by local rewriting and solves their polynomial system."""

    def __init__(self, analysis: _Analysis, max_steps: int) -> None:
        self.a = analysis
        self.n = max_steps
        self.types: dict[tuple, nx.MultiDiGraph | NodeLabel] = {}
        # type -> list of outcomes; an outcome is a list of factor references
        self.outcomes: dict[tuple, list[list[tuple]]] = {}
        self._edge_choices: dict[str, int] = {}
        self._node_choices: dict[str, int] = {}
        self._pending: list[tuple] = []
        self.root: list[tuple] = []

    # -- choices of deferred symbols
    def edge_choices(self, label: EdgeLabel) -> int:
        s = label.symbol
        assert s is not None
        if s not in self._edge_choices:
            labels = [r.rhs_edges[0].label for r in self.a.deferred_edges[s]]
            self._edge_choices[s] = len({edge_key(lab) for lab in labels if lab is not None})
        return self._edge_choices[s]

    def node_choices(self, label: NodeLabel) -> int:
        key = node_key(label)
        if key not in self._node_choices:
            out = set()
            for rule in self.a.deferred_nodes[label.symbol]:
                G = assemble([{"label": label, "name": "x"}], [])
                (m,) = applicable_matches(rule, G)
                out.add(node_key(apply_rule(G, rule, m, check=False).nodes[0]["label"]))
            self._node_choices[key] = len(out)
        return self._node_choices[key]

    # -- classification
    def _edge_aware(self, label: NodeLabel) -> bool:
        return (
            not label.is_terminal
            and not _is_context(label)
            and label.symbol in self.a.hole_rules
            and label.symbol not in self.a.node_only
            and label.symbol not in self.a.recreated
        )

    def decompose(self, G: nx.MultiDiGraph, where: str, *, inherited: bool = False) -> list[tuple]:
        """Factors of a graph whose context nodes are fixed: one per hole, pending element.

        ``inherited``: the edges at context nodes were accounted for where the rewritten node
        was created (a re-creating relabelling moves them unchanged), so they are skipped.
        """
        grammar = self.a.grammar
        factors: list[tuple] = []
        labels = {v: d["label"] for v, d in G.nodes(data=True)}
        aware = {v for v, lab in labels.items() if self._edge_aware(lab)}
        for u, v, _, lab in ordered_edges(G):
            if u in aware and v in aware:
                raise _refuse(
                    grammar, None, f"puts two edge-aware nonterminals side by side ({where})"
                )
            if inherited and (u in aware or v in aware):
                if _is_context(labels[u]) or _is_context(labels[v]):
                    raise _refuse(
                        grammar, None, f"re-creates a node as an edge-aware one ({where})"
                    )
            if u in aware or v in aware:
                continue  # owned: accounted for in the hole's type
            if inherited and (_is_context(labels[u]) or _is_context(labels[v])):
                continue
            if lab.is_terminal:
                continue
            if lab.symbol in self.a.deferred_edges:
                factors.append(("edge", self.edge_choices(lab)))
            else:
                factors.append(("never",))  # a nonterminal edge nothing can ever rewrite
        for v, lab in labels.items():
            if _is_context(lab):
                continue
            if lab.is_terminal:
                factors.append(("link",))
            elif lab.symbol in self.a.deferred_nodes:
                factors.append(("pending", self.node_choices(lab)))
            elif lab.symbol not in self.a.hole_rules:
                factors.append(("never",))
            elif lab.symbol in self.a.node_only:
                factors.append(("hole", self._register(("node", node_key(lab)), lab)))
            elif lab.symbol in self.a.recreated:
                key = ("recreated", *self._local_key(G, v)[1:])
                factors.append(("hole", self._register(key, self._local(G, v))))
            else:
                factors.append(("hole", self._register(self._local_key(G, v), self._local(G, v))))
        self._check_symmetry(G, where)
        return factors

    def _check_symmetry(self, G: nx.MultiDiGraph, where: str) -> None:
        """Refuse interchangeable nonterminals: the product would count their orders twice."""
        seen: set[tuple] = set()
        for u, v, _, lab in ordered_edges(G):
            if not lab.is_terminal:
                key = (u, v, edge_key(lab))
                if key in seen:
                    raise _refuse(
                        self.a.grammar, None, f"creates parallel interchangeable edges ({where})"
                    )
                seen.add(key)

        def nm(a: dict, b: dict) -> bool:
            la, lb = a["label"], b["label"]
            return node_key(la) == node_key(lb) and (not _is_context(la) or la is lb)

        def em(a: dict, b: dict) -> bool:
            return sorted(edge_key(d["label"]) for d in a.values()) == sorted(
                edge_key(d["label"]) for d in b.values()
            )

        # nodes a symmetry must fix: nonterminals and the ends of nonterminal edges
        fixed = {v for v, d in G.nodes(data=True) if not d["label"].is_terminal}
        fixed |= {w for u, v, _, lab in ordered_edges(G) if not lab.is_terminal for w in (u, v)}
        matcher = MultiDiGraphMatcher(G, G, node_match=nm, edge_match=em)
        for iso in matcher.isomorphisms_iter():
            if any(iso[v] != v for v in fixed):
                raise _refuse(
                    self.a.grammar, None, f"creates interchangeable sibling subtrees ({where})"
                )

    def _local(self, G: nx.MultiDiGraph, v: int) -> nx.MultiDiGraph:
        """``v`` and one placeholder per neighbour, with ``v``'s edges (the hole's type)."""
        nbrs = sorted(set(G._succ[v]) | set(G._pred[v]))
        index = {v: 0, **{w: i + 1 for i, w in enumerate(nbrs)}}
        nodes = [{"label": G.nodes[v]["label"], "name": "x"}] + [
            {"label": NodeLabel(f"{_CTX}{i}"), "name": f"n{i}"} for i in range(len(nbrs))
        ]
        edges = [(index[a], index[b], lab) for a, b, _, lab in ordered_edges(G) if v in (a, b)]
        return assemble(nodes, edges)

    def _local_key(self, G: nx.MultiDiGraph, v: int) -> tuple:
        groups = []
        for w in set(G._succ[v]) | set(G._pred[v]):
            out = sorted(edge_key(d["label"]) for d in G._succ[v].get(w, {}).values())
            inn = sorted(edge_key(d["label"]) for d in G._pred[v].get(w, {}).values())
            groups.append((tuple(out), tuple(inn)))
        return ("aware", node_key(G.nodes[v]["label"]), tuple(sorted(groups)))

    def _register(self, key: tuple, local: nx.MultiDiGraph | NodeLabel) -> tuple:
        if key not in self.types:
            if len(self.types) >= MAX_HOLE_TYPES:
                raise _refuse(
                    self.a.grammar, None, f"has more than {MAX_HOLE_TYPES} local situations"
                )
            self.types[key] = local
            self.outcomes[key] = []
            self._pending.append(key)
        return key

    def _expand(self, key: tuple) -> None:
        local = self.types[key]
        if isinstance(local, NodeLabel):
            G = assemble([{"label": local, "name": "x"}], [])
        else:
            G = local
        symbol = G.nodes[0]["label"].symbol
        recreated = key[0] == "recreated"
        seen: set[str] = set()
        for rule, x in self.a.hole_rules[symbol]:
            matches = [m for m in applicable_matches(rule, G) if m.nodes[x] == 0]
            if recreated and not matches:
                # rewriting it right where it is created must be possible (see the module doc)
                raise _refuse(
                    self.a.grammar, rule, f"cannot rewrite a {symbol!r} where it is created"
                )
            for m in matches:
                H = apply_rule(G, rule, m, check=False)
                form = canonical_string(H)
                if form in seen:
                    continue  # the same local outcome twice: the same designs
                seen.add(form)
                if key[0] == "node":
                    # the local graph lacks X's edges: X may only stay edge-blind
                    lab = H.nodes[0]["label"]
                    if not lab.is_terminal and not (
                        lab.symbol in self.a.node_only or lab.symbol in self.a.deferred_nodes
                    ):
                        raise _refuse(
                            self.a.grammar,
                            rule,
                            f"turns {symbol!r} in place into {lab.symbol!r}, whose rules "
                            "depend on its edges",
                        )
                self.outcomes[key].append(
                    self.decompose(H, f"after {rule.name!r}", inherited=recreated)
                )

    def polynomial(self, root: list[tuple]) -> Poly:
        n = self.n
        F: dict[tuple, Poly] = {k: _zero(n) for k in self.types}
        for _ in range(n + 1):
            new = {}
            for k, outs in self.outcomes.items():
                acc = _zero(n)
                for factors in outs:
                    _add_into(acc, self._product(factors, F, shift=1))
                new[k] = acc
            if new == F:
                break
            F = new
        return self._product(root, F, shift=0)

    def _product(self, factors: Iterable[tuple], F: dict[tuple, Poly], shift: int) -> Poly:
        n = self.n
        p = _const(n, shift, 0, 1)
        for f in factors:
            kind = f[0]
            if kind == "never":
                return _zero(n)
            if kind == "link":
                q = _const(n, 0, 1, 1)
            elif kind == "edge":
                q = _const(n, 1, 0, f[1])
            elif kind == "pending":
                q = _const(n, 1, 1, f[1])
            else:
                q = F[f[1]]
            p = _mul(p, q, n)
        return p


def decompose(grammar: Grammar, max_steps: int = 0) -> _Solver:
    """Check the grammar's conditions and discover its hole types (raises if outside them)."""
    solver = _Solver(_analyse(grammar), max_steps)
    root = solver.decompose(initial_graph(grammar), "in the start graph")
    while solver._pending:
        solver._expand(solver._pending.pop())
    solver.root = root
    return solver


def count_designs_dp(grammar: Grammar, max_steps: int, *, verify_steps: int = 7) -> DPCountResult:
    """Exact counts of distinct complete designs by minimal derivation length, up to ``max_steps``.

    ``verify_steps`` cross-checks the polynomial against the exact state search for every
    budget up to ``min(verify_steps, max_steps)`` (0 or less: no check) and raises
    :class:`NotDecomposableError` on any difference, so an ambiguity the local checks cannot
    see never goes unnoticed on small designs.
    """
    if max_steps < 0:
        raise ConfigError(f"max_steps must be >= 0, not {max_steps}")
    solver = decompose(grammar, max_steps)
    poly = solver.polynomial(solver.root)
    result = DPCountResult(max_steps, hole_types=len(solver.types))
    for k, row in enumerate(poly):
        for links, c in row.items():
            if c:
                result.by_steps[k] = result.by_steps.get(k, 0) + c
                result.by_links[links] = result.by_links.get(links, 0) + c
                result.by_steps_links[(k, links)] = c
    result.by_links = dict(sorted(result.by_links.items()))
    if verify_steps > 0:
        from rgdsl.derive.count import count_designs

        upto = min(verify_steps, max_steps)
        ref = count_designs(grammar, upto).by_steps
        mine = {k: c for k, c in result.by_steps.items() if k <= upto}
        if ref != mine:
            raise NotDecomposableError(
                f"grammar {grammar.name!r}: the generating polynomials give {mine} designs by "
                f"minimal steps up to {upto} but the exact state search gives {ref}; its "
                "derivation trees are ambiguous, use rgc count --method states"
            )
        result.verified_up_to = upto
    return result
