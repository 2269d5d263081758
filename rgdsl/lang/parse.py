"""Text → syntax tree (:mod:`rgdsl.lang.ast`), reporting every independent syntax error.

The grammar (``rg.lark``, package data) is LALR(1) with lark's contextual lexer, so a whole
file parses in one pass and the parser object is built once per process
(:func:`rgdsl.lang.syntax.get_parser`; its tables are cached in a private per-user directory,
:mod:`rgdsl.lang.parser_cache`). The syntax tree is built while parsing (lark's tree-less mode,
an embedded transformer); each node's span is computed from its tokens.

Error recovery
--------------
A valid file is parsed in one go. When that fails, the file is cut into *chunks* at the
keywords that can only start a top-level statement (``rule``, ``node``, ``link`` at brace
depth 0, ...; :func:`rgdsl.lang.statements.statement_starts`, the splitter the language
server uses too) and each chunk is parsed on its own, so each broken statement reports its own
first error and a broken rule cannot hide the errors of the rules after it. A chunk that ends
in the middle of a statement is reported at the keyword that cut it ("the previous statement
is unfinished"). Positions are mapped back to the whole file; lark's end-of-input errors
(line ``-1``) are mapped to the end of the file or chunk.
"""

from __future__ import annotations

import threading
from functools import lru_cache
from typing import Any

from lark import Lark, Token, Transformer, UnexpectedInput

from rgdsl.diag import Diagnostic, Severity, Span
from rgdsl.lang import ast
from rgdsl.lang.parser_cache import open_parser
from rgdsl.lang.statements import TOKEN, statement_starts
from rgdsl.lang.syntax import PARSER_OPTIONS, get_parser
from rgdsl.lang.syntax_errors import describe_syntax_error

__all__ = [
    "MAX_SOURCE_BYTES",
    "MAX_SYNTAX_ERRORS",
    "decode_source",
    "parse_text",
]

#: Files larger than this are refused (RG111): no grammar is anywhere near it, and it bounds
#: the time a hostile input can take.
MAX_SOURCE_BYTES = 2 * 1024 * 1024
#: Syntax errors reported per file before giving up (RG112).
MAX_SYNTAX_ERRORS = 50


@lru_cache(maxsize=1)
def _ast_parser() -> tuple[Lark, _ToAst]:
    """A twin parser that builds the syntax tree directly while parsing (no lark tree)."""
    transformer = _ToAst("<string>")
    # lark cannot pass rule positions to an embedded transformer; _ToAst derives every span
    # from its tokens instead, so position propagation would only cost time (~40%).
    options = {**PARSER_OPTIONS, "propagate_positions": False}
    parser = open_parser("rgdsl.lang", "rg.lark", transformer=transformer, **options)
    return parser, transformer


_AST_LOCK = threading.Lock()


def decode_source(
    data: bytes, path: str, *, limit: int = MAX_SOURCE_BYTES, kind: str = ".rg"
) -> tuple[str | None, list[Diagnostic]]:
    """Bytes of a file → text, or an RG110/RG111 diagnostic when it is not usable text.

    ``limit`` and ``kind`` let the DOT importer refuse its own files the same way.
    """
    if len(data) > limit:
        return None, [
            Diagnostic(
                "RG111",
                Severity.ERROR,
                f"the file is too large: {len(data):,} bytes, above the limit of {limit:,} "
                f"bytes ({limit / 2**20:g} MiB) for a {kind} file",
                Span(path, 1, 1),
                help="a grammar is a few kilobytes; is this the right file?",
            )
        ]
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as err:
        line = data.count(b"\n", 0, err.start) + 1
        line_start = data.rfind(b"\n", 0, err.start) + 1
        col = len(data[line_start : err.start].decode("utf-8", "replace")) + 1
        return None, [
            Diagnostic(
                "RG110",
                Severity.ERROR,
                f"file is not valid UTF-8 text (byte 0x{data[err.start]:02x} at offset "
                f"{err.start})",
                Span(path, line, col),
                help=f"save the file as UTF-8; {kind} files are plain text",
            )
        ]
    return text.removeprefix("\ufeff"), []


def parse_text(text: str, *, path: str = "<string>") -> tuple[ast.Module | None, list[Diagnostic]]:
    """Parse ``text``; returns the module, or ``None`` and one diagnostic per broken statement."""
    if len(text) > MAX_SOURCE_BYTES:
        return decode_source(text.encode("utf-8", "replace"), path)  # type: ignore[return-value]
    parser, transformer = _ast_parser()
    try:
        with _AST_LOCK:
            transformer.path = path
            module = parser.parse(text)
    except UnexpectedInput:
        return None, _collect_errors(text, path)
    return module, []


