"""Diagnostics → text for people and machines: human (rustc-style), JSON, SARIF 2.1.0, GitHub.

It sits beside :class:`~rgdsl.diag.Diagnostic` rather than in any stage because it renders
any stage's diagnostics alike (grammar files, DOT imports, terrain files, design files): it knows
diagnostics and source text only, and is told what it cannot know (a grammar's summary, a
code's one-line description). Nothing here prints; each function returns a string, and
``cli/`` decides where it goes. All positions are 1-based, as in :class:`~rgdsl.diag.Span`,
SARIF and GitHub annotations.

Human layout::

    error[RG201]: unknown node symbol 'bdy'
      --> grammars/mine.rg:12:5
       |
    12 |     bdy: bdy
       |          ^^^
       = help: did you mean 'body'?
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

from rgdsl.diag import Diagnostic, Severity

__all__ = [
    "CompiledSummary",
    "FileReport",
    "diagnostic_to_dict",
    "render_github",
    "render_human",
    "render_json",
    "render_sarif",
]

SCHEMA_VERSION = 1
INFORMATION_URI = "https://github.com/rgdsl/rgdsl/blob/main/docs/diagnostics.md"


class CompiledSummary(Protocol):
    """What a report shows of a file that compiled (a :class:`~rgdsl.derive.grammar.Grammar`
    has it): its name, its rules and its content hash."""

    @property
    def name(self) -> str: ...

    @property
    def rules(self) -> Sequence[Any]: ...

    @property
    def content_hash(self) -> str: ...


@dataclass
class FileReport:
    """The outcome of checking one file: its diagnostics and, if it compiled, its grammar."""

    path: str
    diagnostics: list[Diagnostic]
    grammar: CompiledSummary | None = None
    text: str | None = field(default=None, repr=False)

    @property
    def errors(self) -> int:
        return sum(d.severity is Severity.ERROR for d in self.diagnostics)

    @property
    def warnings(self) -> int:
        return sum(d.severity is Severity.WARNING for d in self.diagnostics)


def _version() -> str:
    try:
        from importlib.metadata import version

        return version("rgdsl")
    except Exception:  # pragma: no cover - not installed
        return "0"


# --------------------------------------------------------------------------------------------
# human
# --------------------------------------------------------------------------------------------


#: Source lines longer than this are shown as a window around the span, so the output stays
#: proportional to the number of diagnostics even for a file that is one long line.
SNIPPET_WIDTH = 160


def _source_lines(text: str) -> list[str]:
    """The lines of a source, split once per file (not once per diagnostic: that is quadratic)."""
    return text.split("\n")


def _snippet(d: Diagnostic, lines: list[str] | None) -> list[str]:
    if d.span is None or lines is None:
        return []
    if not 1 <= d.span.line <= len(lines):
        return []
    raw = lines[d.span.line - 1]
    col = max(1, d.span.column)
    if d.span.end_line == d.span.line and d.span.end_column and d.span.end_column > col:
        end = d.span.end_column
    elif d.span.end_line is not None and d.span.end_line > d.span.line:
        end = len(raw) + 1
    else:
        end = col + 1
    lead, tail = "", ""
    if len(raw) > SNIPPET_WIDTH:  # show a window of the line around the span
        first = max(0, col - 1 - SNIPPET_WIDTH // 2)
        last = min(len(raw), first + SNIPPET_WIDTH)
        lead, tail = ("..." if first else ""), ("..." if last < len(raw) else "")
        raw, col, end = raw[first:last], col - first, min(end - first, last - first + 1)
    src = lead + raw.expandtabs(4) + tail
    prefix = lead + raw[: col - 1].expandtabs(4)
    width = max(1, len(raw[col - 1 : end - 1].expandtabs(4)))
    gutter = str(d.span.line)
    pad = " " * len(gutter)
    return [
        f"{pad} |",
        f"{gutter} | {src}",
        f"{pad} | {' ' * len(prefix)}{'^' * width}",
    ]


def render_human(
    reports: Sequence[FileReport] | Iterable[Diagnostic],
    sources: Mapping[str, str] | None = None,
) -> str:
    """rustc-style text for every diagnostic, each with its source line and a caret.

    Linear in the size of the sources plus the number of diagnostics: each source is split
    into lines once, and each snippet shows at most :data:`SNIPPET_WIDTH` characters.
    """
    if isinstance(reports, Sequence) and reports and isinstance(reports[0], FileReport):
        items = [(d, r.text) for r in reports for d in r.diagnostics]  # type: ignore[union-attr]
    else:
        src = sources or {}
        items = [(d, src.get(d.span.path) if d.span else None) for d in reports]  # type: ignore[misc]
    split: dict[int, tuple[str, list[str]]] = {}  # id(text) -> (text, lines); text kept alive
    blocks = []
    for d, text in items:
        lines = None
        if text is not None and d.span is not None:
            if id(text) not in split:
                split[id(text)] = (text, _source_lines(text))
            lines = split[id(text)][1]
        out = [f"{d.severity.value}[{d.code}]: {d.message}"]
        if d.span is not None:
            out.append(f"  --> {d.span}")
        out += _snippet(d, lines)
        pad = " " * (len(str(d.span.line)) if d.span else 1)
        if d.help:
            out.append(f"{pad} = help: {d.help}")
        out += [f"{pad} = note: {n}" for n in d.notes]
        blocks.append("\n".join(out))
    return "\n\n".join(blocks) + ("\n" if blocks else "")


# --------------------------------------------------------------------------------------------
# JSON
# --------------------------------------------------------------------------------------------


def diagnostic_to_dict(d: Diagnostic) -> dict[str, Any]:
    """A diagnostic as plain data (the shape of ``--format json``)."""
    span = None
    if d.span is not None:
        span = {
            "path": d.span.path,
            "line": d.span.line,
            "column": d.span.column,
            "end_line": d.span.end_line,
            "end_column": d.span.end_column,
        }
    return {
        "code": d.code,
        "severity": d.severity.value,
        "message": d.message,
        "span": span,
        "help": d.help,
        "notes": list(d.notes),
    }


def render_json(reports: Sequence[FileReport]) -> str:
    """Every file's diagnostics, plus name, rule count and content hash of each grammar."""
    files = []
    for r in reports:
        g = r.grammar
        files.append(
            {
                "path": r.path,
                "ok": r.errors == 0,
                "grammar": None
                if g is None
                else {"name": g.name, "rules": len(g.rules), "content_hash": g.content_hash},
                "diagnostics": [diagnostic_to_dict(d) for d in r.diagnostics],
            }
        )
    doc = {
        "schema_version": SCHEMA_VERSION,
        "tool": {"name": "rgc", "version": _version()},
        "files": files,
        "summary": {
            "files": len(reports),
            "errors": sum(r.errors for r in reports),
            "warnings": sum(r.warnings for r in reports),
        },
    }
    return json.dumps(doc, indent=2) + "\n"


