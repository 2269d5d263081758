"""Reparse only the statements an edit changed.

A ``.rg`` file is a sequence of independent top-level statements (``start: item*``), so its
syntax tree is the concatenation of its statements' trees. Each statement
(:func:`~rgdsl.lang.statements.statement_starts`) is parsed on its own, once per text, and its
tree is moved to where it stands in the file; a keystroke then reparses one statement
instead of 2,000 lines. The tree equals the one the whole-file parse gives, spans included
(``tests/lsp/test_incremental.py`` checks this on every grammar of the test corpus).

Only a file whose statements all parse takes this path; any syntax error falls back to the
compiler's own whole-file parse, whose error recovery gives ``rgc check``'s diagnostics.

:func:`salvage` gives the tree of the statements that parse in a file that does not: while
a statement is being typed the rest is still fine, and hover, navigation, the outline and
completion keep working on it (each at its real place).
"""

from __future__ import annotations

import dataclasses
import threading
from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Any

from rgdsl.diag import Span
from rgdsl.lang import ast
from rgdsl.lang.parse import MAX_SOURCE_BYTES, parse_text
from rgdsl.lang.statements import statement_starts

__all__ = ["ParseCache", "parse_incremental", "salvage"]


def _shift(value: Any, dl: int, dc: int) -> Any:
    """``value`` with every span moved down ``dl`` lines (and ``dc`` columns on line 1)."""
    if isinstance(value, Span):
        end_line = value.end_line
        end_col = value.end_column
        return Span(
            value.path,
            value.line + dl,
            value.column + (dc if value.line == 1 else 0),
            None if end_line is None else end_line + dl,
            None if end_col is None or end_line is None else end_col + (dc if end_line == 1 else 0),
        )
    if isinstance(value, tuple):
        return tuple(_shift(v, dl, dc) for v in value)
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return type(value)(
            **{f.name: _shift(getattr(value, f.name), dl, dc) for f in dataclasses.fields(value)}
        )
    return value


@dataclass
class ParseCache:
    """Statement trees by text (parsed at line 1, column 1) and by text and place.

    The server's compiles run in a worker thread while requests are answered on the event
    loop, so the tables are guarded by a lock.
    """

    size: int = 8192
    lock: threading.Lock = field(default_factory=threading.Lock, repr=False)
    relative: OrderedDict[tuple[str, str], tuple[ast.Item, ...] | None] = field(
        default_factory=OrderedDict
    )
    placed: OrderedDict[tuple[str, str, int, int], tuple[ast.Item, ...]] = field(
        default_factory=OrderedDict
    )

    def _remember(self, table: OrderedDict[Any, Any], key: Any, value: Any) -> None:
        table[key] = value
        if len(table) > self.size:
            table.popitem(last=False)

    def items(self, chunk: str, path: str, line: int, column: int) -> tuple[ast.Item, ...] | None:
        with self.lock:
            return self._items(chunk, path, line, column)

    def _items(self, chunk: str, path: str, line: int, column: int) -> tuple[ast.Item, ...] | None:
        key = (path, chunk, line, column)
        if key in self.placed:
            self.placed.move_to_end(key)
            return self.placed[key]
        rkey = (path, chunk)
        if rkey in self.relative:
            rel = self.relative[rkey]
        else:
            module, _ = parse_text(chunk, path=path)
            rel = None if module is None else module.items
            self._remember(self.relative, rkey, rel)
        if rel is None:
            return None
        placed = rel if (line, column) == (1, 1) else _shift(rel, line - 1, column - 1)
        self._remember(self.placed, key, placed)
        return placed


def parse_incremental(
    text: str, *, path: str, cache: ParseCache, skip_broken: bool = False
) -> ast.Module | None:
    """The syntax tree of ``text`` from its statements, or ``None`` if one does not parse
    (with ``skip_broken``: the tree of the statements that do, see :mod:`rgdsl.lsp.salvage`)."""
    if len(text) > MAX_SOURCE_BYTES:
        return None
    starts = statement_starts(text)
    items: list[ast.Item] = []
    line, col, at = 1, 1, 0
    for begin, end in zip(starts, [*starts[1:], len(text)], strict=True):
        line += text.count("\n", at, begin)
        nl = text.rfind("\n", at, begin)
        col = begin - nl if nl >= 0 else col + (begin - at)
        at = begin
        chunk = text[begin:end]
        if not chunk.strip():
            continue
        got = cache.items(chunk, path, line, col)
        if got is None:
            if skip_broken:
                continue
            return None
        items.extend(got)
    return ast.Module(tuple(items), path=path)


def salvage(text: str, *, path: str, cache: ParseCache | None = None) -> ast.Module | None:
    """The syntax tree of the statements of ``text`` that parse, at their places."""
    return parse_incremental(text, path=path, cache=cache or ParseCache(), skip_broken=True)
