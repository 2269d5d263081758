"""A grammar argument means the same file to every command (``rgdsl.app.grammars``): an
original ``.dot`` grammar is checked by ``rgc check`` as ``rgc derive`` reads it, and ``rgc
fmt`` refuses it with the command that prints it as ``.rg``."""

from __future__ import annotations

from pathlib import Path

import pytest
from cli_helpers import TINY_DOT, rgc

from rgdsl.app.grammars import check_grammar_file, load_grammar_arg
from rgdsl.lang.dot import load_dot

#: Two rules, so the second digraph can break on its own.
BROKEN_DOT = TINY_DOT + "digraph grow { subgraph L { s [require_label=] } }\n"


@pytest.fixture
def tiny_dot(tmp_path: Path) -> Path:
    path = tmp_path / "tiny.dot"
    path.write_text(TINY_DOT)
    return path


def test_check_accepts_a_dot_grammar_that_derive_reads(tiny_dot: Path) -> None:
    assert rgc("derive", str(tiny_dot), "--rules", "seed").exit_code == 0
    result = rgc("check", str(tiny_dot))
    assert result.exit_code == 0, result.output
    assert f"{tiny_dot}: ok: grammar 'tiny', 1 rule" in result.output


def test_check_reports_a_broken_dot_grammar_at_its_place_in_dot_terms(tmp_path: Path) -> None:
    path = tmp_path / "broken.dot"
    path.write_text(BROKEN_DOT)
    result = rgc("check", str(path))
    assert result.exit_code == 1
    assert f"{path}:2:" in result.output and "RG15" in result.output
    assert "Traceback" not in result.output


def test_check_as_json_lists_a_dot_files_diagnostics(tmp_path: Path) -> None:
    import json

    path = tmp_path / "broken.dot"
    path.write_text(BROKEN_DOT)
    result = rgc("check", "--format", "json", str(path))
    report = json.loads(result.output)
    assert result.exit_code == 1
    codes = {d["code"] for f in report["files"] for d in f["diagnostics"]}
    assert codes and all(c.startswith("RG15") or c.startswith("RG16") for c in codes), codes


def test_fmt_refuses_a_dot_grammar_naming_import_dot_and_leaves_it_alone(tiny_dot: Path) -> None:
    result = rgc("fmt", str(tiny_dot))
    assert result.exit_code == 1
    assert "original DOT grammar" in result.output
    assert f"rgc import-dot {tiny_dot} -o tiny.rg" in result.output
    assert tiny_dot.read_text() == TINY_DOT


def test_a_dot_argument_is_the_imported_grammar(tiny_dot: Path) -> None:
    assert load_grammar_arg(str(tiny_dot)) == load_dot(tiny_dot)


def test_a_shipped_name_and_its_file_are_the_same_grammar() -> None:
    from rgdsl.resources import resolve

    assert load_grammar_arg("standard") == load_grammar_arg(str(resolve("grammars", "standard")))


def test_the_check_report_of_a_dot_file_holds_its_grammar(tiny_dot: Path) -> None:
    report = check_grammar_file(tiny_dot)
    assert report.errors == 0 and report.grammar == load_dot(tiny_dot)


def test_eval_threads_are_given_once() -> None:
    result = rgc("eval", "design.json", "-j", "1", "--threads", "2")
    assert result.exit_code == 1
    assert "give the MuJoCo threads once, with --threads" in result.output


def test_eval_help_offers_threads_and_no_j() -> None:
    """``-j`` counts jobs (``rgc search``); in ``rgc eval`` it is a hidden old name."""
    text = rgc("eval", "--help").output
    assert "--threads" in text and "-j" not in text
