"""The DOT rule builder, kept apart so the mapping onto :class:`Rule` is read in one place.

It is where the importer follows the original's rule construction (docs/compatibility.md §1.3).
"""

from __future__ import annotations

import math
from typing import Any

from rgdsl.derive.attrs import JointAttrs, LinkAttrs
from rgdsl.derive.rule import (
    EdgeLabel,
    NodeLabel,
    PatternEdge,
    PatternNode,
    RhsEdge,
    RhsNode,
    Rule,
)
from rgdsl.diag import Diagnostic, Severity, Span
from rgdsl.lang.dot.lex import diag, quoted
from rgdsl.lang.dot.parse import Attr, Digraph, Edge, Node

__all__ = ["JOINT_SYMBOL", "LINK_SYMBOL", "Builder"]

LINK_SYMBOL = "link"
JOINT_SYMBOL = "joint"


def _get(attrs: dict[str, Attr], key: str, default: Any = None) -> Any:
    attr = attrs.get(key)
    return default if attr is None else attr.value


def _link_attrs(attrs: dict[str, Attr]) -> LinkAttrs:
    d = LinkAttrs()
    return LinkAttrs(
        shape=_get(attrs, "shape"),
        length=_get(attrs, "length", d.length),
        radius=_get(attrs, "radius", d.radius),
        density=_get(attrs, "density", d.density),
        friction=_get(attrs, "friction", d.friction),
        color=_get(attrs, "color", d.color),
        base=_get(attrs, "base", d.base),
    )


def _joint_attrs(attrs: dict[str, Attr]) -> JointAttrs:
    d = JointAttrs()
    axis, angle = d.rotation_axis, d.rotation_angle
    axis_angle = _get(attrs, "axis_angle")
    if axis_angle is not None and axis_angle[3] != 0.0:
        axis, angle = tuple(axis_angle[:3]), math.radians(axis_angle[3])
    limits = _get(attrs, "limits")
    if limits is not None:
        limits = (
            None if limits == (0.0, 0.0) else (math.radians(limits[0]), math.radians(limits[1]))
        )
    return JointAttrs(
        type=_get(attrs, "type"),
        offset=_get(attrs, "offset", d.offset),
        rotation_axis=axis,
        rotation_angle=angle,
        axis=_get(attrs, "joint_axis", d.axis),
        kp=_get(attrs, "kp", d.kp),
        kd=_get(attrs, "kd", d.kd),
        torque=_get(attrs, "torque", d.torque),
        control=_get(attrs, "control_mode", d.control),
        limits=limits,
        color=_get(attrs, "color", d.color),
    )


