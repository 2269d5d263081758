"""``rgc check`` and ``rgc fmt`` through click's CliRunner: exit codes and output shapes."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner
from rgdsl.cli.main import main

from rgdsl.lang.codes import CODES

CASES = Path(__file__).parent / "cases"
BAD = str(CASES / "invalid" / "unknown_names.rg")
WARN = str(CASES / "warnings" / "unused.rg")
GOOD = str(CASES / "valid" / "minimal.rg")


def run(*args: str) -> tuple[int, str]:
    result = CliRunner().invoke(main, list(args))
    return result.exit_code, result.output


def test_check_clean_grammar_exits_0() -> None:
    code, out = run("check", "standard")
    assert code == 0
    assert "grammar 'standard', 20 rules" in out


def test_check_errors_exit_1_with_source_snippets() -> None:
    code, out = run("check", BAD)
    assert code == 1
    assert "error[RG201]: unknown node symbol 'robt'" in out
    assert "unknown_names.rg:13:16" in out
    assert "lhs { robot: robt }" in out and "^^^^" in out
    assert "= help: did you mean 'robot'?" in out


def test_warnings_pass_unless_strict() -> None:
    assert run("check", WARN)[0] == 0
    assert run("check", "--strict", WARN)[0] == 1


def test_missing_file_is_a_usage_error() -> None:
    code, out = run("check", "no/such/file.rg")
    assert code == 2 and "no such file" in out


def test_unreadable_text_is_a_diagnostic(tmp_path: Path) -> None:
    bad = tmp_path / "bin.rg"
    bad.write_bytes(b"rg 1\n\xff\xfe")
    code, out = run("check", str(bad))
    assert code == 1 and "RG110" in out


def test_json_lists_every_diagnostic_and_each_compiled_grammar() -> None:
    code, out = run("check", "--format", "json", BAD, GOOD)
    assert code == 1
    doc = json.loads(out)
    bad, good = doc["files"]
    assert bad["grammar"] is None and not bad["ok"]
    assert [d["code"] for d in bad["diagnostics"]].count("RG201") == 5
    first = bad["diagnostics"][0]
    assert set(first) == {"code", "severity", "message", "span", "help", "notes"}
    assert set(first["span"]) == {"path", "line", "column", "end_line", "end_column"}
    assert good["grammar"]["name"] == "minimal" and good["grammar"]["rules"] == 1
    assert len(good["grammar"]["content_hash"]) == 64
    assert doc["summary"] == {"files": 2, "errors": 6, "warnings": 0}


def test_sarif_is_a_2_1_0_log_with_rules_and_regions() -> None:
    _, out = run("check", "--format", "sarif", BAD)
    doc = json.loads(out)
    assert doc["version"] == "2.1.0"
    run_ = doc["runs"][0]
    rules = [r["id"] for r in run_["tool"]["driver"]["rules"]]
    assert rules == ["RG202", "RG201"]
    described = run_["tool"]["driver"]["rules"][1]["shortDescription"]["text"]
    assert described == CODES["RG201"][1]
    result = run_["results"][1]
    assert result["ruleId"] == "RG201" and result["level"] == "error"
    assert rules[result["ruleIndex"]] == "RG201"
    region = result["locations"][0]["physicalLocation"]["region"]
    assert (region["startLine"], region["startColumn"]) == (13, 16)


def test_github_annotations_one_line_per_diagnostic() -> None:
    code, out = run("check", "--format", "github", WARN)
    lines = out.splitlines()
    assert code == 0 and len(lines) == 3
    assert lines[0].startswith("::warning file=")
    assert ",line=4,col=9," in lines[0] and "title=RG325::" in lines[0]


@pytest.fixture
def messy(tmp_path: Path) -> Path:
    path = tmp_path / "messy.rg"
    path.write_text("rg 1 grammar g start s node s terminal node link rule r: s=>link\n")
    return path


def test_fmt_check_reports_without_writing(messy: Path) -> None:
    before = messy.read_text()
    code, out = run("fmt", "--check", str(messy))
    assert code == 1 and "would reformat" in out
    assert messy.read_text() == before


def test_fmt_diff_prints_a_unified_diff(messy: Path) -> None:
    code, out = run("fmt", "--diff", str(messy))
    assert code == 0 and out.startswith("---") and "+grammar g" in out


def test_fmt_rewrites_then_is_clean(messy: Path) -> None:
    assert run("fmt", str(messy))[0] == 0
    assert messy.read_text().startswith("rg 1\ngrammar g\n")
    assert run("fmt", "--check", str(messy))[0] == 0


def test_fmt_refuses_a_file_with_errors(tmp_path: Path) -> None:
    path = tmp_path / "bad.rg"
    path.write_text("rg 1\nrule r: s t\n")
    code, out = run("fmt", str(path))
    assert code == 1 and "not formatted" in out
    assert path.read_text() == "rg 1\nrule r: s t\n"