# --------------------------------------------------------------------------------------------
# Syntax tree construction
# --------------------------------------------------------------------------------------------


def _tok_span(path: str, tok: Token) -> Span:
    return Span(path, tok.line or 1, tok.column or 1, tok.end_line, tok.end_column)


def _flat(children: Any) -> Any:
    """(line, col, end_line, end_col) of every positioned leaf, in order."""
    for c in children:
        if c is None:
            continue
        if isinstance(c, Token):
            yield (c.line, c.column, c.end_line, c.end_column)
        elif isinstance(c, (list, tuple)):
            yield from _flat(c)
        elif isinstance(c, Span):
            yield (c.line, c.column, c.end_line, c.end_column)
        else:
            span = getattr(c, "span", None)
            if span is not None:
                yield (span.line, span.column, span.end_line, span.end_column)


class _ToAst(Transformer):
    """lark tree → :mod:`rgdsl.lang.ast`; one method per grammar rule.

    It runs inside the LALR parser (lark's tree-less mode), where rule positions are not
    available, so each node's span is computed from its children's (tokens or nodes).
    """

    def __init__(self, path: str) -> None:
        super().__init__()
        self.path = path

    def _name(self, tok: Token | None) -> ast.Name | None:
        return None if tok is None else ast.Name(str(tok), _tok_span(self.path, tok))

    def _sp(self, children: list[Any]) -> Span | None:
        first = last = None
        for c in _flat(children):
            if first is None:
                first = c
            last = c
        if first is None or last is None:
            return None
        return Span(self.path, first[0], first[1], last[2], last[3])

    def start(self, items: list[Any]) -> ast.Module:
        return ast.Module(tuple(items), path=self.path)

    def pragma(self, c: list[Any]) -> ast.Pragma:
        return ast.Pragma(str(c[1]), self._sp(c))

    def grammar_decl(self, c: list[Any]) -> ast.GrammarDecl:
        return ast.GrammarDecl(self._name(c[1]), self._sp(c))

    def start_decl(self, c: list[Any]) -> ast.StartDecl:
        return ast.StartDecl(self._name(c[1]), self._sp(c))

    def max_steps_decl(self, c: list[Any]) -> ast.MaxStepsDecl:
        return ast.MaxStepsDecl(str(c[1]), self._sp(c))

    def name_list(self, c: list[Any]) -> tuple[ast.Name, ...]:
        return tuple(self._name(t) for t in c if t.type == "NAME")

    def symbol_decl(self, c: list[Any]) -> ast.SymbolDecl:
        return ast.SymbolDecl(str(c[0]), False, c[1], self._sp(c))

    def terminal_decl(self, c: list[Any]) -> ast.SymbolDecl:
        return ast.SymbolDecl(str(c[1]), True, c[2], self._sp(c))

    def _type(self, kind: str, c: list[Any]) -> ast.TypeDecl:
        # LINK NAME [COLON NAME] [FROM NAME] attr_block
        _, name, _, symbol, _, base, attrs = c
        return ast.TypeDecl(
            kind, self._name(name), self._name(symbol), self._name(base), attrs, self._sp(c)
        )

    def link_type(self, c: list[Any]) -> ast.TypeDecl:
        return self._type("link", c)

    def joint_type(self, c: list[Any]) -> ast.TypeDecl:
        return self._type("joint", c)

    def attr_block(self, c: list[Any]) -> ast.AttrBlock:
        return ast.AttrBlock(tuple(a for a in c if isinstance(a, ast.Attr)), self._sp(c))

    def attr(self, c: list[Any]) -> ast.Attr:
        return ast.Attr(self._name(c[0]), c[2], self._sp(c))

    def quantity(self, c: list[Any]) -> ast.Quantity:
        number, unit = c
        text, unit_span = (None, None) if unit is None else unit
        return ast.Quantity(str(number), text, self._sp(c), unit_span)

    def unit(self, c: list[Any]) -> tuple[str, Span | None]:
        return "".join(str(t) for t in c if t is not None), self._sp(c)

    def word(self, c: list[Any]) -> ast.Word:
        return ast.Word(str(c[0]), self._sp(c))

    def boolean(self, c: list[Any]) -> ast.Boolean:
        return ast.Boolean(c[0].type == "TRUE", self._sp(c))

    def vector(self, c: list[Any]) -> ast.Vector:
        return ast.Vector(tuple(q for q in c if isinstance(q, ast.Quantity)), self._sp(c))

    def rotation(self, c: list[Any]) -> ast.Rotation:
        return ast.Rotation(c[0], c[2], self._sp(c))

    def rule_block(self, c: list[Any]) -> ast.RuleBlock:
        return ast.RuleBlock(self._name(c[1]), c[3], c[4], self._sp(c))

    def rule_refine(self, c: list[Any]) -> ast.RuleRefine:
        return ast.RuleRefine(self._name(c[1]), self._name(c[3]), self._name(c[5]), self._sp(c))

    def _block(self, side: str, c: list[Any]) -> ast.Block:
        stmts = tuple(s for s in c if isinstance(s, (ast.NodeStmt, ast.EdgeStmt)))
        return ast.Block(side, stmts, self._sp(c))

    def lhs_block(self, c: list[Any]) -> ast.Block:
        return self._block("lhs", c)

    def rhs_block(self, c: list[Any]) -> ast.Block:
        return self._block("rhs", c)

    def node_stmt(self, c: list[Any]) -> ast.NodeStmt:
        name, _, target, attrs = c
        return ast.NodeStmt(self._name(name), self._name(target), attrs, self._sp(c))

    def edge_stmt(self, c: list[Any]) -> ast.EdgeStmt:
        source, _, target, _, label, attrs, mirrored, _, alias = c
        return ast.EdgeStmt(
            self._name(source),
            self._name(target),
            self._name(label),
            attrs,
            mirrored is not None,
            self._name(alias),
            self._sp(c),
        )


