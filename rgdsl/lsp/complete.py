"""Completion at the cursor: keywords, names, attribute names and values (with units).

Files being typed rarely parse, so the context is read from the text before the cursor:

- *keywords* come from the LALR parser itself: the current top-level statement, up to the
  word being typed, is fed to lark's interactive parser and every keyword terminal it would
  accept next is offered (so ``mirrored``/``as`` after an edge's type, ``lhs`` after ``rule
  r {``, ``terminal``/``rule``/... between statements). Nothing here lists keywords by hand.
- *names* depend on the position: after ``start`` the nonterminal node symbols, after
  ``from`` types of the statement's kind, after ``link T:`` terminal node symbols, after
  ``n:`` in a rule node symbols (and, on the right, link types), after ``a -> b:`` edge
  symbols and joint types, after ``->`` the rule's node names.
- inside ``{ ... }``: the attributes the block takes (those not yet given), and after
  ``key:`` its valid values (enum words, ``true``/``false``, an example with its unit), or
  after a number the units of that attribute's dimension.

Names come from the file's intact statements (:func:`rgdsl.lsp.incremental.salvage`) and
the rule's node names from its tokens, so completion keeps working while the current
statement is broken.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from lark import UnexpectedInput
from lsprotocol import types

from rgdsl.lang.statements import EXPECTS_NAME
from rgdsl.lang.syntax import get_parser, keyword_terminals, statement_keywords
from rgdsl.lang.values import EDGE_ONLY_ATTRS, JOINT_ATTRS, LINK_ATTRS, AttrSpec, units_of
from rgdsl.lsp.describe import attr_schema, spec_text
from rgdsl.lsp.index import Index

__all__ = ["complete"]

_TOKEN = re.compile(
    r"#[^\n]*|[A-Za-z_][A-Za-z0-9_]*|->|=>|[{}\[\]:,]|[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|\S"
)
_WORD_END = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


@dataclass(frozen=True)
class _Tok:
    text: str
    start: int


@dataclass
class _Frame:
    """An open ``{``: what it belongs to."""

    owner: str  # link, joint, rule, lhs, rhs, node, edge
    start: int  # offset just after the brace
    side: str = ""  # lhs/rhs for node and edge blocks


def _tokens(text: str) -> list[_Tok]:
    return [_Tok(m.group(), m.start()) for m in _TOKEN.finditer(text) if m.group()[0] != "#"]


def _scan(toks: list[_Tok]) -> tuple[list[_Frame], int, str | None]:
    """Open blocks at the end of ``toks``, the index where the current top-level statement
    starts, and the rule it is in (if any)."""
    stack: list[_Frame] = []
    stmt_start = 0
    starters = statement_keywords()
    rule_name = None
    for i, tok in enumerate(toks):
        t = tok.text
        prev = toks[i - 1].text if i else ""
        if not stack and t in starters and not (t in ("node", "edge") and prev == "terminal"):
            if not (t in ("link", "joint") and prev in EXPECTS_NAME):
                stmt_start = i
                rule_name = None
                if t == "rule" and i + 1 < len(toks):
                    rule_name = toks[i + 1].text
        elif t in starters and t not in ("link", "joint") and stack:
            # a statement keyword inside braces: the block was left unclosed
            stack.clear()
            stmt_start = i
            rule_name = toks[i + 1].text if t == "rule" and i + 1 < len(toks) else None
        if t == "{":
            stack.append(_frame_for(toks, i, stack, stmt_start))
        elif t == "}" and stack:
            stack.pop()
    return stack, stmt_start, rule_name


def _frame_for(toks: list[_Tok], i: int, stack: list[_Frame], stmt_start: int) -> _Frame:
    after = toks[i].start + 1
    if not stack:
        head = toks[stmt_start].text
        return _Frame(head if head in ("link", "joint") else "rule", after)
    top = stack[-1]
    prev = toks[i - 1].text if i else ""
    if top.owner == "rule":
        return _Frame(prev if prev in ("lhs", "rhs") else "rule", after)
    if top.owner in ("lhs", "rhs"):
        j = i - 1
        while j >= 0 and toks[j].start >= top.start and toks[j].text != "->":
            if toks[j].text in ("{", "}"):
                break
            j -= 1
        is_edge = j >= 0 and toks[j].text == "->" and _same_statement(toks, j, i)
        return _Frame("edge" if is_edge else "node", after, top.owner)
    return _Frame(top.owner, after, top.side)


def _same_statement(toks: list[_Tok], j: int, i: int) -> bool:
    """Is the ``->`` at ``j`` part of the statement whose ``{`` is at ``i``?"""
    # `a -> b: T {`  or `a -> b {`: at most NAME [: NAME] between
    between = [t.text for t in toks[j + 1 : i]]
    return len(between) in (1, 3) and (len(between) == 1 or between[1] == ":")


def _item(
    label: str, kind: types.CompletionItemKind, detail: str = "", **kw: object
) -> types.CompletionItem:
    return types.CompletionItem(label=label, kind=kind, detail=detail or None, **kw)  # type: ignore[arg-type]


def _keywords(text: str, toks: list[_Tok], stmt_start: int, word_start: int) -> list[str]:
    """Keywords the parser accepts at ``word_start``, given the current statement."""
    begin = toks[stmt_start].start if toks else 0
    prefix = text[begin:word_start]
    try:
        ip = get_parser().parse_interactive(prefix)
        ip.exhaust_lexer()
        accepts = ip.accepts()
    except UnexpectedInput:
        if prefix.strip():
            return []
        accepts = get_parser().parse_interactive("").accepts()
    kw = keyword_terminals()
    words = {kw[t] for t in accepts if t in kw}
    if "$END" in accepts or not prefix.strip():
        words |= statement_keywords()  # the statement may be complete: a new one can start
    return sorted(words)


def _symbols(
    index: Index | None, kind: str | None, terminal: bool | None
) -> list[types.CompletionItem]:
    if index is None:
        return []
    out = []
    for s in index.symbols.values():
        if (kind is None or s.kind == kind) and (terminal is None or s.terminal == terminal):
            what = f"{'terminal' if s.terminal else 'nonterminal'} {s.kind} symbol"
            out.append(_item(s.name, types.CompletionItemKind.EnumMember, what))
    return out


def _types(index: Index | None, kind: str | None) -> list[types.CompletionItem]:
    if index is None:
        return []
    return [
        _item(t.name, types.CompletionItemKind.Class, f"{t.kind} type")
        for t in index.types.values()
        if kind is None or t.kind == kind
    ]


def _attr_items(owner: str, given: set[str]) -> list[types.CompletionItem]:
    schema: dict[str, AttrSpec] = attr_schema(owner)
    if owner == "edge":
        schema = {**JOINT_ATTRS, **EDGE_ONLY_ATTRS}
    elif owner == "node":
        schema = LINK_ATTRS
    return [
        _item(
            name,
            types.CompletionItemKind.Property,
            spec_text(name, spec),
            insert_text=f"{name}: ",
        )
        for name, spec in schema.items()
        if name not in given
    ]


_EXAMPLES = {
    "vec3": "[0, 0, 1]",
    "color": "[0.5, 0.5, 0.5]",
    "rotation": "90 deg about [0, 1, 0]",
    "angle_pair": "[-90 deg, 90 deg]",
}
_DEFAULT_NUMBER = {"length": "0.1", "angle": "90", "linear_density": "1", "torque": "1"}


def _value_items(key: str, owner: str, after_number: bool) -> list[types.CompletionItem]:
    spec = attr_schema("edge" if owner == "edge" else owner).get(key)
    if spec is None and owner == "edge":
        spec = EDGE_ONLY_ATTRS.get(key)
    if spec is None:
        return []
    unit_kind = types.CompletionItemKind.Unit
    value_kind = types.CompletionItemKind.Value
    if spec.kind == "number" and spec.dimension:
        units = units_of(spec.dimension)
        if after_number:
            return [_item(u, unit_kind, spec_text(key, spec)) for u in units]
        number = _DEFAULT_NUMBER[spec.dimension]
        return [_item(f"{number} {u}", value_kind, spec_text(key, spec)) for u in units]
    if after_number:
        return []
    if spec.kind == "enum":
        return [
            _item(c, types.CompletionItemKind.EnumMember, spec_text(key, spec))
            for c in spec.choices
        ]
    if spec.kind == "bool":
        return [
            _item(w, types.CompletionItemKind.Keyword, "true or false") for w in ("true", "false")
        ]
    if spec.kind in _EXAMPLES:
        return [_item(_EXAMPLES[spec.kind], value_kind, spec_text(key, spec))]
    return [_item("1", value_kind, spec_text(key, spec))]


def _rule_nodes(toks: list[_Tok], stmt_start: int) -> list[str]:
    """Node names written so far in the rule being edited (read from its tokens, since the
    rule under the cursor rarely parses)."""
    names: dict[str, None] = {}
    depth = 0
    words = statement_keywords() | set(keyword_terminals().values())
    for i in range(stmt_start, len(toks)):
        t = toks[i].text
        if t == "{":
            depth += 1
        elif t == "}":
            depth -= 1
        prev = toks[i - 1].text if i > stmt_start else ""
        if (
            depth == 2
            and re.fullmatch(r"[A-Za-z_]\w*", t)
            and t not in words
            and prev not in (":", "as")
        ):
            names.setdefault(t)
    return list(names)


def complete(text: str, offset: int, index: Index | None) -> list[types.CompletionItem]:
    """Completion items for the cursor at ``offset`` of ``text``."""
    before = text[:offset]
    word = _WORD_END.search(before)
    word_start = offset - (len(word.group()) if word else 0)
    if "#" in before[before.rfind("\n") + 1 :]:
        return []  # inside a comment (there are no strings, so '#' always starts one)
    toks = _tokens(text[:word_start])
    stack, stmt_start, rule_name = _scan(toks)
    prev = toks[-1].text if toks else ""
    prev2 = toks[-2].text if len(toks) > 1 else ""

    if stack and stack[-1].owner in ("link", "joint", "node", "edge"):
        frame = stack[-1]
        inner = [t for t in toks if t.start >= frame.start]
        # the current item: tokens since the last ',' or '{' at this level
        depth, cur = 0, []
        for t in inner:
            if t.text == "[":
                depth += 1
            elif t.text == "]":
                depth -= 1
            if t.text == "," and depth == 0:
                cur = []
            else:
                cur.append(t)
        given = {inner[k].text for k in range(len(inner) - 1) if inner[k + 1].text == ":"}
        if not cur:
            return _attr_items(frame.owner, given)
        if len(cur) >= 2 and cur[1].text == ":":
            value = [t.text for t in cur[2:]]
            after_number = bool(value) and re.fullmatch(r"[+-]?[\d.].*", value[-1]) is not None
            if value and not after_number:
                return []
            return _value_items(cur[0].text, frame.owner, after_number)
        return []

    keywords = [
        _item(k, types.CompletionItemKind.Keyword)
        for k in _keywords(text, toks, stmt_start, word_start)
    ]
    if stack and stack[-1].owner in ("lhs", "rhs"):
        side = stack[-1].owner
        # the current graph statement, if it has begun
        if prev == ":":
            is_edge = len(toks) >= 4 and toks[-3].text == "->"
            kind = "edge" if is_edge else "node"
            items = _symbols(index, kind, None)
            if side == "rhs":
                items += _types(index, "joint" if is_edge else "link")
            return items
        locals_ = _rule_nodes(toks, stmt_start)
        if prev == "as":
            names = (
                [] if index is None or rule_name is None else index.names_in(rule_name, "edge_name")
            )
            return [_item(n, types.CompletionItemKind.Reference, "edge name") for n in names]
        node_items = [
            _item(n, types.CompletionItemKind.Variable, f"node of rule {rule_name}")
            for n in locals_
        ]
        if prev == "->":
            return node_items
        return node_items + keywords
    if stack and stack[-1].owner == "rule":
        return keywords

    # top level
    head = toks[stmt_start].text if toks else ""
    if prev == "start":
        return _symbols(index, "node", False)
    if prev == "from":
        return _types(index, head if head in ("link", "joint") else None)
    if prev == ":" and head in ("link", "joint"):
        return _symbols(index, "node" if head == "link" else "edge", True)
    if head == "rule" and prev == ":":
        return _symbols(index, None, False)
    if head == "rule" and prev == "=>" and index is not None:
        source = index.symbols.get(prev2)
        kind = source.kind if source else None
        items = _symbols(index, kind, None)
        items += _types(index, None if kind is None else ("link" if kind == "node" else "joint"))
        return items
    if prev in ("grammar", "rule", "node", "edge") or (
        head in ("link", "joint") and len(toks) - stmt_start == 1
    ):
        return []  # a new name is being written
    return keywords
