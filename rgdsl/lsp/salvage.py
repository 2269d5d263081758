"""The intact statements of a file that does not parse, at their original positions.

While a statement is being typed the file has a syntax error, but every other statement is
still fine, and hover, navigation, the outline and completion should keep working on them.
The text is cut into top-level statements (at the keywords that can only start one, the
parser's own first set), each is parsed alone, and the broken ones are blanked out with
spaces (newlines kept), so the rest parses with every span where it was.

Statement validity is remembered per statement text (:class:`ChunkCache`, one per server),
so after an edit only the statements that changed are parsed again.
"""

from __future__ import annotations

import re
from collections import OrderedDict
from dataclasses import dataclass, field
from functools import lru_cache

from lark import UnexpectedInput

from rgdsl.lang import ast
from rgdsl.lang.parse import get_parser, parse_text

__all__ = ["EXPECTS_NAME", "ChunkCache", "salvage", "statement_keywords", "statement_starts"]

_TOKEN = re.compile(r"#[^\n]*|[A-Za-z_][A-Za-z0-9_]*|->|=>|[{}\[\]:,]|[^\sA-Za-z_#]+")
#: after these a word is a name, even a statement keyword like `link`
EXPECTS_NAME = frozenset(
    {":", "=>", ",", "->", "from", "terminal", "as", "node", "edge", "start", "grammar", "rule"}
)


@lru_cache(maxsize=1)
def statement_keywords() -> frozenset[str]:
    """Keywords that can start a top-level statement: what the parser accepts first."""
    parser = get_parser()
    literal = {t.name: t.pattern.value for t in parser.terminals}
    return frozenset(literal[t] for t in parser.parse_interactive("").accepts() if t in literal)


def statement_starts(text: str) -> list[int]:
    """Offsets where top-level statements start (always including 0).

    ``link``/``joint`` start a statement only outside braces and where no name is expected
    (``terminal node link``, ``n: link``); ``node``/``edge`` right after ``terminal``
    continue it. Any other statement keyword starts one wherever it stands, so an unclosed
    brace cannot swallow the rest of the file.
    """
    starters = statement_keywords()
    starts = [0]
    depth = 0
    prev = ""
    for m in _TOKEN.finditer(text):
        tok = m.group()
        if tok[0] == "#":
            continue
        split = False
        if tok in starters:
            if tok in ("link", "joint"):
                split = depth == 0 and prev not in EXPECTS_NAME
            else:
                split = not (tok in ("node", "edge") and prev == "terminal")
        if split:
            depth = 0
            if m.start() > starts[-1]:
                starts.append(m.start())
        elif tok in ("{", "["):
            depth += 1
        elif tok in ("}", "]"):
            depth = max(0, depth - 1)
        prev = tok
    return starts


@dataclass
class ChunkCache:
    """Statement text → does it parse on its own (bounded, least recently used out)."""

    size: int = 4096
    known: OrderedDict[str, bool] = field(default_factory=OrderedDict)

    def parses(self, chunk: str) -> bool:
        if chunk in self.known:
            self.known.move_to_end(chunk)
            return self.known[chunk]
        try:
            get_parser().parse(chunk)
            ok = True
        except UnexpectedInput:
            ok = False
        self.known[chunk] = ok
        if len(self.known) > self.size:
            self.known.popitem(last=False)
        return ok


_NOT_NEWLINE = re.compile(r"[^\n]")


def salvage(text: str, *, path: str, cache: ChunkCache | None = None) -> ast.Module | None:
    """The syntax tree of ``text`` with its broken statements blanked out."""
    cache = cache or ChunkCache()
    starts = statement_starts(text)
    parts = []
    for begin, end in zip(starts, [*starts[1:], len(text)], strict=True):
        chunk = text[begin:end]
        parts.append(chunk if cache.parses(chunk) else _NOT_NEWLINE.sub(" ", chunk))
    module, _ = parse_text("".join(parts), path=path)
    return module
