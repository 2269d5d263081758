"""The canonical ``.rg`` formatter (``rgc fmt``): one layout, comments kept, meaning unchanged.

Layout: two-space indentation; one top-level statement per line; a component type or an
attribute block on one line when it fits in :data:`LINE_WIDTH` columns, else one attribute per
line with a trailing comma; a rule side with at most one statement inline (``lhs { robot:
robot }``), otherwise one statement per line; attributes in the order of the attribute tables
of ``docs/language.md``; ``", "`` between list items; at most one blank line kept where the
source had blank lines (none just inside braces). Number and unit spellings are kept as
written, so no value can change by reprinting.

Comments are not in the syntax tree; they are found in the text (there are no string literals,
so ``#`` always starts one) and re-attached by position: a comment on a line of its own goes
before the next printed line, indented like it; a comment after code stays at the end of the
printed line holding that code. A block that contains a comment is always printed expanded,
and its attributes keep their order, so each comment keeps its neighbour.

Safety: :func:`format_text` refuses input that does not compile, and checks every result:
the formatted text must compile to the same :attr:`~rgdsl.derive.grammar.Grammar.content_hash`,
keep every comment, and be a fixed point of the formatter; otherwise it raises instead of
returning text (nothing is ever written from a failed check).
"""

from __future__ import annotations

import bisect
import re
from dataclasses import dataclass

from rgdsl.diag import Diagnostic, GrammarError, RgError, Span
from rgdsl.lang import ast
from rgdsl.lang.values import EDGE_ONLY_ATTRS, JOINT_ATTRS, LINK_ATTRS

__all__ = ["INDENT", "LINE_WIDTH", "FormatterError", "format_module", "format_text"]

LINE_WIDTH = 100
INDENT = "  "
_COMMENT = re.compile(r"#[^\n]*")
_LINK_ORDER = list(LINK_ATTRS)
_JOINT_ORDER = [*JOINT_ATTRS, *EDGE_ONLY_ATTRS]


class FormatterError(RgError):
    """The formatter's own safety check failed (a bug): the input is left untouched."""


@dataclass
class _Line:
    depth: int
    text: str
    start: int
    end: int
    opens: bool = False
    closes: bool = False
    comment: bool = False