class Builder:
    """Turns parsed digraphs into rules and collects the labels that become symbols."""

    def __init__(self, diags: list[Diagnostic]) -> None:
        self.diags = diags
        # label -> where it is first written (the symbol's span)
        self.node_symbols: dict[str, Span] = {}
        self.edge_symbols: dict[str, Span] = {}

    def error(self, code: str, message: str, span: Span | None, help: str | None = None) -> None:
        self.diags.append(diag(code, message, span, help))

    def warn(self, code: str, message: str, span: Span | None, help: str | None = None) -> None:
        self.diags.append(diag(code, message, span, help, severity=Severity.WARNING))

    def node_label(self, node: Node, rule: str) -> NodeLabel | None:
        attrs = node.attrs
        label = _get(attrs, "label", "")
        if "shape" in attrs:
            if label:
                self.warn(
                    "RG163",
                    f"rule {quoted(rule)}: label {quoted(label)} of node {quoted(node.name)} "
                    "is dropped: a node "
                    f"with a shape is a terminal {quoted(LINK_SYMBOL)}",
                    attrs["label"].span,
                )
            return NodeLabel(LINK_SYMBOL, _link_attrs(attrs))
        if not label:
            return None
        return NodeLabel(label)

    def edge_label(self, edge: Edge, rule: str) -> EdgeLabel:
        attrs = edge.attrs
        label = _get(attrs, "label", "") or None
        mirror = bool(_get(attrs, "mirror", False))
        if "scale" in attrs and attrs["scale"].value != 1.0:
            self.warn(
                "RG163",
                f"rule {quoted(rule)}: edge attribute 'scale' is ignored (the original never "
                "applies it)",
                attrs["scale"].span,
            )
        if _get(attrs, "type", "none") != "none":
            if label:
                self.warn(
                    "RG163",
                    f"rule {quoted(rule)}: label {quoted(label)} of edge {quoted(edge.tail)} -> "
                    f"{quoted(edge.head)} is "
                    f"dropped: an edge with a type is a terminal {quoted(JOINT_SYMBOL)}",
                    attrs["label"].span,
                )
            return EdgeLabel(JOINT_SYMBOL, _joint_attrs(attrs), mirror=mirror)
        return EdgeLabel(label, mirror=mirror)

    def collect_symbols(self, g: Digraph) -> None:
        """Record the labels ``g`` uses; a terminal's own label is dropped, so it is no symbol."""
        for node in g.nodes.values():
            keys = ("require_label",) if "shape" in node.attrs else ("require_label", "label")
            for key in keys:
                value = _get(node.attrs, key, "")
                if value:
                    self.node_symbols.setdefault(value, node.attrs[key].span)
        for edge in g.edges:
            terminal = _get(edge.attrs, "type", "none") != "none"
            for key in ("require_label",) if terminal else ("require_label", "label"):
                value = _get(edge.attrs, key, "")
                if value:
                    self.edge_symbols.setdefault(value, edge.attrs[key].span)

    def build_rule(self, g: Digraph) -> Rule | None:
        """The rule of digraph ``g``, or ``None`` (with its errors reported).

        Steps: check the digraph's shape (a name, ``L`` and ``R``, every node and edge on one
        side, ids unique per side), then build the pattern, the kept and the created nodes,
        warn of unpaired edge ids, and build the right-hand edges, in the original's orders.
        """
        name = g.name
        if name is None:
            self.error(
                "RG154",
                "digraph has no name; a rule needs one",
                g.span,
                "write `digraph RULE_NAME { ... }`",
            )
            return None
        if not self._has_both_sides(g, name):
            return None
        l_edges = [e for e in g.edges if "L" in e.subgraphs and "R" not in e.subgraphs]
        r_edges = [e for e in g.edges if "R" in e.subgraphs and "L" not in e.subgraphs]
        placed = self._everything_on_one_side(g, name)
        if not (self._ids_unique(name, l_edges, r_edges) and placed):
            return None

        nodes = list(g.nodes.values())
        lhs = [n for n in nodes if "L" in n.subgraphs]
        if not lhs:
            self.error(
                "RG167",
                f"rule {quoted(name)}: subgraph L is empty, so the rule has nothing to match",
                g.subgraphs["L"],
                'put at least one node in L, e.g. `body [require_label="body"]`',
            )
            return None
        lhs_index = {n.name: i for i, n in enumerate(lhs)}
        kept = [n for n in lhs if "R" in n.subgraphs]
        created = [n for n in nodes if "R" in n.subgraphs and "L" not in n.subgraphs]
        rhs_index = {n.name: i for i, n in enumerate(kept + created)}

        lhs_nodes, lhs_edges = self._pattern(lhs, l_edges, lhs_index)
        kept_nodes = [self._kept_node(n, name, lhs_index[n.name]) for n in kept]
        created_nodes = [self._created_node(n, name) for n in created]
        l_ids = {_get(e.attrs, "id", "") for e in l_edges} - {""}
        r_ids = {_get(e.attrs, "id", "") for e in r_edges} - {""}
        self._warn_unpaired_ids(name, l_edges, r_edges, l_ids, r_ids)
        rhs_edges = [self._rhs_edge(e, name, l_ids, rhs_index) for e in r_edges]
        rhs_nodes = kept_nodes + created_nodes
        if any(n is None for n in rhs_nodes):
            return None
        return Rule(
            name,
            lhs_nodes,
            lhs_edges,
            tuple(n for n in rhs_nodes if n is not None),
            tuple(rhs_edges),
            span=g.span,
        )

    def _has_both_sides(self, g: Digraph, name: str) -> bool:
        """RG155: a rule needs its pattern ``L`` and its replacement ``R``."""
        ok = True
        for sub in ("L", "R"):
            if sub not in g.subgraphs:
                self.error(
                    "RG155",
                    f"rule {quoted(name)} has no subgraph {quoted(sub)}",
                    g.span,
                    f"add `subgraph {sub} {{ ... }}` (the "
                    f"{'pattern' if sub == 'L' else 'replacement'})",
                )
                ok = False
        return ok

    def _everything_on_one_side(self, g: Digraph, name: str) -> bool:
        """RG156/RG157: every node in L or R, every edge in exactly one of them."""
        ok = True
        for node in g.nodes.values():
            if not ({"L", "R"} & node.subgraphs):
                self.error(
                    "RG156",
                    f"rule {quoted(name)}: node {quoted(node.name)} is in neither L nor R",
                    node.span,
                    "declare it inside `subgraph L` or `subgraph R`",
                )
                ok = False
        for edge in g.edges:
            if {"L", "R"} <= edge.subgraphs:
                self.error(
                    "RG157",
                    f"rule {quoted(name)}: edge {quoted(edge.tail)} -> {quoted(edge.head)} is in "
                    "both L and R",
                    edge.span,
                    "write it once in L and once in R, paired with the same id",
                )
                ok = False
            elif not ({"L", "R"} & edge.subgraphs):
                self.error(
                    "RG156",
                    f"rule {quoted(name)}: edge {quoted(edge.tail)} -> {quoted(edge.head)} is in "
                    "neither L nor R "
                    "(the original would silently drop it)",
                    edge.span,
                    "move it inside `subgraph L` or `subgraph R`",
                )
                ok = False
        return ok

    def _ids_unique(self, name: str, l_edges: list[Edge], r_edges: list[Edge]) -> bool:
        """RG158: an edge id names one edge per side."""
        ok = True
        for side, edges in (("L", l_edges), ("R", r_edges)):
            seen: dict[str, Edge] = {}
            for e in edges:
                eid = _get(e.attrs, "id", "")
                if not eid:
                    continue
                if eid in seen:
                    first = seen[eid].span
                    self.error(
                        "RG158",
                        f"rule {quoted(name)}: edge id {quoted(eid)} is used twice in {side} "
                        f"(first at {first})",
                        e.attrs["id"].span,
                        "ids pair one L edge with one R edge; give each its own id",
                    )
                    ok = False
                seen[eid] = e
        return ok

    @staticmethod
    def _pattern(
        lhs: list[Node], l_edges: list[Edge], lhs_index: dict[str, int]
    ) -> tuple[tuple[PatternNode, ...], tuple[PatternEdge, ...]]:
        """The left-hand side: L's nodes in node order, its edges in statement order."""
        nodes = tuple(
            PatternNode(n.name, _get(n.attrs, "require_label", "") or None, span=n.span)
            for n in lhs
        )
        edges = tuple(
            PatternEdge(
                lhs_index[e.tail],
                lhs_index[e.head],
                _get(e.attrs, "require_label", "") or None,
                _get(e.attrs, "id", "") or None,
                span=e.span,
            )
            for e in l_edges
        )
        return nodes, edges

    def _kept_node(self, n: Node, name: str, index: int) -> RhsNode | None:
        """A node in L and R: retyped to its full label when it has a require_label or a
        shape (RG161 when that leaves no label), else left alone (RG162 if it gets
        attributes anyway); ``None`` on error."""
        label: NodeLabel | None = None
        ok = True
        has_require = bool(_get(n.attrs, "require_label", ""))
        if has_require or "shape" in n.attrs:
            label = self.node_label(n, name)
            if label is None:
                self.error(
                    "RG161",
                    f"rule {quoted(name)}: kept node {quoted(n.name)} requires a label "
                    "but gets no new label or shape; the original would erase its "
                    "label, which rgdsl cannot express",
                    n.span,
                    'add label="..." (the same label to keep it) or a shape',
                )
                ok = False
        if not has_require:
            changed = [k for k in n.attrs if k not in ("require_label",)]
            if changed:
                self.warn(
                    "RG162",
                    f"rule {quoted(name)}: kept node {quoted(n.name)} gets attributes "
                    f"({', '.join(changed)}) without a require_label; the original "
                    "merges only non-default attributes into whatever host node "
                    "matched, so the imported rule may differ on non-default hosts",
                    n.attrs[changed[0]].span,
                    "add require_label to the node in L",
                )
                if label is None:
                    label = self.node_label(n, name)
        return RhsNode(n.name, index, label, span=n.span) if ok else None

    def _created_node(self, n: Node, name: str) -> RhsNode | None:
        """A node only in R: it needs a label or a shape (RG161); ``None`` on error."""
        label = self.node_label(n, name)
        if label is None:
            self.error(
                "RG161",
                f"rule {quoted(name)}: created node {quoted(n.name)} has no label and no shape",
                n.span,
                'give it label="SYMBOL" or a shape',
            )
            return None
        return RhsNode(n.name, None, label, span=n.span)

    def _warn_unpaired_ids(
        self,
        name: str,
        l_edges: list[Edge],
        r_edges: list[Edge],
        l_ids: set[str],
        r_ids: set[str],
    ) -> None:
        """RG166: an id on one side only pairs with nothing."""
        for side, edges, other in (("L", l_edges, r_ids), ("R", r_edges, l_ids)):
            for e in edges:
                eid = _get(e.attrs, "id", "")
                if eid and eid not in other:
                    effect = "deleted" if side == "L" else "created (the id is dropped)"
                    self.warn(
                        "RG166",
                        f"rule {quoted(name)}: edge id {quoted(eid)} in {side} has no partner in "
                        f"{'R' if side == 'L' else 'L'}, so the edge is {effect}",
                        e.attrs["id"].span,
                        "give the L edge and the R edge the same id to preserve the host edges",
                    )

    def _rhs_edge(self, e: Edge, name: str, l_ids: set[str], rhs_index: dict[str, int]) -> RhsEdge:
        """An R edge: preserving its L partner's host edges (RG163 if it carries attributes),
        or created with its own label."""
        eid = _get(e.attrs, "id", "") or None
        if eid is not None and eid in l_ids:
            extra = [k for k in e.attrs if k != "id"]
            if extra:
                self.warn(
                    "RG163",
                    f"rule {quoted(name)}: attributes ({', '.join(extra)}) of "
                    f"preserved edge {quoted(eid)} are ignored: the matched host edges keep "
                    "their own",
                    e.attrs[extra[0]].span,
                )
            edge_label: EdgeLabel | None = None
        else:
            edge_label = self.edge_label(e, name)
            eid = None  # an unpaired R id names nothing (RG166 above): a plain created edge
        return RhsEdge(rhs_index[e.tail], rhs_index[e.head], edge_label, eid, span=e.span)