# --------------------------------------------------------------------------------------------
# SARIF 2.1.0
# --------------------------------------------------------------------------------------------

_SARIF_LEVEL = {Severity.ERROR: "error", Severity.WARNING: "warning", Severity.NOTE: "note"}


def _no_summary(code: str) -> str:
    return "unknown diagnostic code"


def render_sarif(
    reports: Sequence[FileReport], *, summary: Callable[[str], str] = _no_summary
) -> str:
    """A SARIF 2.1.0 log with one run; each code used appears in ``tool.driver.rules``, with
    ``summary(code)`` as its short description (e.g. :func:`rgdsl.lang.codes.summary`)."""
    results = []
    used: list[str] = []
    for r in reports:
        for d in r.diagnostics:
            if d.code not in used:
                used.append(d.code)
            result: dict[str, Any] = {
                "ruleId": d.code,
                "ruleIndex": used.index(d.code),
                "level": _SARIF_LEVEL[d.severity],
                "message": {"text": d.message + (f" (help: {d.help})" if d.help else "")},
            }
            span = d.span
            uri = (span.path if span else r.path).replace("\\", "/")
            region: dict[str, int] = {}
            if span is not None:
                region = {"startLine": span.line, "startColumn": span.column}
                if span.end_line is not None:
                    region["endLine"] = span.end_line
                if span.end_column is not None:
                    region["endColumn"] = span.end_column
            location: dict[str, Any] = {"artifactLocation": {"uri": uri}}
            if region:
                location["region"] = region
            result["locations"] = [{"physicalLocation": location}]
            results.append(result)
    rules = [
        {
            "id": code,
            "shortDescription": {"text": summary(code)},
            "helpUri": f"{INFORMATION_URI}#{code.lower()}",
        }
        for code in used
    ]
    doc = {
        "$schema": "https://json.schemastore.org/sarif-2.1.0.json",
        "version": "2.1.0",
        "runs": [
            {
                "tool": {
                    "driver": {
                        "name": "rgc",
                        "version": _version(),
                        "informationUri": INFORMATION_URI,
                        "rules": rules,
                    }
                },
                "results": results,
            }
        ],
    }
    return json.dumps(doc, indent=2) + "\n"


# --------------------------------------------------------------------------------------------
# GitHub Actions workflow commands
# --------------------------------------------------------------------------------------------

_GH_COMMAND = {Severity.ERROR: "error", Severity.WARNING: "warning", Severity.NOTE: "notice"}


def _gh_data(text: str) -> str:
    return text.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def _gh_prop(text: str) -> str:
    return _gh_data(text).replace(":", "%3A").replace(",", "%2C")


def render_github(reports: Sequence[FileReport]) -> str:
    """One ``::error file=...,line=...,col=...::message`` line per diagnostic."""
    lines = []
    for r in reports:
        for d in r.diagnostics:
            props = [f"file={_gh_prop(d.span.path if d.span else r.path)}"]
            if d.span is not None:
                props += [f"line={d.span.line}", f"col={d.span.column}"]
                if d.span.end_line is not None:
                    props.append(f"endLine={d.span.end_line}")
                if d.span.end_column is not None:
                    props.append(f"endColumn={d.span.end_column}")
            props.append(f"title={_gh_prop(d.code)}")
            message = d.message + (f" (help: {d.help})" if d.help else "")
            lines.append(f"::{_GH_COMMAND[d.severity]} {','.join(props)}::{_gh_data(message)}")
    return "\n".join(lines) + ("\n" if lines else "")