class _Printer:
    def __init__(self, text: str) -> None:
        self.text = text
        self.line_starts = [0] + [m.end() for m in re.finditer("\n", text)]
        self.comments = [(m.start(), m.group().rstrip()) for m in _COMMENT.finditer(text)]
        self.comment_offsets = [c[0] for c in self.comments]
        self.lines: list[_Line] = []

    # ---- positions -----------------------------------------------------------------------
    def off(self, span: Span | None, end: bool = False) -> int:
        if span is None:
            return 0
        line, col = (span.end_line, span.end_column) if end else (span.line, span.column)
        if line is None or col is None:
            line, col = span.line, span.column
        return self.line_starts[min(line, len(self.line_starts)) - 1] + col - 1

    def has_comment(self, span: Span | None) -> bool:
        if span is None:
            return False
        lo, hi = self.off(span), self.off(span, end=True)
        i = bisect.bisect_left(self.comment_offsets, lo)
        return i < len(self.comment_offsets) and self.comment_offsets[i] < hi

    def emit(self, depth: int, text: str, start: int, end: int, **flags: bool) -> None:
        self.lines.append(_Line(depth, text, start, end, **flags))

    # ---- values --------------------------------------------------------------------------
    @staticmethod
    def value(v: ast.Value) -> str:
        if isinstance(v, ast.Quantity):
            return v.text if v.unit is None else f"{v.text} {v.unit}"
        if isinstance(v, ast.Word):
            return v.text
        if isinstance(v, ast.Boolean):
            return "true" if v.value else "false"
        if isinstance(v, ast.Vector):
            return "[" + ", ".join(_Printer.value(q) for q in v.items) + "]"
        return f"{_Printer.value(v.angle)} about {_Printer.value(v.axis)}"

    def attr_items(self, block: ast.AttrBlock, order: list[str]) -> list[ast.Attr]:
        attrs = list(block.attrs)
        if self.has_comment(block.span):
            return attrs
        rank = {k: i for i, k in enumerate(order)}
        return sorted(attrs, key=lambda a: rank.get(a.key.text, len(order)))

    def attrs_inline(self, block: ast.AttrBlock, order: list[str]) -> str:
        items = self.attr_items(block, order)
        if not items:
            return "{ }"
        return "{ " + ", ".join(f"{a.key.text}: {self.value(a.value)}" for a in items) + " }"

    def with_attrs(
        self, depth: int, head: str, block: ast.AttrBlock | None, order: list[str], span: Span
    ) -> None:
        """``head`` followed by an attribute block: inline when it fits and has no comment."""
        start, end = self.off(span), self.off(span, end=True)
        if block is None:
            self.emit(depth, head, start, end)
            return
        inline = f"{head} {self.attrs_inline(block, order)}"
        fits = len(INDENT * depth) + len(inline) <= LINE_WIDTH
        if (fits and not self.has_comment(block.span)) or not block.attrs:
            self.emit(depth, inline, start, end)
            return
        self.emit(depth, head + " {", start, self.off(block.span), opens=True)
        for a in self.attr_items(block, order):
            self.emit(
                depth + 1,
                f"{a.key.text}: {self.value(a.value)},",
                self.off(a.span),
                self.off(a.span, end=True),
            )
        close = self.off(block.span, end=True) - 1
        self.emit(depth, "}", close, close + 1, closes=True)

    # ---- statements ----------------------------------------------------------------------
    def stmt_head(self, s: ast.NodeStmt | ast.EdgeStmt) -> str:
        if isinstance(s, ast.NodeStmt):
            return s.name.text + (f": {s.target.text}" if s.target else "")
        return f"{s.source.text} -> {s.target.text}" + (f": {s.label.text}" if s.label else "")

    def stmt_tail(self, s: ast.NodeStmt | ast.EdgeStmt) -> str:
        if isinstance(s, ast.NodeStmt):
            return ""
        return (" mirrored" if s.mirrored else "") + (f" as {s.alias.text}" if s.alias else "")

    def stmt_inline(self, s: ast.NodeStmt | ast.EdgeStmt) -> str:
        order = _LINK_ORDER if isinstance(s, ast.NodeStmt) else _JOINT_ORDER
        attrs = f" {self.attrs_inline(s.attrs, order)}" if s.attrs is not None else ""
        return self.stmt_head(s) + attrs + self.stmt_tail(s)

    def stmt(self, depth: int, s: ast.NodeStmt | ast.EdgeStmt) -> None:
        line = self.stmt_inline(s)
        start, end = self.off(s.span), self.off(s.span, end=True)
        tail = self.stmt_tail(s)
        needs_expand = (
            s.attrs is not None
            and s.attrs.attrs
            and (self.has_comment(s.attrs.span) or len(INDENT * depth) + len(line) > LINE_WIDTH)
        )
        if not needs_expand:
            self.emit(depth, line, start, end)
            return
        assert s.attrs is not None
        order = _LINK_ORDER if isinstance(s, ast.NodeStmt) else _JOINT_ORDER
        self.emit(depth, self.stmt_head(s) + " {", start, self.off(s.attrs.span), opens=True)
        for a in self.attr_items(s.attrs, order):
            self.emit(
                depth + 1,
                f"{a.key.text}: {self.value(a.value)},",
                self.off(a.span),
                self.off(a.span, end=True),
            )
        close = self.off(s.attrs.span, end=True) - 1
        self.emit(depth, "}" + tail, close, end, closes=True)

    def block(self, depth: int, b: ast.Block) -> None:
        start, end = self.off(b.span), self.off(b.span, end=True)
        if len(b.stmts) <= 1 and not self.has_comment(b.span):
            inner = f" {self.stmt_inline(b.stmts[0])} " if b.stmts else " "
            line = f"{b.side} {{{inner}}}"
            if len(INDENT * depth) + len(line) <= LINE_WIDTH:
                self.emit(depth, line, start, end)
                return
        self.emit(depth, f"{b.side} {{", start, start + 3, opens=True)
        for s in b.stmts:
            self.stmt(depth + 1, s)
        self.emit(depth, "}", end - 1, end, closes=True)

    # ---- items ---------------------------------------------------------------------------
    def item(self, it: ast.Item) -> None:
        span = it.span
        start, end = self.off(span), self.off(span, end=True)
        if isinstance(it, ast.Pragma):
            self.emit(0, f"rg {it.version}", start, end)
        elif isinstance(it, ast.GrammarDecl):
            self.emit(0, f"grammar {it.name.text}", start, end)
        elif isinstance(it, ast.StartDecl):
            self.emit(0, f"start {it.symbol.text}", start, end)
        elif isinstance(it, ast.MaxStepsDecl):
            self.emit(0, f"max_steps {it.text}", start, end)
        elif isinstance(it, ast.SymbolDecl):
            prefix = "terminal " if it.terminal else ""
            names = ", ".join(n.text for n in it.names)
            self.emit(0, f"{prefix}{it.kind} {names}", start, end)
        elif isinstance(it, ast.TypeDecl):
            head = f"{it.kind} {it.name.text}"
            head += f": {it.symbol.text}" if it.symbol else ""
            head += f" from {it.base.text}" if it.base else ""
            order = _LINK_ORDER if it.kind == "link" else _JOINT_ORDER
            assert span is not None
            self.with_attrs(0, head, it.attrs, order, span)
        elif isinstance(it, ast.RuleRefine):
            self.emit(0, f"rule {it.name.text}: {it.source.text} => {it.target.text}", start, end)
        elif isinstance(it, ast.RuleBlock):
            self.emit(0, f"rule {it.name.text} {{", start, self.off(it.name.span, True), opens=True)
            self.block(1, it.lhs)
            self.block(1, it.rhs)
            self.emit(0, "}", end - 1, end, closes=True)

    # ---- comments and blank lines --------------------------------------------------------
    def own_line(self, offset: int) -> bool:
        line_start = self.text.rfind("\n", 0, offset) + 1
        return not self.text[line_start:offset].strip()

    def merge(self) -> list[_Line]:
        out: list[_Line] = []
        pending = list(self.comments)
        pi = 0
        for line in self.lines:
            while pi < len(pending) and pending[pi][0] < line.start:
                offset, text = pending[pi]
                pi += 1
                if self.own_line(offset) or not out:
                    depth = line.depth + 1 if line.closes else line.depth
                    out.append(_Line(depth, text, offset, offset + len(text), comment=True))
                else:
                    target = next((x for x in reversed(out) if not x.comment), out[-1])
                    target.text += f"  {text}"
            out.append(line)
        for offset, text in pending[pi:]:
            if self.own_line(offset) or not out:
                out.append(_Line(0, text, offset, offset + len(text), comment=True))
            else:
                out[-1].text += f"  {text}"
        return out

    def render(self) -> str:
        lines = self.merge()
        parts: list[str] = []
        prev: _Line | None = None
        for line in lines:
            if prev is not None and not prev.opens and not line.closes:
                gap = self.text[prev.end : line.start] if prev.end <= line.start else ""
                if gap.count("\n") >= 2:
                    parts.append("")
            parts.append((INDENT * line.depth + line.text).rstrip())
            prev = line
        return "\n".join(parts) + "\n" if parts else ""


