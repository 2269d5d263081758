"""Compiled production rules: a left-hand pattern and a right-hand graph.

Terms
-----
symbol
    A declared name of the graph alphabet. Nonterminal node symbols (``body``, ``limb``) and
    nonterminal edge symbols (``body_joint``) must be rewritten before a design is complete.
    Terminal node symbols label links and terminal edge symbols label joints; a terminal node
    or edge also carries its physical attributes (:class:`~rgdsl.derive.attrs.LinkAttrs`,
    :class:`~rgdsl.derive.attrs.JointAttrs`).
component type
    A named, reusable preset of terminal attributes (``link body_segment {...}`` in ``.rg``).
    Types are source-level sugar, like MJCF default classes: they compile into the labels
    below and do not take part in equality or hashing (``type_name`` is kept for display).
label
    What one node (:class:`NodeLabel`) or edge (:class:`EdgeLabel`) of a design graph carries.
    An edge label with ``symbol=None`` is an anonymous nonterminal connector (the original's
    unlabelled, untyped edges such as ``limb_link -> limb``).

Rule semantics (docs/compatibility.md §1.3–§1.6)
---------------------------------------------
- LHS nodes not named in the RHS are *deleted*; nodes named on both sides are *kept* (in LHS
  order) and possibly retyped or modified; RHS-only nodes are *created* (in RHS order).
- LHS edges are deleted unless an RHS edge has the same ``name`` (the original's ``id``): then
  every host edge the LHS edge matched is kept with its attributes and re-attached to the RHS
  edge's endpoints. RHS-only edges are created in RHS order.
- A pattern node with ``symbol=None`` matches any host node; a pattern edge with
  ``symbol=None`` matches any host edge between the matched endpoints, and a pattern edge
  captures *all* parallel host edges that satisfy it.
- Mirrored limb pairs are two parallel created edges, the second with ``mirror=True``.

Everything here is frozen and hashable; spans and local names are excluded from equality so a
grammar compiled from ``.rg`` equals the same grammar imported from DOT.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, TypeVar

from rgdsl.derive.attrs import JointAttrs, LinkAttrs
from rgdsl.diag import Span

__all__ = [
    "EdgeLabel",
    "NodeLabel",
    "PatternEdge",
    "PatternNode",
    "RhsEdge",
    "RhsNode",
    "Rule",
]


@dataclass(frozen=True)
class NodeLabel:
    """A design-graph node: a symbol and, for terminal links, the link's attributes."""

    symbol: str
    link: LinkAttrs | None = None
    type_name: str | None = field(default=None, compare=False)

    @property
    def is_terminal(self) -> bool:
        return self.link is not None


@dataclass(frozen=True)
class EdgeLabel:
    """A design-graph edge: a symbol (or ``None``), joint attributes if terminal, a mirror flag."""

    symbol: str | None
    joint: JointAttrs | None = None
    mirror: bool = False
    type_name: str | None = field(default=None, compare=False)

    @property
    def is_terminal(self) -> bool:
        return self.joint is not None


@dataclass(frozen=True)
class PatternNode:
    """A left-hand-side node; ``symbol=None`` matches any host node."""

    name: str = field(compare=False)
    symbol: str | None
    span: Span | None = field(default=None, compare=False)


@dataclass(frozen=True)
class PatternEdge:
    """A left-hand-side edge between two pattern nodes, given by their LHS indices.

    ``name`` pairs it with an RHS edge of the same name (edge preservation); ``None`` means
    the matched host edges are deleted.
    """

    source: int
    target: int
    symbol: str | None
    name: str | None = None
    span: Span | None = field(default=None, compare=False)


@dataclass(frozen=True)
class RhsNode:
    """A right-hand-side node.

    ``lhs_index`` is the kept LHS node it stands for, or ``None`` for a created node.
    ``label`` is the node's new label (required when created; for a kept node ``None`` leaves
    the host node's label unchanged). ``overrides`` then sets individual link attributes, as
    ``(field, value)`` pairs in SI units, on top of the new or existing label.
    """

    name: str = field(compare=False)
    lhs_index: int | None
    label: NodeLabel | None = None
    overrides: tuple[tuple[str, Any], ...] = ()
    span: Span | None = field(default=None, compare=False)

    @property
    def is_kept(self) -> bool:
        return self.lhs_index is not None


@dataclass(frozen=True)
class RhsEdge:
    """A right-hand-side edge between two RHS nodes, given by their RHS indices.

    With a ``name`` equal to an LHS edge's it is a *preserved* edge: ``label`` is ``None`` and
    the host edges keep their own attributes. Otherwise it is created with ``label``.
    """

    source: int
    target: int
    label: EdgeLabel | None
    name: str | None = None
    span: Span | None = field(default=None, compare=False)

    @property
    def is_preserved(self) -> bool:
        return self.label is None


_T = TypeVar("_T")
#: Where :meth:`Rule.derived` keeps its values on a rule (not a dataclass field).
_DERIVED = "_derived"


