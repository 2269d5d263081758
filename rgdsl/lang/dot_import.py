"""Import the original RoboGrammar's DOT grammar files into a compiled :class:`Grammar`.

The original (allanzhao/RoboGrammar) writes a grammar as a sequence of ``digraph NAME {...}``
blocks, one rule each, with subgraphs ``L`` (the pattern) and ``R`` (the replacement).
This module reads that dialect (original-semantics.md §1.1) with a small hand-written lexer and
recursive-descent parser, so every problem is reported at its own ``path:line:col``, and maps
each digraph onto :class:`~rgdsl.derive.rule.Rule` exactly as the original builds rules
(§1.2, §1.3). Importing ``grammar_apr30.dot`` with ``name="standard"`` yields a grammar equal
to the compiled ``grammars/standard.rg``.

Unlike the original, which silently stops at the first digraph that fails to parse (so trailing
junk or a truncated block shortens the rule list without a word), a malformed file is an error
here, located at the offending token; the parser then resynchronises at the next ``digraph`` so
every independent problem of the file is reported at once.

Mapping (the conventions the ``.rg`` compiler shares)
-----------------------------------------------------
- Symbols: every non-empty node ``label``/``require_label`` is a nonterminal node symbol and
  every non-empty edge ``label``/``require_label`` a nonterminal edge symbol; ``link`` (node)
  and ``joint`` (edge) are the terminal symbols. They are listed in the compiler's canonical
  order (nonterminal nodes, nonterminal edges, terminal nodes, terminal edges, each group
  sorted by name), so equal grammars have equal symbol tuples whatever the source.
- A node whose merged attributes have a ``shape`` is a terminal link,
  ``NodeLabel("link", LinkAttrs(...))``; otherwise ``NodeLabel(label)``. An edge with a
  ``type`` other than ``none`` is a terminal joint, ``EdgeLabel("joint", JointAttrs(...))``;
  otherwise ``EdgeLabel(label or None)`` (``None``: an anonymous connector edge).
- ``axis_angle="x y z deg"`` becomes ``rotation_axis``/``rotation_angle`` (radians; an angle of
  0 is canonicalised to the default axis ``(0, 0, 1)``), ``joint_axis`` becomes ``axis``,
  ``control_mode`` becomes ``control``, ``limits="lo hi"`` (degrees) becomes radians with the
  default ``(0, 0)`` mapped to ``None`` (unlimited). ``scale`` is accepted and dropped, as the
  original never applies it (a warning when it is not 1).
- Edge ``id``s become edge names: an id on both sides makes a preserved edge; an L id without
  an R partner stays on the pattern edge (its host edges are deleted); an R id without an L
  partner is dropped, since a ``.rg`` right-hand name always means "preserve" (RG166).
- LHS nodes are the nodes of ``L`` in the digraph's node order (first appearance); RHS nodes
  are listed canonically: kept nodes (in both ``L`` and ``R``) first, in LHS order, then
  created nodes in node order. Edges keep statement order.
- A kept node whose merged attributes have a ``require_label`` or a ``shape`` is retyped to its
  full label (the terminal link, or ``NodeLabel(label)``); otherwise it is left unchanged.

  The original instead copies only the *non-default* attributes of the rule's node onto the
  host node (and, with a ``require_label``, its label). The two agree whenever the host node is
  a nonterminal with default attributes, which is the case for every kept node that gets
  attributes in the shipped grammars (it always carries a ``require_label`` matching a
  nonterminal symbol). Where a kept node gets attributes without a ``require_label`` the host
  could be anything, so the importer warns (RG162).

Diagnostics (codes RG150-RG169 are reserved for DOT import)
-----------------------------------------------------------
======  ========  =================================================================
code    severity  meaning
======  ========  =================================================================
RG150   error     DOT syntax error (unexpected token, unterminated string or comment)
RG151   error     unsupported DOT feature (ports, HTML strings, ``+`` concatenation)
RG152   error     the file holds no digraph
RG153   error     two digraphs (rules) have the same name
RG154   error     a digraph has no name (a rule needs one)
RG155   error     a digraph lacks subgraph ``L`` or ``R``
RG156   error     a node or an edge belongs to neither ``L`` nor ``R``
RG157   error     an edge belongs to both ``L`` and ``R``
RG158   error     an edge ``id`` is used twice within ``L`` or within ``R``
RG159   warning   unknown attribute key (the original ignores it; so does the import)
RG160   error     an attribute value of the wrong form (bad number, wrong number of
                  components, unknown ``shape``/``type``/``control_mode``, with a hint),
                  or outside what ``.rg`` accepts (negative length, zero radius or
                  axis, colour component outside [0, 1], lower limit above upper)
RG161   error     a node the rule creates or retypes would end up with an empty label
                  and no shape, which no ``.rg`` grammar can express
RG162   warning   a kept node gets attributes without a ``require_label``: the
                  original merges them into whatever host node matched
RG163   warning   an attribute is accepted but has no effect (label on a terminal
                  link or joint, ``scale``, attributes of a preserved R edge)
RG164   error     no start symbol can be found (or the given one is not a node label)
RG165   error     a label clashes with another symbol (``link``/``joint``, or an edge
                  label that is also a node label)
RG166   warning   an edge ``id`` in ``L`` (or ``R``) has no partner on the other side
RG167   error     subgraph ``L`` is empty (the rule would match nothing)
======  ========  =================================================================

Unknown keys are a warning, not an error, because the original accepts (and ignores) them and
files written for it may carry annotations; a likely typo gets a "did you mean" hint.
"""

