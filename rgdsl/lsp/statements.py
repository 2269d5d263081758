"""Where the top-level statements of a ``.rg`` text start, read from its tokens.

The cut points are the keywords that can only start a statement (the parser's own first set,
so the list is never written by hand), with the two exceptions the language has: ``link``
and ``joint`` are names where a name is expected, and ``node``/``edge`` continue a
``terminal`` declaration. The incremental parse, the salvage of broken files and completion
all cut the text here.
"""

from __future__ import annotations

import re

from rgdsl.lang.syntax import statement_keywords

__all__ = ["EXPECTS_NAME", "statement_starts"]

_TOKEN = re.compile(r"#[^\n]*|[A-Za-z_][A-Za-z0-9_]*|->|=>|[{}\[\]:,]|[^\sA-Za-z_#]+")
#: after these a word is a name, even a statement keyword like `link`
EXPECTS_NAME = frozenset(
    {":", "=>", ",", "->", "from", "terminal", "as", "node", "edge", "start", "grammar", "rule"}
)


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
