"""The syntax tree of a ``.rg`` file: frozen dataclasses, one per construct, each with a span.

The tree is what the parser (:mod:`rgdsl.lang.parse`) produces and what the compiler
(:mod:`rgdsl.lang.lower`) and the formatter (:mod:`rgdsl.lang.fmt`) read. It keeps the source
as written (number lexemes, unit spellings, statement order) so the formatter can reprint it;
all meaning (SI conversion, name resolution) is left to the compiler. Spans are excluded from
equality, so two texts that differ only in layout and comments parse to equal trees (every ``span``
field is ``field(default=None, compare=False, repr=False)``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

from rgdsl.diag import Span

__all__ = [
    "Attr",
    "AttrBlock",
    "Block",
    "Boolean",
    "EdgeStmt",
    "GrammarDecl",
    "Item",
    "MaxStepsDecl",
    "Module",
    "Name",
    "NodeStmt",
    "Pragma",
    "Quantity",
    "Rotation",
    "RuleBlock",
    "RuleRefine",
    "StartDecl",
    "SymbolDecl",
    "TypeDecl",
    "Value",
    "Vector",
    "Word",
]


@dataclass(frozen=True)
class Name:
    """An identifier as written."""

    text: str
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class Quantity:
    """A number with an optional unit (``0.15 m``, ``90 deg``, ``3 kg/m``, ``0.5``)."""

    text: str
    unit: str | None = None
    span: Span | None = field(default=None, compare=False, repr=False)
    unit_span: Span | None = field(default=None, compare=False, repr=False)

    @property
    def number(self) -> float:
        return float(self.text)


@dataclass(frozen=True)
class Word:
    """A bare identifier used as a value (``capsule``, ``hinge``, ``velocity``)."""

    text: str
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class Boolean:
    value: bool
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class Vector:
    """``[a, b, c]``: a list of quantities (axes, colours, limit pairs)."""

    items: tuple[Quantity, ...]
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class Rotation:
    """``ANGLE about [x, y, z]``."""

    angle: Quantity
    axis: Vector
    span: Span | None = field(default=None, compare=False, repr=False)


Value = Quantity | Word | Boolean | Vector | Rotation


@dataclass(frozen=True)
class Attr:
    key: Name
    value: Value
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class AttrBlock:
    attrs: tuple[Attr, ...]
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class Pragma:
    """``rg VERSION``: the language version; must come first."""

    version: str
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class GrammarDecl:
    name: Name
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class StartDecl:
    symbol: Name
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class MaxStepsDecl:
    text: str
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class SymbolDecl:
    """``node a, b`` / ``edge e`` / ``terminal node link`` / ``terminal edge joint``."""

    kind: Literal["node", "edge"]
    terminal: bool
    names: tuple[Name, ...]
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class TypeDecl:
    """``link NAME [: SYMBOL] [from BASE] { ... }`` (or ``joint``): a component type."""

    kind: Literal["link", "joint"]
    name: Name
    symbol: Name | None
    base: Name | None
    attrs: AttrBlock
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class NodeStmt:
    """``n``, ``n: TARGET``, ``n: TARGET { ... }`` or ``n { ... }`` inside a rule side."""

    name: Name
    target: Name | None = None
    attrs: AttrBlock | None = None
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class EdgeStmt:
    """``a -> b [: TARGET] [{ ... }] [mirrored] [as NAME]`` inside a rule side."""

    source: Name
    target: Name
    label: Name | None = None
    attrs: AttrBlock | None = None
    mirrored: bool = False
    alias: Name | None = None
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class Block:
    """One side of a rule: ``lhs { ... }`` or ``rhs { ... }``."""

    side: Literal["lhs", "rhs"]
    stmts: tuple[NodeStmt | EdgeStmt, ...]
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class RuleBlock:
    name: Name
    lhs: Block
    rhs: Block
    span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class RuleRefine:
    """``rule NAME: SYMBOL => TARGET``: retype one node or edge symbol."""

    name: Name
    source: Name
    target: Name
    span: Span | None = field(default=None, compare=False, repr=False)


Item = (
    Pragma | GrammarDecl | StartDecl | MaxStepsDecl | SymbolDecl | TypeDecl | RuleBlock | RuleRefine
)


@dataclass(frozen=True)
class Module:
    """A whole file: its top-level items in source order."""

    items: tuple[Item, ...]
    path: str = field(default="<string>", compare=False)
