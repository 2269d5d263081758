"""The DOT parser, kept apart so the rule builder works on whole digraphs, not on tokens.

It recovers from a syntax error at the next ``digraph``, so one broken block never hides the
problems of the others.
"""

from __future__ import annotations

import difflib
import itertools
from dataclasses import dataclass, field
from typing import Any

from rgdsl.diag import Diagnostic, Severity, Span
from rgdsl.lang.dot.lex import Tok, diag, quoted
from rgdsl.lang.dot.values import EDGE_ATTRS, NODE_ATTRS, BadValue

__all__ = ["MAX_DOT_DEPTH", "MAX_DOT_EDGES", "Attr", "Digraph", "Edge", "Node", "Parser"]

#: Deepest nesting of subgraphs (``subgraph { ... }`` or bare ``{ ... }``) in a digraph
#: (RG168). RoboGrammar's files nest two deep (``digraph { subgraph L { } }``); the bound keeps
#: the recursive-descent parser far from Python's recursion limit.
MAX_DOT_DEPTH = 64
#: Most edges a DOT file may make after expanding ``{a b} -> {c d}`` statements (RG168): a
#: few hundred bytes of subgraph edges would otherwise make millions of them.
MAX_DOT_EDGES = 100_000


@dataclass
class Attr:
    """One parsed attribute value, with where its key was written."""

    value: Any
    span: Span


@dataclass
class Node:
    name: str
    span: Span
    attrs: dict[str, Attr] = field(default_factory=dict)
    subgraphs: set[str] = field(default_factory=set)


@dataclass
class Edge:
    tail: str
    head: str
    span: Span
    attrs: dict[str, Attr] = field(default_factory=dict)
    subgraphs: set[str] = field(default_factory=set)


@dataclass
class Digraph:
    name: str | None
    span: Span
    nodes: dict[str, Node] = field(default_factory=dict)
    edges: list[Edge] = field(default_factory=list)
    subgraphs: dict[str, Span] = field(default_factory=dict)
    bad_values: bool = False  # an attribute value was rejected: skip follow-on rule checks


@dataclass
class _Scope:
    name: str | None
    node_defaults: dict[str, Attr]
    edge_defaults: dict[str, Attr]
    seen: list[str] = field(default_factory=list)


class _Sync(Exception):
    """Raised after a syntax diagnostic: skip to the next digraph."""