def format_module(module: ast.Module, text: str) -> str:
    """Reprint a parsed module; ``text`` is its source (for comments and blank lines)."""
    printer = _Printer(text)
    for it in module.items:
        printer.item(it)
    return printer.render()


def _compile_or_raise(text: str, path: str) -> tuple[ast.Module, str]:
    from rgdsl.lang.compile import compile_source, raise_for
    from rgdsl.lang.parse import parse_text

    grammar, diags = compile_source(text, path=path)
    module, _ = parse_text(text, path=path)
    if grammar is None or module is None:
        errors: list[Diagnostic] = [d for d in diags if d.is_error]
        try:
            raise_for(path, errors)
        except GrammarError as err:
            raise GrammarError(
                f"{path}: not formatted: the file has errors ({err})", err.diagnostics
            ) from None
    return module, grammar.content_hash  # type: ignore[union-attr]


def format_text(text: str, *, path: str = "<string>") -> str:
    """Formatted ``text``; raises :class:`GrammarError` if it does not compile and
    :class:`FormatterError` if the safety check fails (see the module docstring)."""
    module, before = _compile_or_raise(text, path)
    out = format_module(module, text)
    module2, after = _compile_or_raise(out, path)
    if after != before:
        raise FormatterError(
            f"{path}: internal formatter error: the formatted grammar would compile differently "
            f"(content hash {before[:12]} -> {after[:12]}); the file was left unchanged"
        )
    old = [c for _, c in _Printer(text).comments]
    new = [c for _, c in _Printer(out).comments]
    if sorted(old) != sorted(new) and " ".join(old).split() != " ".join(new).split():
        raise FormatterError(f"{path}: internal formatter error: comments would be lost")
    again = format_module(module2, out)
    if again != out:
        raise FormatterError(
            f"{path}: internal formatter error: formatting is not stable on this file; "
            "the file was left unchanged"
        )
    return out