from __future__ import annotations

import bisect
import difflib
import itertools
import math
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rgdsl.derive.attrs import JointAttrs, LinkAttrs
from rgdsl.derive.grammar import Grammar, Symbol
from rgdsl.derive.rule import (
    EdgeLabel,
    NodeLabel,
    PatternEdge,
    PatternNode,
    RhsEdge,
    RhsNode,
    Rule,
)
from rgdsl.diag import Diagnostic, GrammarError, Severity, Span

__all__ = ["DEFAULT_MAX_STEPS", "dot_to_grammar", "import_dot", "load_dot"]

#: The original's search depth (``max_rule_seq_len``), used as the grammar's step limit.
DEFAULT_MAX_STEPS = 40
LINK_SYMBOL = "link"
JOINT_SYMBOL = "joint"

# --------------------------------------------------------------------------------------------
# Lexer
# --------------------------------------------------------------------------------------------

_KEYWORDS = {"graph", "digraph", "strict", "node", "edge", "subgraph"}
_TOKEN_RE = re.compile(
    r"""
    (?P<ws>[ \t\r\n\f\v]+)
  | (?P<lcomment>(//|\#)[^\n]*)
  | (?P<bcomment>/\*.*?\*/)
  | (?P<bcomment_open>/\*)
  | (?P<edgeop>->|--)
  | (?P<num>-?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?))
  | (?P<ident>[A-Za-z_\x80-\uffff][A-Za-z_0-9\x80-\uffff]*)
  | (?P<string>"(?:\\.|[^"\\])*")
  | (?P<string_open>")
  | (?P<punct>[{}\[\];,=])
  | (?P<unsupported>[:<+])
    """,
    re.VERBOSE | re.DOTALL,
)


@dataclass(frozen=True)
class _Tok:
    kind: str  # "id", "kw", "edgeop", "punct", "eof"
    text: str  # for "id": the unquoted value; for "kw": lower-case keyword
    line: int
    col: int
    end_line: int
    end_col: int


class _Lines:
    """Offset → 1-based (line, column), by bisecting the offsets where lines start."""

    def __init__(self, text: str) -> None:
        self.starts = [0, *(m.end() for m in re.finditer("\n", text))]

    def at(self, offset: int) -> tuple[int, int]:
        i = bisect.bisect_right(self.starts, offset) - 1
        return i + 1, offset - self.starts[i] + 1


def _lex(text: str, path: str, diags: list[Diagnostic]) -> list[_Tok]:
    """Tokenise ``text``; unlexable characters become RG150/RG151 diagnostics and are skipped."""
    toks: list[_Tok] = []
    lines = _Lines(text)
    pos, end = 0, len(text)
    match = _TOKEN_RE.match
    while pos < end:
        m = match(text, pos)
        if m is None:
            line, col = lines.at(pos)
            diags.append(
                _diag("RG150", f"unexpected character {text[pos]!r}", Span(path, line, col))
            )
            pos += 1
            continue
        kind = m.lastgroup
        pos = m.end()
        if kind in ("ws", "lcomment", "bcomment"):
            continue
        value = m.group()
        line, col = lines.at(m.start())
        end_line, end_col = lines.at(pos)
        if kind == "bcomment_open":
            here = Span(path, line, col, end_line, end_col)
            diags.append(_diag("RG150", "unterminated /* comment", here, "close it with */"))
            break
        if kind == "string_open":
            here = Span(path, line, col, end_line, end_col)
            diags.append(
                _diag("RG150", "unterminated string", here, 'close it with a double quote (")')
            )
            break
        if kind == "unsupported":
            here = Span(path, line, col, end_line, end_col)
            what = {":": "ports", "<": "HTML strings", "+": "string concatenation"}[value]
            diags.append(
                _diag("RG151", f"{what} ({value!r}) are not supported by RoboGrammar's DOT", here)
            )
        elif kind == "ident":
            low = value.lower()
            if low in _KEYWORDS:
                toks.append(_Tok("kw", low, line, col, end_line, end_col))
            else:
                toks.append(_Tok("id", value, line, col, end_line, end_col))
        elif kind == "num":
            toks.append(_Tok("id", value, line, col, end_line, end_col))
        elif kind == "string":
            toks.append(_Tok("id", value[1:-1].replace('\\"', '"'), line, col, end_line, end_col))
        else:  # edgeop, punct
            toks.append(_Tok(kind, value, line, col, end_line, end_col))
    line, col = lines.at(end)
    toks.append(_Tok("eof", "", line, col, line, col))
    return toks


