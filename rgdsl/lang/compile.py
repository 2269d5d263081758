"""The compile pipeline: text → parse → lower → analyses, with every diagnostic collected.

This is the one place the stages are chained; :mod:`rgdsl.lang` re-exports the entry points.
Syntax errors stop the pipeline (names cannot be checked in a file that does not parse), but
all syntax errors of the file are reported; otherwise every name, type and rule error is
reported, and the analyses (:mod:`rgdsl.derive.analysis`) run on the compiled grammar.
"""

from __future__ import annotations

from pathlib import Path

from rgdsl.derive.analysis import analyse
from rgdsl.derive.grammar import Grammar
from rgdsl.diag import Diagnostic, GrammarError, Severity, Span
from rgdsl.lang import ast
from rgdsl.lang.lower import lower
from rgdsl.lang.parse import decode_source, parse_text

__all__ = [
    "compile_bytes",
    "compile_module",
    "compile_source",
    "compile_tree",
    "read_source",
    "sort_diagnostics",
]


def sort_diagnostics(diags: list[Diagnostic]) -> list[Diagnostic]:
    """Diagnostics by position (those without a span last), stable otherwise."""

    def key(d: Diagnostic) -> tuple[int, int, int]:
        if d.span is None:
            return (1, 0, 0)
        return (0, d.span.line, d.span.column)

    return sorted(diags, key=key)


def compile_source(text: str, *, path: str = "<string>") -> tuple[Grammar | None, list[Diagnostic]]:
    """Compile ``.rg`` source text.

    Returns
    -------
    (grammar, diagnostics)
        ``grammar`` is ``None`` when any diagnostic is an error; warnings never block it.
        Never raises for bad input.

    Examples
    --------
    >>> g, diags = compile_source("rg 1\\ngrammar g\\nstart s\\nnode s\\n"
    ...                           "terminal node link\\nrule r: s => link")
    >>> g.rule_names, [d.code for d in diags]
    (('r',), [])
    """
    _, grammar, diags = compile_tree(text, path=path)
    return grammar, diags


def compile_tree(
    text: str, *, path: str = "<string>"
) -> tuple[ast.Module | None, Grammar | None, list[Diagnostic]]:
    """:func:`compile_source` that also returns the syntax tree (``None`` on syntax errors).

    The language server indexes names from the tree of the same compile that gave its
    diagnostics, rather than parsing every edit twice.
    """
    module, diags = parse_text(text, path=path)
    if module is None:
        return None, None, sort_diagnostics(diags)
    grammar, diags = compile_module(module, text=text, path=path)
    return module, grammar, diags


def compile_module(
    module: ast.Module, *, text: str | None = None, path: str = "<string>"
) -> tuple[Grammar | None, list[Diagnostic]]:
    """The stages after parsing (lower, then the analyses) on a syntax tree of ``text``.

    The language server parses only the statements an edit changed and hands the tree here,
    so what it reports is still exactly this pipeline's output.
    """
    result = lower(module, path=path, text=text)
    diags = list(result.diagnostics)
    grammar = result.grammar
    if grammar is not None:
        diags += analyse(
            grammar,
            used_symbols=result.used_symbols,
            used_types=result.used_types,
            type_spans=result.type_spans,
        )
        if any(d.is_error for d in diags):
            grammar = None
    return grammar, sort_diagnostics(diags)


def compile_bytes(data: bytes, *, path: str) -> tuple[Grammar | None, list[Diagnostic]]:
    """Like :func:`compile_source`, for raw file contents (reports undecodable bytes)."""
    text, diags = decode_source(data, path)
    if text is None:
        return None, diags
    return compile_source(text, path=path)


def read_source(path: Path | str) -> tuple[str | None, list[Diagnostic]]:
    """Text of a ``.rg`` file, or a diagnostic (RG118 unreadable, RG110/RG111 not text)."""
    p = Path(path)
    try:
        data = p.read_bytes()
    except OSError as err:
        return None, [
            Diagnostic(
                "RG118",
                Severity.ERROR,
                f"cannot read {str(p)!r}: {err.strerror or err}",
                Span(str(p), 1, 1),
            )
        ]
    return decode_source(data, str(p))


def raise_for(path: str, diags: list[Diagnostic]) -> None:
    """Raise :class:`GrammarError` summarising the errors in ``diags``."""
    errors = [d for d in diags if d.is_error]
    summary = "; ".join(str(d) for d in errors[:3])
    more = f" (and {len(errors) - 3} more)" if len(errors) > 3 else ""
    raise GrammarError(
        f"{path}: the grammar does not compile: {summary}{more}. "
        f"Run `rgc check {path}` for details.",
        diagnostics=diags,
    )
