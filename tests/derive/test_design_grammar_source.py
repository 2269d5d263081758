"""Design files remember the grammar file they came from, so one's own grammar is found again."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner
from derive_fixtures import compiled_standard
from rgdsl.cli.main import main

from rgdsl.derive.designfile import load_design

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def own_grammar(tmp_path: Path) -> Path:
    """The standard grammar under another name: a grammar that is not shipped."""
    compiled_standard()
    text = (ROOT / "grammars" / "standard.rg").read_text()
    path = tmp_path / "grammars" / "hexapod.rg"
    path.parent.mkdir()
    path.write_text(text.replace("grammar standard", "grammar hexapod", 1))
    return path


def _rgc(*args: str):
    return CliRunner().invoke(main, list(args))


@pytest.fixture
def design(own_grammar: Path, tmp_path: Path) -> Path:
    path = tmp_path / "designs" / "d.json"
    path.parent.mkdir()
    result = _rgc("derive", str(own_grammar), "--indices", "0,1", "-o", str(path))
    assert result.exit_code == 0, result.output
    return path


def test_the_file_records_the_grammar_path_and_text_digest(design: Path, own_grammar: Path) -> None:
    import hashlib

    data = json.loads(design.read_text())
    assert data["version"] == 2
    assert data["grammar"]["source"] == {
        "path": str(own_grammar.resolve()),
        "sha256": hashlib.sha256(own_grammar.read_bytes()).hexdigest(),
    }
    assert load_design(design).grammar_source.path == str(own_grammar.resolve())


def test_show_steps_finds_the_recorded_grammar_from_anywhere(
    design: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    result = _rgc("show", str(design), "--steps")
    assert result.exit_code == 0, result.output
    assert result.output.count("digraph") == 3  # the start and both steps


def test_a_grammar_moved_along_with_the_design_is_found_beside_it(
    design: Path, own_grammar: Path
) -> None:
    shutil.move(own_grammar, design.parent / own_grammar.name)
    assert _rgc("show", str(design), "--steps").exit_code == 0


def test_a_lost_grammar_is_an_error_that_names_the_flag(design: Path, own_grammar: Path) -> None:
    own_grammar.unlink()
    result = _rgc("show", str(design), "--steps")
    assert result.exit_code == 1
    assert f"{own_grammar.resolve()}: not found" in result.output
    assert "--grammar FILE.rg" in result.output and "Traceback" not in result.output


def test_an_edited_grammar_is_not_taken_for_the_recorded_one(
    design: Path, own_grammar: Path
) -> None:
    own_grammar.write_text(own_grammar.read_text().replace("max_steps 40", "max_steps 39"))
    result = _rgc("show", str(design), "--steps")
    assert result.exit_code == 1
    assert "changed since" in result.output and "--force" in result.output


def test_a_version_1_file_without_a_source_still_reads(design: Path) -> None:
    data = json.loads(design.read_text())
    data["version"] = 1
    del data["grammar"]["source"]
    old = design.with_name("old.json")
    old.write_text(json.dumps(data))
    loaded = load_design(old)
    assert loaded.grammar_source is None and loaded.derivation.grammar_name == "hexapod"
    result = _rgc("show", str(old), "--steps")
    assert result.exit_code == 1 and "--grammar FILE.rg" in result.output


def test_a_version_1_file_may_not_carry_a_source(design: Path) -> None:
    data = json.loads(design.read_text())
    data["version"] = 1
    bad = design.with_name("bad.json")
    bad.write_text(json.dumps(data))
    result = _rgc("inspect", str(bad))
    assert result.exit_code == 1 and "grammar.source" in result.output
