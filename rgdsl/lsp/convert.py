"""Compiler diagnostics → LSP diagnostics, with the same code, range and related places.

The message is the compiler's; its ``help`` and ``notes`` follow on their own lines, as in
``rgc check``'s human output, and the code links to its ``rgc explain`` page. Messages that
point at another place of the file ("first given at standard.rg:12:3") get that place as LSP
related information, so an editor can jump to the other declaration.
"""

from __future__ import annotations

import re
from functools import lru_cache
from importlib import resources
from pathlib import Path

from lsprotocol import types

from rgdsl.diag import Diagnostic, Severity, Span
from rgdsl.lsp.positions import LineIndex

__all__ = ["SOURCE", "related_spans", "to_lsp"]

SOURCE = "rgc"

_SEVERITY = {
    Severity.ERROR: types.DiagnosticSeverity.Error,
    Severity.WARNING: types.DiagnosticSeverity.Warning,
    Severity.NOTE: types.DiagnosticSeverity.Information,
}
_PLACE = re.compile(r"(\S+?):(\d+):(\d+)")


def related_spans(diag: Diagnostic) -> list[tuple[Span, str]]:
    """Places of the same file that the diagnostic's help or notes name, with that text."""
    if diag.span is None:
        return []
    out = []
    for text in (diag.help, *diag.notes):
        if not text:
            continue
        for m in _PLACE.finditer(text):
            path = m.group(1).lstrip("(")
            if path == diag.span.path:
                out.append((Span(path, int(m.group(2)), int(m.group(3))), text))
    return out


def to_lsp(diag: Diagnostic, lines: LineIndex, uri: str) -> types.Diagnostic:
    message = diag.message
    if diag.help:
        message += f"\nhelp: {diag.help}"
    for note in diag.notes:
        message += f"\nnote: {note}"
    related = [
        types.DiagnosticRelatedInformation(
            location=types.Location(uri=uri, range=lines.range(span)), message=text
        )
        for span, text in related_spans(diag)
    ]
    return types.Diagnostic(
        range=lines.range(diag.span),
        message=message,
        severity=_SEVERITY[diag.severity],
        code=diag.code,
        code_description=_explanation(diag.code),
        source=SOURCE,
        related_information=related or None,
    )


@lru_cache(maxsize=256)
def _explanation(code: str) -> types.CodeDescription | None:
    """A link to the code's ``rgc explain`` page (the shipped file), so the editor can open
    it from the diagnostic."""
    page = resources.files("rgdsl.lang").joinpath("explanations", f"{code}.md")
    if not page.is_file():
        return None
    try:
        return types.CodeDescription(href=Path(str(page)).resolve().as_uri())
    except ValueError:  # not a real file (a zipped install): no link
        return None