# --------------------------------------------------------------------------------------------
# DOT graph model and parser
# --------------------------------------------------------------------------------------------


@dataclass
class _Attr:
    """One parsed attribute value, with where its key was written."""

    value: Any
    span: Span


@dataclass
class _Node:
    name: str
    span: Span
    attrs: dict[str, _Attr] = field(default_factory=dict)
    subgraphs: set[str] = field(default_factory=set)


@dataclass
class _Edge:
    tail: str
    head: str
    span: Span
    attrs: dict[str, _Attr] = field(default_factory=dict)
    subgraphs: set[str] = field(default_factory=set)


@dataclass
class _Digraph:
    name: str | None
    span: Span
    nodes: dict[str, _Node] = field(default_factory=dict)
    edges: list[_Edge] = field(default_factory=list)
    subgraphs: dict[str, Span] = field(default_factory=dict)
    bad_values: bool = False  # an attribute value was rejected: skip follow-on rule checks


@dataclass
class _Scope:
    name: str | None
    node_defaults: dict[str, _Attr]
    edge_defaults: dict[str, _Attr]
    seen: list[str] = field(default_factory=list)


class _Sync(Exception):
    """Raised after a syntax diagnostic: skip to the next digraph."""


class _Parser:
    """Recursive descent over the token list, building one :class:`_Digraph` per block."""

    def __init__(self, toks: list[_Tok], path: str, diags: list[Diagnostic]) -> None:
        self.toks = toks
        self.i = 0
        self.path = path
        self.diags = diags
        self.graph: _Digraph | None = None
        self.scopes: list[_Scope] = []

    # token helpers ---------------------------------------------------------------------------
    @property
    def tok(self) -> _Tok:
        return self.toks[self.i]

    def span(self, t: _Tok) -> Span:
        return Span(self.path, t.line, t.col, t.end_line, t.end_col)

    def next(self) -> _Tok:
        t = self.toks[self.i]
        if t.kind != "eof":
            self.i += 1
        return t

    def at(self, kind: str, text: str | None = None) -> bool:
        t = self.tok
        return t.kind == kind and (text is None or t.text == text)

    def accept(self, kind: str, text: str | None = None) -> _Tok | None:
        if self.at(kind, text):
            return self.next()
        return None

    def fail(self, expected: str, help: str | None = None) -> _Sync:
        t = self.tok
        found = "end of file" if t.kind == "eof" else repr(t.text)
        g = self.graph
        if g is not None and (
            t.kind == "eof" or (t.kind == "kw" and t.text in ("digraph", "strict"))
        ):
            # a truncated block: point at the block itself, not where the damage shows
            where = (
                "the end of the file" if t.kind == "eof" else f"the next digraph at {self.span(t)}"
            )
            self.diags.append(
                _diag(
                    "RG150",
                    f"digraph {g.name!r} is not closed: {where} comes before its '}}' "
                    f"(expected {expected})",
                    g.span,
                    help
                    or "close every '{' of the block; the original would silently drop "
                    "this rule and every rule after it",
                )
            )
            return _Sync()
        self.diags.append(_diag("RG150", f"expected {expected}, found {found}", self.span(t), help))
        return _Sync()

    def expect(self, kind: str, text: str | None, expected: str) -> _Tok:
        t = self.accept(kind, text)
        if t is None:
            raise self.fail(expected)
        return t

    # file ------------------------------------------------------------------------------------
    def parse_file(self) -> list[_Digraph]:
        graphs: list[_Digraph] = []
        while not self.at("eof"):
            start = self.i
            try:
                graphs.append(self.parse_graph())
            except _Sync:
                self.graph = None
                # resynchronise at the next keyword that can begin a block, so every broken
                # digraph is reported and the intact ones are still checked
                self.i = max(self.i, start + 1)
                while not self.at("eof") and not self._at_block_start():
                    self.i += 1
        return graphs

    def _at_block_start(self) -> bool:
        t = self.tok
        if t.kind != "kw" or t.text not in ("digraph", "strict", "graph"):
            return False
        if t.text == "graph" and self.i > 0:
            prev = self.toks[self.i - 1]
            # `graph [..]` inside a body is an attribute statement, not a new block
            return prev.kind == "punct" and prev.text == "}" and not self._next_is("[")
        return True

    def _next_is(self, text: str) -> bool:
        return self.i + 1 < len(self.toks) and self.toks[self.i + 1].text == text

    def parse_graph(self) -> _Digraph:
        first = self.tok
        self.accept("kw", "strict")
        if not (self.accept("kw", "digraph") or self.accept("kw", "graph")):
            raise self.fail("'digraph'")
        name_tok = self.accept("id")
        self.graph = _Digraph(name_tok.text if name_tok else None, self.span(first))
        self.expect("punct", "{", "'{'")
        root = _Scope(None, {}, {})
        self.scopes = [root]
        self.parse_stmts()
        self.expect("punct", "}", "'}' closing the digraph")
        graph, self.graph = self.graph, None
        return graph

    # statements ------------------------------------------------------------------------------
    def parse_stmts(self) -> None:
        while not (self.at("punct", "}") or self.at("eof")):
            self.parse_stmt()
            while self.accept("punct", ";"):
                pass

    def parse_stmt(self) -> None:
        t = self.tok
        if t.kind == "kw" and t.text in ("node", "edge", "graph"):
            self.next()
            attrs = self.parse_attr_lists(required=True)
            scope = self.scopes[-1]
            if t.text == "node":
                scope.node_defaults.update(self.check_attrs(attrs, "node"))
            elif t.text == "edge":
                scope.edge_defaults.update(self.check_attrs(attrs, "edge"))
            return
        if (t.kind == "kw" and t.text == "subgraph") or self.at("punct", "{"):
            nodes = self.parse_subgraph()
            if self.at("edgeop"):
                self.parse_edge_rest([nodes], self.span(t))
            return
        if t.kind != "id":
            raise self.fail("a statement (node, edge, subgraph or attribute)")
        self.next()
        if self.accept("punct", "="):  # graph attribute: parsed and ignored, like the original
            self.expect("id", None, "an attribute value")
            return
        if self.at("edgeop"):
            self.touch(t.text, self.span(t))
            self.parse_edge_rest([[t.text]], self.span(t))
            return
        node = self.touch(t.text, self.span(t))
        attrs = self.parse_attr_lists(required=False)
        for key, attr in self.check_attrs(attrs, "node").items():
            node.attrs[key] = attr

    def parse_subgraph(self) -> list[str]:
        """Parse ``[subgraph [NAME]] { ... }`` and return the nodes referenced in it."""
        name: str | None = None
        if self.accept("kw", "subgraph"):
            name_tok = self.accept("id")
            if name_tok is not None:
                name = name_tok.text
                assert self.graph is not None
                self.graph.subgraphs.setdefault(name, self.span(name_tok))
        self.expect("punct", "{", "'{' opening the subgraph")
        parent = self.scopes[-1]
        scope = _Scope(name, dict(parent.node_defaults), dict(parent.edge_defaults))
        self.scopes.append(scope)
        try:
            self.parse_stmts()
            self.expect("punct", "}", "'}' closing the subgraph")
        finally:
            self.scopes.pop()
        return list(dict.fromkeys(scope.seen))

    def parse_edge_rest(self, endpoints: list[list[str]], span: Span) -> None:
        while self.accept("edgeop"):
            t = self.tok
            if t.kind == "id":
                self.next()
                self.touch(t.text, self.span(t))
                endpoints.append([t.text])
            elif (t.kind == "kw" and t.text == "subgraph") or self.at("punct", "{"):
                endpoints.append(self.parse_subgraph())
            else:
                raise self.fail("a node or subgraph after the edge operator")
        attrs = self.check_attrs(self.parse_attr_lists(required=False), "edge")
        scope = self.scopes[-1]
        member = {s.name for s in self.scopes if s.name is not None}
        assert self.graph is not None
        for tails, heads in itertools.pairwise(endpoints):
            for a in tails:
                for b in heads:
                    edge = _Edge(a, b, span, dict(scope.edge_defaults), set(member))
                    edge.attrs.update(attrs)
                    self.graph.edges.append(edge)

    def touch(self, name: str, span: Span) -> _Node:
        """The node called ``name``, created from the scope's defaults on first mention."""
        assert self.graph is not None
        node = self.graph.nodes.get(name)
        if node is None:
            node = _Node(name, span, dict(self.scopes[-1].node_defaults))
            self.graph.nodes[name] = node
        for s in self.scopes:
            s.seen.append(name)
            if s.name is not None:
                node.subgraphs.add(s.name)
        return node

    def parse_attr_lists(self, *, required: bool) -> list[tuple[_Tok, _Tok]]:
        items: list[tuple[_Tok, _Tok]] = []
        if required and not self.at("punct", "["):
            raise self.fail("'[' opening an attribute list")
        while self.accept("punct", "["):
            while not self.accept("punct", "]"):
                key = self.expect("id", None, "an attribute name or ']'")
                self.expect("punct", "=", f"'=' after attribute {key.text!r}")
                value = self.expect("id", None, f"a value for attribute {key.text!r}")
                items.append((key, value))
                while self.accept("punct", ",") or self.accept("punct", ";"):
                    pass
        return items

    def check_attrs(self, items: list[tuple[_Tok, _Tok]], kind: str) -> dict[str, _Attr]:
        """Validate and convert attribute values; bad ones become diagnostics and are dropped."""
        table = _NODE_ATTRS if kind == "node" else _EDGE_ATTRS
        out: dict[str, _Attr] = {}
        for key, value in items:
            where = self.span(key)
            parser = table.get(key.text)
            if parser is None:
                close = difflib.get_close_matches(key.text, list(table), n=1)
                hint = f"did you mean {close[0]!r}?" if close else None
                self.diags.append(
                    _diag(
                        "RG159",
                        f"unknown {kind} attribute {key.text!r} is ignored "
                        f"(known: {', '.join(sorted(table))})",
                        where,
                        hint,
                        severity=Severity.WARNING,
                    )
                )
                continue
            try:
                out[key.text] = _Attr(parser(value.text), where)
            except _BadValue as err:
                if self.graph is not None:
                    self.graph.bad_values = True
                self.diags.append(
                    _diag(
                        "RG160",
                        f"bad value {value.text!r} for {kind} attribute {key.text!r}: {err}",
                        self.span(value),
                        err.hint,
                    )
                )
        return out


