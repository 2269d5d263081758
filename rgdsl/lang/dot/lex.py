"""The DOT lexer, kept apart so the parser sees only tokens that carry their own positions.

Every later stage reports problems at a token's ``path:line:col``; the positions are worked out
once here. :func:`diag` lives here too, as the lowest module that reports anything.
"""

from __future__ import annotations

import bisect
import re
from dataclasses import dataclass

from rgdsl.diag import Diagnostic, Severity, Span

__all__ = ["Tok", "diag", "lex", "quoted"]


def quoted(text: str, limit: int = 40) -> str:
    """``text`` in quotes for a message; a 5,000-character value is not repeated in full."""
    if len(text) > limit:
        text = f"{text[: limit - 10]}...{text[-5:]}"
    return repr(text)


def diag(
    code: str,
    message: str,
    span: Span | None,
    help: str | None = None,
    *,
    severity: Severity = Severity.ERROR,
) -> Diagnostic:
    return Diagnostic(code, severity, message, span, help)


_KEYWORDS = {"graph", "digraph", "strict", "node", "edge", "subgraph"}
_TOKEN_RE = re.compile(
    r"""
    (?P<ws>[ \t\r\n\f\v]+)
  | (?P<lcomment>(//|\#)[^\n]*)
  | (?P<bcomment>/\*.*?\*/)
  | (?P<bcomment_open>/\*)
  | (?P<edgeop>->|--)
  | (?P<num>-?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?))
  | (?P<ident>[A-Za-z_\x80-\uffff][A-Za-z_0-9\x80-\uffff]*)
  | (?P<string>"(?:\\.|[^"\\])*")
  | (?P<string_open>")
  | (?P<punct>[{}\[\];,=])
  | (?P<unsupported>[:<+])
    """,
    re.VERBOSE | re.DOTALL,
)


@dataclass(frozen=True)
class Tok:
    kind: str  # "id", "kw", "edgeop", "punct", "eof"
    text: str  # for "id": the unquoted value; for "kw": lower-case keyword
    line: int
    col: int
    end_line: int
    end_col: int


class _Lines:
    """Offset → 1-based (line, column), by bisecting the offsets where lines start."""

    def __init__(self, text: str) -> None:
        self.starts = [0, *(m.end() for m in re.finditer("\n", text))]

    def at(self, offset: int) -> tuple[int, int]:
        i = bisect.bisect_right(self.starts, offset) - 1
        return i + 1, offset - self.starts[i] + 1


def lex(text: str, path: str, diags: list[Diagnostic]) -> list[Tok]:
    """Tokenise ``text``; unlexable characters become RG150/RG151 diagnostics and are skipped."""
    toks: list[Tok] = []
    lines = _Lines(text)
    pos, end = 0, len(text)
    match = _TOKEN_RE.match
    while pos < end:
        m = match(text, pos)
        if m is None:
            line, col = lines.at(pos)
            diags.append(
                diag("RG150", f"unexpected character {text[pos]!r}", Span(path, line, col))
            )
            pos += 1
            continue
        kind = m.lastgroup
        pos = m.end()
        if kind in ("ws", "lcomment", "bcomment"):
            continue
        value = m.group()
        line, col = lines.at(m.start())
        end_line, end_col = lines.at(pos)
        if kind == "bcomment_open":
            here = Span(path, line, col, end_line, end_col)
            diags.append(diag("RG150", "unterminated /* comment", here, "close it with */"))
            break
        if kind == "string_open":
            here = Span(path, line, col, end_line, end_col)
            diags.append(
                diag("RG150", "unterminated string", here, 'close it with a double quote (")')
            )
            break
        if kind == "unsupported":
            here = Span(path, line, col, end_line, end_col)
            what = {":": "ports", "<": "HTML strings", "+": "string concatenation"}[value]
            diags.append(
                diag("RG151", f"{what} ({value!r}) are not supported by RoboGrammar's DOT", here)
            )
        elif kind == "ident":
            low = value.lower()
            if low in _KEYWORDS:
                toks.append(Tok("kw", low, line, col, end_line, end_col))
            else:
                toks.append(Tok("id", value, line, col, end_line, end_col))
        elif kind == "num":
            toks.append(Tok("id", value, line, col, end_line, end_col))
        elif kind == "string":
            toks.append(Tok("id", value[1:-1].replace('\\"', '"'), line, col, end_line, end_col))
        else:  # edgeop, punct
            toks.append(Tok(kind, value, line, col, end_line, end_col))
    line, col = lines.at(end)
    toks.append(Tok("eof", "", line, col, line, col))
    return toks