# --------------------------------------------------------------------------------------------
# Multi-error recovery
# --------------------------------------------------------------------------------------------


def _ends_unfinished(err: UnexpectedInput) -> bool:
    """Did parsing stop at the end of the chunk (an unfinished statement)?"""
    return err.__class__.__name__ == "UnexpectedEOF" or (
        getattr(getattr(err, "token", None), "type", None) == "$END"
    )


@lru_cache(maxsize=4096)
def _chunk_error(chunk: str) -> UnexpectedInput | None:
    """The error of parsing one chunk on its own (``None`` if it parses).

    Memoised by text: the language server re-checks a file on every edit, and all its
    statements but the edited one are unchanged.
    """
    try:
        get_parser().parse(chunk)
    except UnexpectedInput as err:
        return err
    return None


def _collect_errors(text: str, path: str) -> list[Diagnostic]:
    """One diagnostic per chunk that fails to parse (see the module docstring)."""
    parser = get_parser()
    starts = statement_starts(text)
    bounds = list(zip(starts, [*starts[1:], len(text)], strict=True))
    diags: list[Diagnostic] = []
    line0, col0, at = 1, 1, 0
    previous_unfinished = False
    for index, (begin, end) in enumerate(bounds):
        # Track the (line, column) of `begin` incrementally: O(len(text)) overall.
        line0 += text.count("\n", at, begin)
        nl = text.rfind("\n", at, begin)
        col0 = begin - nl if nl >= 0 else col0 + (begin - at)
        at = begin
        chunk = text[begin:end]
        soft = text.startswith(("link", "joint"), begin)
        err = _chunk_error(chunk)
        if err is not None:
            if soft and previous_unfinished:
                # `rule r: a link` cuts before `link`; its own error would only repeat that one.
                previous_unfinished = _ends_unfinished(err)
                continue
            previous_unfinished = _ends_unfinished(err)
            next_word = None
            if index + 1 < len(bounds):
                m = TOKEN.match(text, end)
                next_word = m.group() if m else None
            diags.append(
                describe_syntax_error(
                    err, chunk, path=path, line0=line0, col0=col0, cut_by=next_word
                )
            )
            if len(diags) >= MAX_SYNTAX_ERRORS:
                last = diags[-1].span
                diags.append(
                    Diagnostic(
                        "RG112",
                        Severity.NOTE,
                        f"too many syntax errors; stopped after {MAX_SYNTAX_ERRORS}",
                        last,
                    )
                )
                break
        else:
            previous_unfinished = False
    if not diags:  # the whole file failed but no chunk did: report the whole-file error
        try:
            parser.parse(text)
        except UnexpectedInput as err:
            diags.append(describe_syntax_error(err, text, path=path, line0=1, col0=1))
    return diags