# --------------------------------------------------------------------------------------------
# Attribute value parsing (original-semantics §1.2)
# --------------------------------------------------------------------------------------------


class _BadValue(ValueError):
    def __init__(self, message: str, hint: str | None = None) -> None:
        super().__init__(message)
        self.hint = hint


def _float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise _BadValue("expected a number") from None
    if not math.isfinite(value):
        raise _BadValue("expected a finite number")
    return value


def _floats(n: int, what: str) -> Callable[[str], tuple[float, ...]]:
    def parse(text: str) -> tuple[float, ...]:
        parts = text.split()
        if len(parts) != n:
            raise _BadValue(f"expected {n} numbers ({what}), found {len(parts)}")
        return tuple(_float(p) for p in parts)

    return parse


def _bool(text: str) -> bool:
    if text in ("true", "yes"):
        return True
    if text in ("false", "no"):
        return False
    try:
        return int(text) != 0
    except ValueError:
        raise _BadValue("expected true, false, yes, no or an integer") from None


def _choice(*choices: str) -> Callable[[str], str]:
    def parse(text: str) -> str:
        if text not in choices:
            close = difflib.get_close_matches(text, choices, n=1)
            raise _BadValue(
                f"expected one of {', '.join(choices)}",
                f"did you mean {close[0]!r}?" if close else None,
            )
        return text

    return parse


