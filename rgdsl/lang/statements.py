"""Where the top-level statements of a ``.rg`` text start, read from its tokens.

One splitter for everything that cuts a file into statements: the parser's error recovery
(each broken statement reports its own error), the language server's incremental parse, the
salvage of broken files and completion. The cut points are the keywords that can only start
a statement (the parser's own first set, :func:`rgdsl.lang.syntax.statement_keywords`, so
the list is never written by hand), with the two exceptions the language has: ``link`` and
``joint`` are names where a name is expected, and ``node``/``edge`` continue a ``terminal``
declaration.
"""

from __future__ import annotations

import re

from rgdsl.lang.syntax import contextual_keywords, statement_keywords

__all__ = ["EXPECTS_NAME", "TOKEN", "statement_starts"]

#: the tokens of a ``.rg`` text, coarsely (comments, words, arrows, brackets, punctuation)
TOKEN = re.compile(r"#[^\n]*|[A-Za-z_][A-Za-z0-9_]*|->|=>|[{}\[\]:,]|[^\sA-Za-z_#]+")
#: after these a word is a name, even a contextual keyword (``terminal node link``, ``n: link``)
EXPECTS_NAME = frozenset(
    {":", "=>", ",", "->", "from", "terminal", "as", "node", "edge", "start", "grammar", "rule"}
)


def statement_starts(text: str) -> list[int]:
    """Offsets where top-level statements start (always including 0).

    ``link``/``joint`` start a statement only outside braces and where no name is expected
    (``terminal node link``, ``n: link``, and the type's own name in ``link link {}``);
    ``node``/``edge`` right after ``terminal`` continue it. Any other statement keyword starts
    one wherever it stands, so an unclosed brace cannot swallow the rest of the file.
    """
    starters = statement_keywords()
    contextual = contextual_keywords()
    starts = [0]
    depth = 0
    prev = ""
    expects_name = False  # does the previous token call for a name (so `link` is a name)?
    for m in TOKEN.finditer(text):
        tok = m.group()
        if tok[0] == "#":
            continue
        split = False
        if tok in contextual:
            split = depth == 0 and not expects_name
        elif tok in starters:
            split = not (tok in ("node", "edge") and prev == "terminal")
        expects_name = tok in EXPECTS_NAME or (tok in contextual and split)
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
