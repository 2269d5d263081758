"""Source spans, diagnostics and the rgdsl exception tree.

Every stage reports problems the same way: a :class:`Diagnostic` with a stable code, a
severity, a message and (when it comes from a file) a 1-based :class:`Span`. Exceptions carry
diagnostics instead of formatting them, so the CLI decides how to print (human, JSON, SARIF,
GitHub annotations) and the library never prints.

Code ranges (stable; a code is never reused for another meaning):

- ``RG1xx`` syntax (the text does not parse)
- ``RG2xx`` names and types (undeclared symbols, unknown attributes, wrong types, units)
- ``RG3xx`` rule semantics and grammar analyses (unproductive, unreachable, dangling, mirrors)
- ``RG4xx`` derivation and design files
- ``RG5xx`` MJCF, terrain and simulation
- ``RG6xx`` evaluation, search and results stores
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from enum import StrEnum

__all__ = [
    "ConfigError",
    "DeriveError",
    "DesignFileError",
    "Diagnostic",
    "EvaluationError",
    "GrammarError",
    "MjcfCompileError",
    "NoMatchError",
    "PluginError",
    "RgError",
    "RgSyntaxError",
    "Severity",
    "Span",
    "StoreError",
    "TerrainError",
]


@dataclass(frozen=True, order=True)
class Span:
    """A 1-based, end-inclusive-line / end-exclusive-column region of a source file.

    ``path`` is the file as the user named it (or ``"<string>"``), so messages point where
    the user will look.
    """

    path: str
    line: int
    column: int
    end_line: int | None = None
    end_column: int | None = None

    def __str__(self) -> str:
        return f"{self.path}:{self.line}:{self.column}"


class Severity(StrEnum):
    ERROR = "error"
    WARNING = "warning"
    NOTE = "note"


@dataclass(frozen=True)
class Diagnostic:
    """One problem found in an input, with enough context to fix it without the source open."""

    code: str
    severity: Severity
    message: str
    span: Span | None = None
    help: str | None = None
    notes: tuple[str, ...] = ()

    @property
    def is_error(self) -> bool:
        return self.severity is Severity.ERROR

    def __str__(self) -> str:
        where = f"{self.span}: " if self.span else ""
        text = f"{where}{self.severity.value}[{self.code}]: {self.message}"
        if self.help:
            text += f" (help: {self.help})"
        return text


class RgError(Exception):
    """Root of every error rgdsl raises on purpose; anything else is a bug."""


class RgSyntaxError(RgError, ValueError):
    """A file does not parse; ``diagnostics`` holds one entry per independent syntax error."""

    def __init__(self, message: str, diagnostics: Sequence[Diagnostic] = ()) -> None:
        super().__init__(message)
        self.diagnostics = tuple(diagnostics)


class GrammarError(RgError, ValueError):
    """A grammar failed to compile; ``diagnostics`` lists every problem found."""

    def __init__(self, message: str, diagnostics: Iterable[Diagnostic] = ()) -> None:
        super().__init__(message)
        self.diagnostics = tuple(diagnostics)


class ConfigError(RgError, ValueError):
    """A configuration value (CLI option, config field, plugin setting) is invalid."""


class PluginError(RgError, LookupError):
    """A named plugin (search backend, controller, terrain) is unknown or broken."""


class DeriveError(RgError):
    """A derivation cannot proceed (bad rule name, no match, step limit)."""


class NoMatchError(DeriveError, LookupError):
    """A rule has no applicable match where one was required."""


class DesignFileError(RgError, ValueError):
    """A design file is unreadable, of the wrong version, or from another grammar."""


class TerrainError(RgError, ValueError):
    """A terrain file is malformed or a terrain name is unknown."""

    def __init__(self, message: str, diagnostics: Iterable[Diagnostic] = ()) -> None:
        super().__init__(message)
        self.diagnostics = tuple(diagnostics)


class MjcfCompileError(RgError, RuntimeError):
    """MuJoCo refused a model that rgdsl emitted, or a design cannot become a valid robot."""


class EvaluationError(RgError, RuntimeError):
    """An evaluation could not run at all (as opposed to running and being invalid).

    ``ids`` names the designs (or samples) that failed when several ran together; the other
    results still stand.
    """

    def __init__(self, message: str, ids: Sequence[int] = ()) -> None:
        super().__init__(message)
        self.ids = tuple(ids)


class StoreError(RgError, RuntimeError):
    """A results store is corrupt, locked, or belongs to a different search."""


@dataclass(frozen=True)
class DiagnosticList:
    """An ordered collection with the two questions callers ask of it."""

    items: tuple[Diagnostic, ...] = field(default_factory=tuple)

    @property
    def has_errors(self) -> bool:
        return any(d.is_error for d in self.items)
