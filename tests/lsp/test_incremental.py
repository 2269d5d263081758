"""The statement-by-statement parse gives the whole-file parse's tree, spans included."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from rgdsl.diag import Span
from rgdsl.lang.compile import compile_source
from rgdsl.lang.parse import parse_text
from rgdsl.lsp.analysis import analyse_text
from rgdsl.lsp.incremental import ParseCache, parse_incremental

ROOT = Path(__file__).resolve().parents[2]
CORPUS = sorted((ROOT / "grammars").glob("*.rg")) + sorted(
    (ROOT / "tests" / "lang" / "cases").rglob("*.rg")
)


def spans(value: object, out: list[Span]) -> list[Span]:
    if isinstance(value, Span):
        out.append(value)
    elif isinstance(value, tuple):
        for v in value:
            spans(v, out)
    elif dataclasses.is_dataclass(value) and not isinstance(value, type):
        for f in dataclasses.fields(value):
            spans(getattr(value, f.name), out)
    return out


@pytest.mark.parametrize("path", CORPUS, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_the_tree_equals_the_whole_file_parse(path: Path) -> None:
    text = path.read_text(encoding="utf-8")
    full, _ = parse_text(text, path="f.rg")
    mine = parse_incremental(text, path="f.rg", cache=ParseCache())
    if full is None:
        assert mine is None
        return
    assert mine == full
    assert spans(mine, []) == spans(full, [])


@pytest.mark.parametrize("path", CORPUS, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_the_diagnostics_equal_rgc_checks(path: Path) -> None:
    text = path.read_text(encoding="utf-8")
    a = analyse_text(text, path="f.rg", trees=ParseCache())
    assert list(a.diagnostics) == compile_source(text, path="f.rg")[1]


def test_an_edit_reuses_the_other_statements_and_moves_them() -> None:
    text = (ROOT / "grammars" / "standard.rg").read_text()
    cache = ParseCache()
    parse_incremental(text, path="s.rg", cache=cache)
    parsed = len(cache.relative)
    edited = text.replace("# r0:", "# an extra line\n# r0:")
    tree = parse_incremental(edited, path="s.rg", cache=cache)
    assert len(cache.relative) == parsed + 1  # only the statement holding the new comment
    full, _ = parse_text(edited, path="s.rg")
    assert spans(tree, []) == spans(full, [])


@pytest.mark.parametrize("path", CORPUS, ids=lambda p: f"{p.parent.name}/{p.stem}")
def test_a_second_check_of_the_same_text_reports_the_same(path: Path) -> None:
    # the syntax-error recovery memoises each statement's parse; reuse must not change a thing
    text = path.read_text(encoding="utf-8")
    first = compile_source(text, path="f.rg")[1]
    edited = text + "\nrule broken {\n"
    compile_source(edited, path="f.rg")
    assert compile_source(text, path="f.rg")[1] == first