def _string(text: str) -> str:
    return text


def _checked(
    parse: Callable[[str], Any], ok: Callable[[Any], bool], requirement: str
) -> Callable[[str], Any]:
    """``parse``, then reject values rgdsl's ``.rg`` language cannot hold (the original takes any).

    Keeping the importer's ranges equal to the ``.rg`` compiler's means every imported grammar
    can be printed as ``.rg`` and compiled back.
    """

    def parse_checked(text: str) -> Any:
        value = parse(text)
        if not ok(value):
            raise _BadValue(requirement)
        return value

    return parse_checked


def _non_negative(what: str) -> Callable[[str], float]:
    return _checked(_float, lambda v: v >= 0.0, f"{what} cannot be negative")


_COLOR = _checked(
    _floats(3, "r g b"), lambda c: all(0.0 <= x <= 1.0 for x in c), "color components lie in [0, 1]"
)
_AXIS = _checked(_floats(3, "x y z"), any, "the axis cannot be the zero vector")
_AXIS_ANGLE = _checked(
    _floats(4, "x y z degrees"),
    lambda v: v[3] == 0.0 or any(v[:3]),
    "the rotation axis cannot be the zero vector",
)
_LIMITS = _checked(
    _floats(2, "low high, in degrees"), lambda v: v[0] <= v[1], "the lower limit exceeds the upper"
)


_NODE_ATTRS: dict[str, Callable[[str], Any]] = {
    "label": _string,
    "require_label": _string,
    "shape": _choice("capsule", "cylinder"),
    "length": _non_negative("a length"),
    "radius": _checked(_float, lambda v: v > 0.0, "a radius must be positive"),
    "density": _non_negative("a density"),
    "friction": _non_negative("friction"),
    "base": _bool,
    "color": _COLOR,
}
_EDGE_ATTRS: dict[str, Callable[[str], Any]] = {
    "id": _string,
    "label": _string,
    "require_label": _string,
    "type": _choice("none", "free", "hinge", "fixed"),
    "offset": _float,
    "axis_angle": _AXIS_ANGLE,
    "joint_axis": _AXIS,
    "kp": _non_negative("kp"),
    "kd": _non_negative("kd"),
    "torque": _non_negative("a torque"),
    "limits": _LIMITS,
    "control_mode": _choice("position", "velocity"),
    "scale": _float,
    "mirror": _bool,
    "color": _COLOR,
}


# --------------------------------------------------------------------------------------------
# Rule construction (original-semantics §1.3)
# --------------------------------------------------------------------------------------------


def _diag(
    code: str,
    message: str,
    span: Span | None,
    help: str | None = None,
    *,
    severity: Severity = Severity.ERROR,
) -> Diagnostic:
    return Diagnostic(code, severity, message, span, help)


def _get(attrs: dict[str, _Attr], key: str, default: Any = None) -> Any:
    attr = attrs.get(key)
    return default if attr is None else attr.value