class Parser:
    """Recursive descent over the token list, building one :class:`Digraph` per block."""

    def __init__(self, toks: list[Tok], path: str, diags: list[Diagnostic]) -> None:
        self.toks = toks
        self.i = 0
        self.path = path
        self.diags = diags
        self.graph: Digraph | None = None
        self.scopes: list[_Scope] = []
        self.edge_count = 0  # edges made so far in the file (MAX_DOT_EDGES)

    # token helpers ---------------------------------------------------------------------------
    @property
    def tok(self) -> Tok:
        return self.toks[self.i]

    def span(self, t: Tok) -> Span:
        return Span(self.path, t.line, t.col, t.end_line, t.end_col)

    def next(self) -> Tok:
        t = self.toks[self.i]
        if t.kind != "eof":
            self.i += 1
        return t

    def at(self, kind: str, text: str | None = None) -> bool:
        t = self.tok
        return t.kind == kind and (text is None or t.text == text)

    def accept(self, kind: str, text: str | None = None) -> Tok | None:
        if self.at(kind, text):
            return self.next()
        return None

    def fail(self, expected: str, help: str | None = None) -> _Sync:
        t = self.tok
        found = "end of file" if t.kind == "eof" else quoted(t.text)
        g = self.graph
        if g is not None and (
            t.kind == "eof" or (t.kind == "kw" and t.text in ("digraph", "strict"))
        ):
            # a truncated block: point at the block itself, not where the damage shows
            where = (
                "the end of the file" if t.kind == "eof" else f"the next digraph at {self.span(t)}"
            )
            self.diags.append(
                diag(
                    "RG150",
                    f"{'digraph ' + quoted(g.name) if g.name else 'the unnamed digraph'} is "
                    f"not closed: {where} comes before its '}}' "
                    f"(expected {expected})",
                    g.span,
                    help
                    or "close every '{' of the block; the original would silently drop "
                    "this rule and every rule after it",
                )
            )
            return _Sync()
        self.diags.append(diag("RG150", f"expected {expected}, found {found}", self.span(t), help))
        return _Sync()

    def expect(self, kind: str, text: str | None, expected: str) -> Tok:
        t = self.accept(kind, text)
        if t is None:
            raise self.fail(expected)
        return t

    # file ------------------------------------------------------------------------------------
    def parse_file(self) -> list[Digraph]:
        graphs: list[Digraph] = []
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

    def parse_graph(self) -> Digraph:
        first = self.tok
        self.accept("kw", "strict")
        if not (self.accept("kw", "digraph") or self.accept("kw", "graph")):
            raise self.fail("'digraph'")
        name_tok = self.accept("id")
        self.graph = Digraph(name_tok.text if name_tok else None, self.span(first))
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
        if len(self.scopes) > MAX_DOT_DEPTH:
            self.diags.append(
                diag(
                    "RG168",
                    f"subgraphs are nested more than {MAX_DOT_DEPTH} deep; the rest of this "
                    "digraph is skipped",
                    self.span(self.tok),
                    "a RoboGrammar rule needs only `digraph NAME { subgraph L {...} "
                    "subgraph R {...} }`",
                )
            )
            raise _Sync()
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
        made = sum(len(tails) * len(heads) for tails, heads in itertools.pairwise(endpoints))
        if self.edge_count + made > MAX_DOT_EDGES:
            self.diags.append(
                diag(
                    "RG168",
                    f"the file makes more than {MAX_DOT_EDGES:,} edges (this statement alone "
                    f"makes {made:,}); the rest of this digraph is skipped",
                    span,
                    "a RoboGrammar rule has a handful of edges; is `{...} -> {...}` intended?",
                )
            )
            raise _Sync()
        self.edge_count += made
        for tails, heads in itertools.pairwise(endpoints):
            for a in tails:
                for b in heads:
                    edge = Edge(a, b, span, dict(scope.edge_defaults), set(member))
                    edge.attrs.update(attrs)
                    self.graph.edges.append(edge)

    def touch(self, name: str, span: Span) -> Node:
        """The node called ``name``, created from the scope's defaults on first mention."""
        assert self.graph is not None
        node = self.graph.nodes.get(name)
        if node is None:
            node = Node(name, span, dict(self.scopes[-1].node_defaults))
            self.graph.nodes[name] = node
        for s in self.scopes:
            s.seen.append(name)
            if s.name is not None:
                node.subgraphs.add(s.name)
        return node

    def parse_attr_lists(self, *, required: bool) -> list[tuple[Tok, Tok]]:
        items: list[tuple[Tok, Tok]] = []
        if required and not self.at("punct", "["):
            raise self.fail("'[' opening an attribute list")
        while self.accept("punct", "["):
            while not self.accept("punct", "]"):
                key = self.expect("id", None, "an attribute name or ']'")
                self.expect("punct", "=", f"'=' after attribute {quoted(key.text)}")
                value = self.expect("id", None, f"a value for attribute {quoted(key.text)}")
                items.append((key, value))
                while self.accept("punct", ",") or self.accept("punct", ";"):
                    pass
        return items

    def check_attrs(self, items: list[tuple[Tok, Tok]], kind: str) -> dict[str, Attr]:
        """Validate and convert attribute values; bad ones become diagnostics and are dropped."""
        table = NODE_ATTRS if kind == "node" else EDGE_ATTRS
        out: dict[str, Attr] = {}
        for key, value in items:
            where = self.span(key)
            parser = table.get(key.text)
            if parser is None:
                close = difflib.get_close_matches(key.text, list(table), n=1)
                hint = f"did you mean {close[0]!r}?" if close else None
                self.diags.append(
                    diag(
                        "RG159",
                        f"unknown {kind} attribute {quoted(key.text)} is ignored "
                        f"(known: {', '.join(sorted(table))})",
                        where,
                        hint,
                        severity=Severity.WARNING,
                    )
                )
                continue
            try:
                out[key.text] = Attr(parser(value.text), where)
            except BadValue as err:
                if self.graph is not None:
                    self.graph.bad_values = True
                self.diags.append(
                    diag(
                        "RG160",
                        f"bad value {quoted(value.text)} for {kind} attribute "
                        f"{quoted(key.text)}: {err}",
                        self.span(value),
                        err.hint,
                    )
                )
        return out
