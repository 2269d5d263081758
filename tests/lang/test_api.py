"""The public API of ``rgdsl.lang``: loading, checking, errors, and the grammar's own soundness."""

from __future__ import annotations

from pathlib import Path

import pytest
from lark import Lark

from rgdsl.diag import ConfigError, GrammarError, RgSyntaxError
from rgdsl.lang import check_file, compile_source, load_grammar, parse_file
from rgdsl.lang.syntax import PARSER_OPTIONS

ROOT = Path(__file__).resolve().parents[2]


def test_grammar_file_has_no_conflicts_or_collisions_in_strict_mode() -> None:
    parser = Lark.open_from_package("rgdsl.lang", "rg.lark", strict=True, **PARSER_OPTIONS)
    assert parser.parse((ROOT / "grammars" / "standard.rg").read_text())


def test_every_terminal_is_named() -> None:
    parser = Lark.open_from_package("rgdsl.lang", "rg.lark", **PARSER_OPTIONS)
    assert not [t.name for t in parser.terminals if t.name.startswith("__")]


def test_load_grammar_by_name_and_by_path_agree() -> None:
    by_name = load_grammar("standard")
    by_path = load_grammar(ROOT / "grammars" / "standard.rg")
    assert by_name == by_path
    assert by_name.source_path.endswith("standard.rg")
    assert by_name.source_text.startswith("rg 1")


def test_load_grammar_raises_with_all_diagnostics(tmp_path: Path) -> None:
    bad = tmp_path / "bad.rg"
    bad.write_text("rg 1\ngrammar g\nstart s\nnode s\nrule a: s => x\nrule b: y => s\n")
    with pytest.raises(GrammarError) as info:
        load_grammar(bad)
    assert [d.code for d in info.value.diagnostics] == ["RG201", "RG201"]
    assert "rgc check" in str(info.value)


def test_load_grammar_unknown_name_lists_the_shipped_ones() -> None:
    with pytest.raises(ConfigError, match="standard"):
        load_grammar("no_such_grammar")


def test_compile_source_returns_warnings_with_the_grammar() -> None:
    grammar, diags = compile_source(
        "rg 1\ngrammar g\nstart s\nnode s, spare\nterminal node link\nrule r: s => link\n"
    )
    assert grammar is not None and [d.code for d in diags] == ["RG325"]


def test_check_file_reports_an_unreadable_path(tmp_path: Path) -> None:
    assert [d.code for d in check_file(tmp_path / "missing.rg")] == ["RG118"]


def test_parse_file_raises_syntax_error_for_binary(tmp_path: Path) -> None:
    path = tmp_path / "bin.rg"
    path.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00")
    with pytest.raises(RgSyntaxError) as info:
        parse_file(path)
    assert info.value.diagnostics[0].code == "RG110"