def _link_attrs(attrs: dict[str, _Attr]) -> LinkAttrs:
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


def _joint_attrs(attrs: dict[str, _Attr]) -> JointAttrs:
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


class _Builder:
    """Turns parsed digraphs into rules and collects the labels that become symbols."""

    def __init__(self, diags: list[Diagnostic]) -> None:
        self.diags = diags
        # label -> where it is first written (the symbol's span)
        self.node_symbols: dict[str, Span] = {}
        self.edge_symbols: dict[str, Span] = {}

    def error(self, code: str, message: str, span: Span | None, help: str | None = None) -> None:
        self.diags.append(_diag(code, message, span, help))

    def warn(self, code: str, message: str, span: Span | None, help: str | None = None) -> None:
        self.diags.append(_diag(code, message, span, help, severity=Severity.WARNING))

    def node_label(self, node: _Node, rule: str) -> NodeLabel | None:
        attrs = node.attrs
        label = _get(attrs, "label", "")
        if "shape" in attrs:
            if label:
                self.warn(
                    "RG163",
                    f"rule {rule!r}: label {label!r} of node {node.name!r} is dropped: a node "
                    f"with a shape is a terminal {LINK_SYMBOL!r}",
                    attrs["label"].span,
                )
            return NodeLabel(LINK_SYMBOL, _link_attrs(attrs))
        if not label:
            return None
        return NodeLabel(label)

    def edge_label(self, edge: _Edge, rule: str) -> EdgeLabel:
        attrs = edge.attrs
        label = _get(attrs, "label", "") or None
        mirror = bool(_get(attrs, "mirror", False))
        if "scale" in attrs and attrs["scale"].value != 1.0:
            self.warn(
                "RG163",
                f"rule {rule!r}: edge attribute 'scale' is ignored (the original never applies it)",
                attrs["scale"].span,
            )
        if _get(attrs, "type", "none") != "none":
            if label:
                self.warn(
                    "RG163",
                    f"rule {rule!r}: label {label!r} of edge {edge.tail!r} -> {edge.head!r} is "
                    f"dropped: an edge with a type is a terminal {JOINT_SYMBOL!r}",
                    attrs["label"].span,
                )
            return EdgeLabel(JOINT_SYMBOL, _joint_attrs(attrs), mirror=mirror)
        return EdgeLabel(label, mirror=mirror)

    def collect_symbols(self, g: _Digraph) -> None:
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

    def build_rule(self, g: _Digraph) -> Rule | None:
        name = g.name
        if name is None:
            self.error(
                "RG154",
                "digraph has no name; a rule needs one",
                g.span,
                "write `digraph RULE_NAME { ... }`",
            )
            return None
        ok = True
        for sub in ("L", "R"):
            if sub not in g.subgraphs:
                self.error(
                    "RG155",
                    f"rule {name!r} has no subgraph {sub!r}",
                    g.span,
                    f"add `subgraph {sub} {{ ... }}` (the "
                    f"{'pattern' if sub == 'L' else 'replacement'})",
                )
                ok = False
        if not ok:
            return None
        for node in g.nodes.values():
            if not ({"L", "R"} & node.subgraphs):
                self.error(
                    "RG156",
                    f"rule {name!r}: node {node.name!r} is in neither L nor R",
                    node.span,
                    "declare it inside `subgraph L` or `subgraph R`",
                )
                ok = False
        for edge in g.edges:
            if {"L", "R"} <= edge.subgraphs:
                self.error(
                    "RG157",
                    f"rule {name!r}: edge {edge.tail!r} -> {edge.head!r} is in both L and R",
                    edge.span,
                    "write it once in L and once in R, paired with the same id",
                )
                ok = False
            elif not ({"L", "R"} & edge.subgraphs):
                self.error(
                    "RG156",
                    f"rule {name!r}: edge {edge.tail!r} -> {edge.head!r} is in neither L nor R "
                    "(the original would silently drop it)",
                    edge.span,
                    "move it inside `subgraph L` or `subgraph R`",
                )
                ok = False
        l_edges = [e for e in g.edges if "L" in e.subgraphs and "R" not in e.subgraphs]
        r_edges = [e for e in g.edges if "R" in e.subgraphs and "L" not in e.subgraphs]
        for side, edges in (("L", l_edges), ("R", r_edges)):
            seen: dict[str, _Edge] = {}
            for e in edges:
                eid = _get(e.attrs, "id", "")
                if not eid:
                    continue
                if eid in seen:
                    first = seen[eid].span
                    self.error(
                        "RG158",
                        f"rule {name!r}: edge id {eid!r} is used twice in {side} "
                        f"(first at {first})",
                        e.attrs["id"].span,
                        "ids pair one L edge with one R edge; give each its own id",
                    )
                    ok = False
                seen[eid] = e
        if not ok:
            return None

        nodes = list(g.nodes.values())
        lhs = [n for n in nodes if "L" in n.subgraphs]
        if not lhs:
            self.error(
                "RG167",
                f"rule {name!r}: subgraph L is empty, so the rule has nothing to match",
                g.subgraphs["L"],
                'put at least one node in L, e.g. `body [require_label="body"]`',
            )
            return None
        lhs_index = {n.name: i for i, n in enumerate(lhs)}
        kept = [n for n in lhs if "R" in n.subgraphs]
        created = [n for n in nodes if "R" in n.subgraphs and "L" not in n.subgraphs]
        rhs = kept + created
        rhs_index = {n.name: i for i, n in enumerate(rhs)}

        lhs_nodes = tuple(
            PatternNode(n.name, _get(n.attrs, "require_label", "") or None, span=n.span)
            for n in lhs
        )
        lhs_edges = tuple(
            PatternEdge(
                lhs_index[e.tail],
                lhs_index[e.head],
                _get(e.attrs, "require_label", "") or None,
                _get(e.attrs, "id", "") or None,
                span=e.span,
            )
            for e in l_edges
        )
        rhs_nodes: list[RhsNode] = []
        for n in kept:
            label: NodeLabel | None = None
            has_require = bool(_get(n.attrs, "require_label", ""))
            if has_require or "shape" in n.attrs:
                label = self.node_label(n, name)
                if label is None:
                    self.error(
                        "RG161",
                        f"rule {name!r}: kept node {n.name!r} requires a label "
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
                        f"rule {name!r}: kept node {n.name!r} gets attributes "
                        f"({', '.join(changed)}) without a require_label; the original "
                        "merges only non-default attributes into whatever host node "
                        "matched, so the imported rule may differ on non-default hosts",
                        n.attrs[changed[0]].span,
                        "add require_label to the node in L",
                    )
                    if label is None:
                        label = self.node_label(n, name)
            rhs_nodes.append(RhsNode(n.name, lhs_index[n.name], label, span=n.span))
        for n in created:
            label = self.node_label(n, name)
            if label is None:
                self.error(
                    "RG161",
                    f"rule {name!r}: created node {n.name!r} has no label and no shape",
                    n.span,
                    'give it label="SYMBOL" or a shape',
                )
                ok = False
            rhs_nodes.append(RhsNode(n.name, None, label, span=n.span))

        l_ids = {_get(e.attrs, "id", "") for e in l_edges} - {""}
        r_ids = {_get(e.attrs, "id", "") for e in r_edges} - {""}
        for side, edges, other in (("L", l_edges, r_ids), ("R", r_edges, l_ids)):
            for e in edges:
                eid = _get(e.attrs, "id", "")
                if eid and eid not in other:
                    effect = "deleted" if side == "L" else "created (the id is dropped)"
                    self.warn(
                        "RG166",
                        f"rule {name!r}: edge id {eid!r} in {side} has no partner in "
                        f"{'R' if side == 'L' else 'L'}, so the edge is {effect}",
                        e.attrs["id"].span,
                        "give the L edge and the R edge the same id to preserve the host edges",
                    )
        rhs_edges: list[RhsEdge] = []
        for e in r_edges:
            eid = _get(e.attrs, "id", "") or None
            if eid is not None and eid in l_ids:
                extra = [k for k in e.attrs if k != "id"]
                if extra:
                    self.warn(
                        "RG163",
                        f"rule {name!r}: attributes ({', '.join(extra)}) of "
                        f"preserved edge {eid!r} are ignored: the matched host edges keep "
                        "their own",
                        e.attrs[extra[0]].span,
                    )
                edge_label: EdgeLabel | None = None
            else:
                edge_label = self.edge_label(e, name)
                eid = None  # an unpaired R id names nothing (RG166 above): a plain created edge
            rhs_edges.append(
                RhsEdge(rhs_index[e.tail], rhs_index[e.head], edge_label, eid, span=e.span)
            )
        if not ok:
            return None
        return Rule(name, lhs_nodes, lhs_edges, tuple(rhs_nodes), tuple(rhs_edges), span=g.span)


