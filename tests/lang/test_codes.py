"""Every diagnostic code is listed in ``codes.py`` and documented in ``docs/diagnostics.md``."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from rgdsl.lang.codes import CODES

ROOT = Path(__file__).resolve().parents[2]
DOC = (ROOT / "docs" / "diagnostics.md").read_text()
FRONT_END = [
    p for p in (ROOT / "rgdsl" / "lang").glob("*.py") if p.name not in {"printer.py", "codes.py"}
]


def test_every_emitted_code_is_in_the_table() -> None:
    emitted = {c for p in FRONT_END for c in re.findall(r'"(RG\d{3})"', p.read_text())}
    assert emitted and emitted <= set(CODES)


@pytest.mark.parametrize("code", sorted(CODES))
def test_code_is_documented_with_its_severity(code: str) -> None:
    severity = CODES[code][0].value
    assert re.search(rf"^\| {code} \| {severity} \|", DOC, re.M), code


def test_corpus_uses_only_known_codes() -> None:
    used = {
        line.split()[0]
        for p in (Path(__file__).parent / "cases").rglob("*.expected")
        for line in p.read_text().splitlines()
    }
    assert used <= set(CODES)
