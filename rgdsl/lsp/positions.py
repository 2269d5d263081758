"""Positions: the compiler's 1-based code-point spans ↔ LSP's 0-based UTF-16 positions.

lark counts columns in code points from 1; LSP counts lines from 0 and characters in UTF-16
code units by default, or in UTF-8 bytes or code points when client and server agree on it
(Helix prefers UTF-8). Identifiers are ASCII, but a comment earlier on the same line can hold
any character, so the conversion goes through the line's text rather than assuming one unit
per character.
"""

from __future__ import annotations

import bisect
import re

from lsprotocol import types

from rgdsl.diag import Span

__all__ = ["LineIndex"]

_NEWLINE = re.compile("\n")


def _char_units(ch: str, encoding: str) -> int:
    if encoding == "utf-8":
        return len(ch.encode("utf-8"))
    if encoding == "utf-32":
        return 1
    return 2 if ord(ch) > 0xFFFF else 1


class LineIndex:
    """Line starts of one text, for converting between offsets, spans and LSP positions."""

    def __init__(self, text: str, encoding: str = "utf-16") -> None:
        self.text = text
        self.encoding = encoding
        self.starts = [0, *(m.end() for m in _NEWLINE.finditer(text))]

    def line_text(self, line0: int) -> str:
        if line0 < 0 or line0 >= len(self.starts):
            return ""
        end = self.starts[line0 + 1] - 1 if line0 + 1 < len(self.starts) else len(self.text)
        return self.text[self.starts[line0] : end]

    # ---- code-point offsets ------------------------------------------------------------
    def offset(self, line1: int, column1: int) -> int:
        """Offset of a 1-based (line, column), clamped to the text."""
        line0 = min(max(line1 - 1, 0), len(self.starts) - 1)
        return min(self.starts[line0] + max(column1 - 1, 0), len(self.text))

    def line_col(self, offset: int) -> tuple[int, int]:
        """1-based (line, column) of an offset."""
        line0 = bisect.bisect_right(self.starts, offset) - 1
        return line0 + 1, offset - self.starts[line0] + 1

    # ---- LSP positions -----------------------------------------------------------------
    def _units(self, text: str) -> int:
        if text.isascii() or self.encoding == "utf-32":
            return len(text)
        return sum(_char_units(ch, self.encoding) for ch in text)

    def position(self, line1: int, column1: int) -> types.Position:
        line0 = min(max(line1 - 1, 0), len(self.starts) - 1)
        prefix = self.line_text(line0)[: max(column1 - 1, 0)]
        return types.Position(line=line0, character=self._units(prefix))

    def position_at(self, offset: int) -> types.Position:
        return self.position(*self.line_col(offset))

    def offset_at(self, pos: types.Position) -> int:
        """Code-point offset of an LSP position (a character past the line's end clamps)."""
        line0 = min(max(pos.line, 0), len(self.starts) - 1)
        line = self.line_text(line0)
        if line.isascii():
            return self.starts[line0] + min(pos.character, len(line))
        units = 0
        for i, ch in enumerate(line):
            if units >= pos.character:
                return self.starts[line0] + i
            units += _char_units(ch, self.encoding)
        return self.starts[line0] + len(line)

    def line_column_at(self, pos: types.Position) -> tuple[int, int]:
        """1-based (line, column) of an LSP position."""
        return self.line_col(self.offset_at(pos))

    def range(self, span: Span | None) -> types.Range:
        """The LSP range of a span; a span without an end covers the word (or character) at it."""
        if span is None:
            start = types.Position(line=0, character=0)
            return types.Range(start=start, end=start)
        start = self.position(span.line, span.column)
        if span.end_line is not None and span.end_column is not None:
            return types.Range(start=start, end=self.position(span.end_line, span.end_column))
        line = self.line_text(span.line - 1)
        m = re.compile(r"[A-Za-z0-9_]+|\S").match(line, max(span.column - 1, 0))
        end_col = span.column + (len(m.group()) if m else 0)
        return types.Range(start=start, end=self.position(span.line, end_col))

    def span_offsets(self, span: Span) -> tuple[int, int]:
        """Code-point offsets ``[start, end)`` of a span that has an end."""
        start = self.offset(span.line, span.column)
        if span.end_line is None or span.end_column is None:
            return start, start
        return start, self.offset(span.end_line, span.end_column)