# --------------------------------------------------------------------------------------------
# Public API
# --------------------------------------------------------------------------------------------


def _start_symbol(rules: list[Rule]) -> str | None:
    required = [n.symbol for r in rules for n in r.lhs_nodes if n.symbol]
    if "robot" in required:
        return "robot"
    for r in rules:
        if len(r.lhs_nodes) == 1 and not r.lhs_edges and r.lhs_nodes[0].symbol:
            return r.lhs_nodes[0].symbol
    return required[0] if required else None


def _default_name(path: str) -> str:
    """The file stem as a ``.rg`` identifier (``my-robots.dot`` gives ``my_robots``)."""
    stem = Path(path).stem if not path.startswith("<") else ""
    name = re.sub(r"[^A-Za-z0-9_]", "_", stem)
    if not name:
        return "imported"
    return name if re.match(r"[A-Za-z_]", name) else f"g_{name}"


def import_dot(
    text: str, *, path: str = "<string>", name: str | None = None, start: str | None = None
) -> tuple[Grammar | None, list[Diagnostic]]:
    """Import DOT source, collecting every diagnostic; the grammar is ``None`` on any error.

    ``start`` defaults to ``robot`` when a rule requires it (the original always starts from
    one node labelled ``robot``), else to the label required by the first rule whose pattern is
    a single labelled node, else to the first label any pattern requires. This is the checking
    mode (the CLI uses it to print warnings too); :func:`dot_to_grammar` and :func:`load_dot`
    raise instead.
    """
    diags: list[Diagnostic] = []
    toks = _lex(text, path, diags)
    graphs = _Parser(toks, path, diags).parse_file()
    if not graphs and not any(d.is_error for d in diags):
        diags.append(
            _diag(
                "RG152",
                "no digraph found; a RoboGrammar file is a sequence of "
                "`digraph RULE { subgraph L {...} subgraph R {...} }` blocks",
                Span(path, 1, 1),
            )
        )
    builder = _Builder(diags)
    rules: list[Rule] = []
    seen: dict[str, Span] = {}
    for g in graphs:
        if g.name is not None and g.name in seen:
            builder.error(
                "RG153",
                f"rule {g.name!r} is defined twice (first at {seen[g.name]})",
                g.span,
                "rename one of the digraphs",
            )
            continue
        if g.name is not None:
            seen[g.name] = g.span
        builder.collect_symbols(g)
        if g.bad_values:  # already reported; its rule would only add follow-on errors
            continue
        rule = builder.build_rule(g)
        if rule is not None:
            rules.append(rule)
    if any(d.is_error for d in diags):
        return None, diags

    clashes = [
        (label, kind, span)
        for kind, labels in (("node", builder.node_symbols), ("edge", builder.edge_symbols))
        for label, span in labels.items()
        if label in (LINK_SYMBOL, JOINT_SYMBOL)
        or (kind == "edge" and label in builder.node_symbols)
    ]
    for label, kind, span in clashes:
        builder.error(
            "RG165",
            f"{kind} label {label!r} clashes with "
            + ("a terminal symbol" if label in (LINK_SYMBOL, JOINT_SYMBOL) else "a node label")
            + " of the same name; a symbol has one meaning",
            span,
            "rename the label in every rule that uses it",
        )
    if clashes:
        return None, diags
    if start is None:
        start = _start_symbol(rules)
    if start is None:
        builder.error(
            "RG164",
            "cannot tell the start symbol: no rule's pattern requires a node label (the "
            "original starts from one node labelled 'robot')",
            rules[0].span,
            "pass the start symbol explicitly (--start / start=...)",
        )
        return None, diags
    if start not in builder.node_symbols:
        builder.error(
            "RG164",
            f"start symbol {start!r} is not a node label of this grammar",
            None,
            f"choose one of: {', '.join(builder.node_symbols)}",
        )
        return None, diags

    symbols = (
        *(Symbol(s, "node", False, builder.node_symbols[s]) for s in sorted(builder.node_symbols)),
        *(Symbol(s, "edge", False, builder.edge_symbols[s]) for s in sorted(builder.edge_symbols)),
        Symbol(LINK_SYMBOL, "node", True),
        Symbol(JOINT_SYMBOL, "edge", True),
    )
    grammar = Grammar(
        name=name if name is not None else _default_name(path),
        start=start,
        max_steps=DEFAULT_MAX_STEPS,
        symbols=symbols,
        rules=tuple(rules),
        source_path=path,
        source_text=text,
    )
    return grammar, diags


