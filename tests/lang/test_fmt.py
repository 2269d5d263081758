"""The formatter: idempotent, comment-preserving, and never changing what a grammar means."""

from __future__ import annotations

from pathlib import Path

import pytest

from rgdsl.diag import GrammarError
from rgdsl.lang import compile_source, format_source
from rgdsl.resources import list_shipped, resolve

CASES = Path(__file__).parent / "cases"
SHIPPED = [resolve("grammars", n) for n in list_shipped("grammars")]
CORPUS = sorted((CASES / "valid").glob("*.rg")) + sorted((CASES / "warnings").glob("*.rg"))


def _hash(text: str) -> str:
    grammar, diags = compile_source(text)
    assert grammar is not None, diags
    return grammar.content_hash


@pytest.mark.parametrize("path", SHIPPED + CORPUS, ids=lambda p: p.stem)
def test_formatting_is_idempotent_and_keeps_the_hash(path: Path) -> None:
    text = path.read_text()
    once = format_source(text)
    assert format_source(once) == once
    assert _hash(once) == _hash(text)


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_shipped_grammars_are_already_formatted(path: Path) -> None:
    text = path.read_text()
    assert format_source(text) == text


def test_comments_survive_in_place() -> None:
    text = (CASES / "valid" / "comments.rg").read_text()
    out = format_source(text)
    for comment in [line.split("#", 1)[1] for line in text.splitlines() if "#" in line]:
        assert comment.strip() in out
    assert out.splitlines()[0] == "# leading comment"
    assert "rg 1  # version" in out
    assert "    # before a statement\n    s: l" in out
    assert out.endswith("# at the end\n")


def test_layout_is_canonical() -> None:
    messy = (
        "rg 1 grammar g start s node s,t terminal node link\n"
        "link l {radius:1 m,length:2 m}\n"
        "rule r{lhs{s:s}rhs{s:l x:t s->x}}\n"
        "rule q:t=>l\n"
    )
    assert format_source(messy) == (
        "rg 1\n"
        "grammar g\n"
        "start s\n"
        "node s, t\n"
        "terminal node link\n"
        "link l { length: 2 m, radius: 1 m }\n"
        "rule r {\n"
        "  lhs { s: s }\n"
        "  rhs {\n"
        "    s: l\n"
        "    x: t\n"
        "    s -> x\n"
        "  }\n"
        "}\n"
        "rule q: t => l\n"
    )


def test_blank_lines_are_collapsed_to_one() -> None:
    text = "rg 1\n\n\n\ngrammar g\nstart s\nnode s\nterminal node link\nrule r: s => link\n"
    assert format_source(text).startswith("rg 1\n\ngrammar g\n")


def test_long_type_is_split_one_attribute_per_line() -> None:
    text = (
        "rg 1\ngrammar g\nstart s\nnode s\nterminal node link\nterminal edge joint\n"
        "joint long_joint_name { type: hinge, offset: 0.25, rotation: 45 deg about [0, 1, 0], "
        "axis: [1, 0, 0], kp: 0.5 }\nrule r {\n  lhs { a: s }\n  rhs {\n    a: link\n"
        "    b: link\n    a -> b: long_joint_name\n  }\n}\n"
    )
    out = format_source(text)
    assert "joint long_joint_name {\n  type: hinge,\n  offset: 0.25,\n" in out
    assert _hash(out) == _hash(text)


def test_a_file_with_errors_is_not_formatted() -> None:
    with pytest.raises(GrammarError) as info:
        format_source("rg 1\ngrammar g\nstart s\nrule r: s => t\n")
    assert any(d.code == "RG201" for d in info.value.diagnostics)


def test_windows_line_endings_are_normalised() -> None:
    text = SHIPPED[0].read_text()
    assert format_source(text.replace("\n", "\r\n")) == format_source(text)
