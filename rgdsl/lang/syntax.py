"""The ``.rg`` syntax as the rest of rgdsl sees it: the parser built from ``rg.lark``, and the
keywords read back from it.

``rg.lark`` is the one place the language's words are written. Everything that needs them (the
error messages, the printer and the DOT importer, which must not emit a reserved word as a
name, the statement splitter of error recovery, the language server) asks this module, so a
keyword added to the grammar is known everywhere at once. This module sits below the parser
(:mod:`rgdsl.lang.parse`) and the syntax-error catalogue (:mod:`rgdsl.lang.syntax_errors`),
which both build on it.
"""

from __future__ import annotations

import re
from functools import lru_cache
from typing import Any

from lark import Lark
from lark.lexer import PatternStr

from rgdsl.lang.parser_cache import open_parser

__all__ = [
    "PARSER_OPTIONS",
    "contextual_keywords",
    "get_parser",
    "keyword_terminals",
    "keywords",
    "name_pattern",
    "statement_keywords",
]

#: lark options of the ``.rg`` parser (the tests build a ``strict=True`` twin from them).
PARSER_OPTIONS: dict[str, Any] = {
    "parser": "lalr",
    "lexer": "contextual",
    "propagate_positions": True,
    "maybe_placeholders": True,
}


@lru_cache(maxsize=1)
def get_parser() -> Lark:
    """The process-wide LALR parser for ``.rg`` that builds lark trees (built once; its tables
    are cached per user). Used for error recovery and the syntax-error catalogue."""
    return open_parser("rgdsl.lang", "rg.lark", **PARSER_OPTIONS)


@lru_cache(maxsize=1)
def keyword_terminals() -> dict[str, str]:
    """Terminal name → keyword (``"MAX_STEPS"`` → ``"max_steps"``), for every literal word of
    ``rg.lark``."""
    out = {}
    for t in get_parser().terminals:
        if isinstance(t.pattern, PatternStr) and re.fullmatch(r"[a-z_]+", t.pattern.value):
            out[t.name] = t.pattern.value
    return out


@lru_cache(maxsize=1)
def keywords() -> frozenset[str]:
    """Every keyword of ``.rg``, reserved or contextual (``link``, ``joint``)."""
    return frozenset(keyword_terminals().values())


@lru_cache(maxsize=1)
def name_pattern() -> re.Pattern[str]:
    """The ``NAME`` terminal: an identifier that is not a reserved keyword."""
    terminal = next(t for t in get_parser().terminals if t.name == "NAME")
    return re.compile(terminal.pattern.to_regexp())


@lru_cache(maxsize=1)
def contextual_keywords() -> frozenset[str]:
    """Keywords that are names too where a name is expected (``NAME`` does not exclude them:
    ``link`` and ``joint``, the usual terminal symbol names)."""
    return frozenset(k for k in keywords() if name_pattern().fullmatch(k))


@lru_cache(maxsize=1)
def statement_keywords() -> frozenset[str]:
    """Keywords that can start a top-level statement: what the parser accepts first."""
    parser = get_parser()
    words = keyword_terminals()
    return frozenset(words[t] for t in parser.parse_interactive("").accepts() if t in words)