def dot_to_grammar(
    text: str, *, path: str = "<string>", name: str | None = None, start: str | None = None
) -> Grammar:
    """Import DOT source text; raises :class:`GrammarError` listing every error found.

    Examples
    --------
    >>> g = dot_to_grammar('digraph grow { subgraph L { a [require_label="seed"] } '
    ...                    'subgraph R { a [shape=capsule, length=0.2] } }', name="tiny")
    >>> g.start, g.rules[0].rhs_nodes[0].label.link.length
    ('seed', 0.2)
    """
    grammar, diags = import_dot(text, path=path, name=name, start=start)
    if grammar is None:
        errors = [d for d in diags if d.is_error]
        summary = "; ".join(str(d) for d in errors[:3])
        more = f" (and {len(errors) - 3} more)" if len(errors) > 3 else ""
        raise GrammarError(f"{path}: cannot import DOT grammar: {summary}{more}", diagnostics=diags)
    return grammar


def load_dot(path: str | Path, *, name: str | None = None, start: str | None = None) -> Grammar:
    """Import an original RoboGrammar ``.dot`` grammar file (name defaults to the file stem)."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8-sig")
    except OSError as err:
        raise GrammarError(f"{p}: cannot read DOT grammar: {err.strerror or err}") from err
    except UnicodeDecodeError as err:
        raise GrammarError(
            f"{p}: cannot read DOT grammar: not UTF-8 text (byte {err.start}); save it as UTF-8"
        ) from err
    return dot_to_grammar(text, path=str(p), name=name, start=start)
