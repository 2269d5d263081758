"""The diagnostics corpus: every case file in ``cases/`` against its golden ``.expected`` file.

``cases/valid`` must compile with no diagnostic at all; ``cases/invalid`` must fail to compile
and ``cases/warnings`` must compile with warnings only, each reporting exactly the diagnostics
(code, line:column, severity, message) listed in its ``.expected`` file. Regenerate the golden
files after an intended change with ``RGDSL_UPDATE_GOLDEN=1 pytest tests/lang/test_cases.py``
and review the diff.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from rgdsl.diag import Diagnostic
from rgdsl.lang.compile import compile_bytes

CASES = Path(__file__).parent / "cases"
VALID = sorted((CASES / "valid").glob("*.rg"))
GOLDEN = sorted((CASES / "invalid").glob("*.rg")) + sorted((CASES / "warnings").glob("*.rg"))


def golden_lines(diags: list[Diagnostic]) -> str:
    lines = []
    for d in diags:
        where = f"{d.span.line}:{d.span.column}" if d.span else "-"
        lines.append(f"{d.code} {where} {d.severity.value}: {d.message}")
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("case", VALID, ids=lambda p: p.stem)
def test_valid_case_compiles_without_diagnostics(case: Path) -> None:
    grammar, diags = compile_bytes(case.read_bytes(), path=case.name)
    assert diags == []
    assert grammar is not None


@pytest.mark.parametrize("case", GOLDEN, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_case_reports_its_golden_diagnostics(case: Path) -> None:
    grammar, diags = compile_bytes(case.read_bytes(), path=case.name)
    expected_file = case.with_suffix(".expected")
    got = golden_lines(diags)
    if os.environ.get("RGDSL_UPDATE_GOLDEN"):
        expected_file.write_text(got, encoding="utf-8")
    assert got == expected_file.read_text(encoding="utf-8")
    if case.parent.name == "invalid":
        assert grammar is None and any(d.is_error for d in diags)
    else:
        assert grammar is not None and diags and not any(d.is_error for d in diags)
