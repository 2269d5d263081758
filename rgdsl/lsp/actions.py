"""Quick fixes: the compiler's suggestions, turned into edits.

Each fix is read off a diagnostic the compiler already made (its code, span and ``help``),
so the editor offers exactly what ``rgc check`` suggests:

- "did you mean 'x'?" (unknown symbol, type, attribute, unit, enum value, base type):
  replace the name with ``x``;
- an unknown symbol (RG201) or a missing terminal symbol (RG209): add the declaration the
  help gives, after the file's last symbol declaration;
- units: a dimensional value without one (RG204) gets each unit of its dimension; a unit of
  the wrong dimension (RG205) is replaced by each right one; a unit on a plain number is
  removed;
- a missing ``rg 1`` (RG120) or ``grammar NAME`` (RG123) is inserted.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import PurePath

from rgdsl.diag import Diagnostic
from rgdsl.lang import ast
from rgdsl.lsp.analysis import Analysis

__all__ = ["Edit", "Fix", "fixes_for"]

_DID_YOU_MEAN = re.compile(r"did you mean '([^']+)'\?")
_DECLARE = re.compile(r"declare (?:it|one): `((?:terminal )?(?:node|edge) [A-Za-z_]\w*)`")
_UNKNOWN_SYMBOL = re.compile(r"unknown (node|edge) symbol(?: or type)? '([A-Za-z_]\w*)'")
_UNITS_IN = re.compile(r"\(([a-zA-Z*/, ]+)\)")
_USE_UNITS = re.compile(r"^use (.+)$")
_WRITE = re.compile(r"write e\.g\. `([^`]+)`")


@dataclass(frozen=True)
class Edit:
    """Replace the code points ``[start, end)`` of the document with ``text``."""

    start: int
    end: int
    text: str


@dataclass(frozen=True)
class Fix:
    title: str
    edits: tuple[Edit, ...]
    preferred: bool = False


def _insert_declaration(a: Analysis, statement: str) -> Edit:
    """Insert a symbol declaration after the last one of its kind (else after the last
    declaration, else after the header)."""
    assert a.module is not None
    terminal = statement.startswith("terminal ")
    kind = statement.split()[1 if terminal else 0]
    decls = [i for i in a.module.items if isinstance(i, ast.SymbolDecl)]
    same = [d for d in decls if d.kind == kind and d.terminal == terminal]
    anchor: ast.Item | None = (same or decls or [None])[-1]
    if anchor is None:
        for item in a.module.items:
            if isinstance(item, (ast.Pragma, ast.GrammarDecl, ast.StartDecl, ast.MaxStepsDecl)):
                anchor = item
    if anchor is None or anchor.span is None:
        return Edit(0, 0, statement + "\n")
    line_end = a.text.find("\n", a.lines.span_offsets(anchor.span)[1])
    at = len(a.text) if line_end < 0 else line_end
    return Edit(at, at, "\n" + statement)


def fixes_for(a: Analysis, diag: Diagnostic) -> list[Fix]:
    """The quick fixes for one diagnostic of ``a`` (none when it suggests nothing)."""
    span = diag.span
    if span is None:
        return []
    start, end = a.lines.span_offsets(span)
    help_ = diag.help or ""
    out: list[Fix] = []
    m = _DID_YOU_MEAN.search(help_)
    if m and end > start:
        out.append(
            Fix(
                f"Replace '{a.text[start:end]}' with '{m.group(1)}'",
                (Edit(start, end, m.group(1)),),
                preferred=True,
            )
        )
    if diag.code in ("RG201", "RG209") and a.module is not None:
        statement = None
        d = _DECLARE.search(help_)
        if d:
            statement = d.group(1)
        else:
            u = _UNKNOWN_SYMBOL.search(diag.message)
            if u:
                statement = f"{u.group(1)} {u.group(2)}"
        if statement is not None:
            out.append(
                Fix(f"Add the declaration `{statement}`", (_insert_declaration(a, statement),))
            )
    if diag.code == "RG204":
        w = _WRITE.search(help_)
        units = _UNITS_IN.search(diag.message)
        number = a.text[start:end].strip()
        if w and units:
            for i, unit in enumerate(u.strip() for u in units.group(1).split(",")):
                out.append(
                    Fix(f"Write `{number} {unit}`", (Edit(start, end, f"{number} {unit}"),), i == 0)
                )
    if diag.code == "RG205":
        use = _USE_UNITS.search(help_)
        if use:
            for i, unit in enumerate(u.strip() for u in use.group(1).split(",")):
                out.append(Fix(f"Use the unit `{unit}`", (Edit(start, end, unit),), i == 0))
        elif help_.startswith("write `") and end > start:
            lead = start
            while lead > 0 and a.text[lead - 1] in " \t":
                lead -= 1
            out.append(Fix(f"Remove the unit '{a.text[start:end]}'", (Edit(lead, end, ""),), True))
    if diag.code == "RG120":
        out.append(Fix("Add `rg 1` as the first line", (Edit(0, 0, "rg 1\n"),), True))
    if diag.code == "RG123":
        name = re.sub(r"\W", "_", PurePath(a.path).stem) or "grammar"
        if not re.match(r"[A-Za-z_]", name):
            name = f"g_{name}"
        at = 0
        if a.module is not None:
            pragma = next((i for i in a.module.items if isinstance(i, ast.Pragma)), None)
            if pragma is not None and pragma.span is not None:
                nl = a.text.find("\n", a.lines.span_offsets(pragma.span)[1])
                at = len(a.text) if nl < 0 else nl + 1
        out.append(Fix(f"Add `grammar {name}`", (Edit(at, at, f"grammar {name}\n"),), True))
    return out