@dataclass(frozen=True)
class Rule:
    """One production: rewrite a match of ``lhs_nodes``/``lhs_edges`` into the RHS graph.

    Canonical order (the ``.rg`` compiler and the DOT importer both produce it, so equal
    grammars compare ``==``): ``lhs_nodes`` in order of first appearance in the pattern;
    ``rhs_nodes`` lists the kept nodes first, in LHS order, then the created nodes in order of
    first appearance in the RHS; edge indices refer to these orders, and a mirrored pair is
    two consecutive ``rhs_edges``, the second with ``mirror=True``.
    """

    name: str
    lhs_nodes: tuple[PatternNode, ...]
    lhs_edges: tuple[PatternEdge, ...]
    rhs_nodes: tuple[RhsNode, ...]
    rhs_edges: tuple[RhsEdge, ...]
    span: Span | None = field(default=None, compare=False)

    def derived(self, build: Callable[[Rule], _T]) -> _T:
        """``build(self)``, computed once per rule object and kept on it (the matcher's and
        the rewriter's per-rule plans).

        The value lives and dies with the rule, so a rule built, used and dropped (a grammar
        compiled in a loop, a language-server edit) leaves nothing behind, and a new rule can
        never be handed an old rule's plan, as a table keyed by ``id(rule)`` could once the
        id is reused. It is no field: equality, hashing and pickles ignore it.
        """
        cache: dict[Callable[[Rule], Any], Any] | None = self.__dict__.get(_DERIVED)
        if cache is None:
            cache = {}
            object.__setattr__(self, _DERIVED, cache)
        try:
            return cache[build]
        except KeyError:
            value = cache[build] = build(self)
            return value

    def __getstate__(self) -> dict[str, Any]:
        return {k: v for k, v in self.__dict__.items() if k != _DERIVED}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)

    @property
    def kind(self) -> str:
        """``"edge"`` when the rule rewrites one nonterminal edge, else ``"node"``."""
        if self.lhs_edges and all(n.symbol is None for n in self.lhs_nodes):
            if any(e.symbol is not None for e in self.lhs_edges):
                return "edge"
        return "node"

    @property
    def kept(self) -> tuple[int, ...]:
        """LHS indices of kept nodes, in LHS order (the original's "common" order)."""
        kept = {n.lhs_index for n in self.rhs_nodes if n.lhs_index is not None}
        return tuple(i for i in range(len(self.lhs_nodes)) if i in kept)

    @property
    def deleted(self) -> tuple[int, ...]:
        """LHS indices of nodes the rule deletes."""
        kept = set(self.kept)
        return tuple(i for i in range(len(self.lhs_nodes)) if i not in kept)

    @property
    def created(self) -> tuple[int, ...]:
        """RHS indices of nodes the rule creates, in RHS order."""
        return tuple(i for i, n in enumerate(self.rhs_nodes) if n.lhs_index is None)

    @property
    def refinement(self) -> tuple[str, NodeLabel | EdgeLabel] | None:
        """``(symbol, target)`` when the rule is exactly the one-line refinement
        ``rule r: symbol => target`` (what the ``.rg`` compiler expands it to), else ``None``.

        A node refinement retypes one required node in place; an edge refinement replaces one
        required edge between two unrestricted nodes by one unmirrored edge the same way
        round. The printer writes such rules back as one line, and the design counter treats
        one with a terminal target as a free choice of labels.
        """
        if (
            len(self.lhs_nodes) == 1
            and not self.lhs_edges
            and self.lhs_nodes[0].symbol is not None
            and len(self.rhs_nodes) == 1
            and not self.rhs_edges
        ):
            node = self.rhs_nodes[0]
            if node.lhs_index == 0 and node.label is not None and not node.overrides:
                return self.lhs_nodes[0].symbol, node.label
            return None
        if (
            len(self.lhs_nodes) != 2
            or any(n.symbol is not None for n in self.lhs_nodes)
            or len(self.lhs_edges) != 1
            or len(self.rhs_nodes) != 2
            or len(self.rhs_edges) != 1
        ):
            return None
        before, after = self.lhs_edges[0], self.rhs_edges[0]
        kept_in_place = all(
            n.lhs_index == i and n.label is None and not n.overrides
            for i, n in enumerate(self.rhs_nodes)
        )
        if (
            kept_in_place
            and (before.source, before.target, before.name) == (0, 1, None)
            and before.symbol is not None
            and (after.source, after.target, after.name) == (0, 1, None)
            and after.label is not None
            and after.label.symbol is not None
            and not after.label.mirror
        ):
            return before.symbol, after.label
        return None

    def rhs_index_of(self, lhs_index: int) -> int:
        """RHS index of a kept LHS node."""
        for i, n in enumerate(self.rhs_nodes):
            if n.lhs_index == lhs_index:
                return i
        raise KeyError(lhs_index)
