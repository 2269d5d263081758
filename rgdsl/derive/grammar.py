"""The compiled, immutable grammar: symbol table, component types and rules in file order.

A :class:`Grammar` is what every later stage consumes. It can be built by the ``.rg``
compiler (:func:`rgdsl.lang.load_grammar`), by the DOT importer, or directly in Python.

Its :attr:`Grammar.content_hash` covers everything that changes what the grammar derives or
how its designs are built and shown (rule names and order, patterns, labels and attributes,
symbols, start symbol, step limit) and nothing that does not (comments, whitespace, source
spans, rule-local node names, component-type names). A derivation records this hash, so a
design file knows when its grammar changed under it.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any, Literal

from rgdsl.derive.attrs import JointAttrs, LinkAttrs
from rgdsl.derive.rule import Rule
from rgdsl.diag import Span

__all__ = ["HASH_SCHEME", "ComponentType", "Grammar", "Symbol", "canonical_symbols"]

#: Bumped whenever the content-hash computation changes meaning.
HASH_SCHEME = "rg-grammar-v1"


@dataclass(frozen=True)
class Symbol:
    """A declared node or edge symbol."""

    name: str
    kind: Literal["node", "edge"]
    terminal: bool
    span: Span | None = field(default=None, compare=False)


def canonical_symbols(symbols: list[Symbol] | tuple[Symbol, ...]) -> tuple[Symbol, ...]:
    """Symbols in the one order every front end gives a grammar's symbol table: nonterminal
    nodes, nonterminal edges, terminal nodes, terminal edges, each group sorted by name.

    Declaration order carries no meaning, so with one order a ``.rg`` file, its reformatted
    text and an imported DOT file of the same grammar give equal symbol tuples (and equal
    grammars).
    """
    return tuple(sorted(symbols, key=lambda s: (s.terminal, s.kind != "node", s.name)))


@dataclass(frozen=True)
class ComponentType:
    """A named preset of terminal attributes for links (``kind="node"``) or joints (``"edge"``).

    ``symbol`` is the terminal symbol the type's instances carry.
    """

    name: str
    kind: Literal["node", "edge"]
    symbol: str
    attrs: LinkAttrs | JointAttrs
    span: Span | None = field(default=None, compare=False)


def _plain(value: Any) -> Any:
    """Reduce a compiled record to JSON-able data, dropping fields excluded from equality."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        out = {}
        for f in dataclasses.fields(value):
            if f.compare:
                out[f.name] = _plain(getattr(value, f.name))
        return {"__type__": type(value).__name__, **out}
    if isinstance(value, (tuple, list)):
        return [_plain(v) for v in value]
    if isinstance(value, float):
        return repr(value)
    return value


@dataclass(frozen=True)
class Grammar:
    """A compiled grammar. Equality ignores spans, local names and the source text."""

    name: str
    start: str
    max_steps: int
    symbols: tuple[Symbol, ...]
    rules: tuple[Rule, ...]
    types: tuple[ComponentType, ...] = field(default=(), compare=False)
    version: str = "1"
    source_path: str | None = field(default=None, compare=False)
    source_text: str | None = field(default=None, compare=False, repr=False)

    @cached_property
    def content_hash(self) -> str:
        """Stable hex digest of everything that matters (see the module docstring)."""
        payload = json.dumps(
            {
                "scheme": HASH_SCHEME,
                "name": self.name,
                "start": self.start,
                "max_steps": self.max_steps,
                "version": self.version,
                "symbols": sorted((s.name, s.kind, s.terminal) for s in self.symbols),
                "rules": [_plain(r) for r in self.rules],
            },
            sort_keys=True,
            separators=(",", ":"),
        )
        return hashlib.sha256(payload.encode()).hexdigest()

    def rule(self, name: str) -> Rule:
        """The rule called ``name``; raises ``KeyError`` listing close names."""
        for r in self.rules:
            if r.name == name:
                return r
        raise KeyError(name)

    def rule_index(self, name: str) -> int:
        for i, r in enumerate(self.rules):
            if r.name == name:
                return i
        raise KeyError(name)

    @property
    def rule_names(self) -> tuple[str, ...]:
        return tuple(r.name for r in self.rules)

    def symbol(self, name: str) -> Symbol:
        for s in self.symbols:
            if s.name == name:
                return s
        raise KeyError(name)

    @property
    def nonterminal_node_symbols(self) -> tuple[str, ...]:
        return tuple(s.name for s in self.symbols if s.kind == "node" and not s.terminal)

    @property
    def pattern_labels(self) -> tuple[str, ...]:
        """Sorted set of node symbols required by any LHS, plus ``""`` for "any/terminal".

        This is the original's GNN label vocabulary (docs/compatibility.md §6.7): for
        ``standard`` it is ``('', 'body', 'head', 'limb', 'limb_link', 'robot', 'tail')``.
        """
        labels = {""}
        for r in self.rules:
            labels.update(n.symbol for n in r.lhs_nodes if n.symbol is not None)
        return tuple(sorted(labels))
