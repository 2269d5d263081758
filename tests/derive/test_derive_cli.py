"""The derive-stage commands through click's CliRunner: derive, inspect, count, show."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner
from derive_fixtures import FROZEN_LAKE, compiled_standard
from rgdsl.cli.main import main

INDICES = ",".join(map(str, FROZEN_LAKE))


@pytest.fixture(autouse=True)
def _needs_compiler() -> None:
    compiled_standard()  # skips while `rgdsl.lang.load_grammar` does not exist


def run(*args: str):
    return CliRunner().invoke(main, list(args), catch_exceptions=False)


@pytest.fixture
def design(tmp_path: Path) -> Path:
    path = tmp_path / "frozen.json"
    assert run("derive", "standard", "--indices", INDICES, "-o", str(path)).exit_code == 0
    return path


@pytest.mark.parametrize("command", ["derive", "inspect", "count", "show"])
def test_help(command: str) -> None:
    result = run(command, "--help")
    assert result.exit_code == 0 and "Usage" in result.output


def test_derive_prints_a_summary() -> None:
    result = run("derive", "standard", "--indices", INDICES)
    assert result.exit_code == 0
    assert "steps     25" in result.output and "complete  yes" in result.output
    assert "9 nodes, 9 edges" in result.output


def test_derive_by_rule_names_with_match_index() -> None:
    result = run("derive", "standard", "--rules", "make_robot,append_body,make_body_with_legs@1")
    assert result.exit_code == 0
    assert "make_body_with_legs@1" in result.output and "complete  no" in result.output
    assert "body x1" in result.output


def test_derive_random_is_reproducible() -> None:
    a = run("derive", "standard", "--random", "--seed", "4").output
    assert a == run("derive", "standard", "--random", "--seed", "4").output


def test_derive_writes_a_design_file_and_refuses_to_overwrite(design: Path) -> None:
    assert json.loads(design.read_text())["complete"] is True
    again = CliRunner().invoke(main, ["derive", "standard", "--indices", "0", "-o", str(design)])
    assert again.exit_code == 1 and "--force" in again.output


def test_derive_bad_step_is_one_clear_error() -> None:
    result = CliRunner().invoke(main, ["derive", "standard", "--rules", "make_robot,end_limb"])
    assert result.exit_code == 1
    assert "step 2: rule 'end_limb'" in result.output and "Traceback" not in result.output


def test_derive_needs_exactly_one_source() -> None:
    result = CliRunner().invoke(main, ["derive", "standard", "--indices", "0", "--random"])
    assert result.exit_code == 1 and "exactly one" in result.output


def test_inspect_lists_links_and_mass(design: Path) -> None:
    result = run("inspect", str(design))
    assert result.exit_code == 0
    assert "14 links, 10 DOF" in result.output and "total mass 1.5500 kg" in result.output


def test_inspect_json(design: Path) -> None:
    data = json.loads(run("inspect", str(design), "--json").output)
    assert data["dof"] == 10 and data["joints"] == {"fixed": 3, "free": 1, "hinge": 10}
    assert len(data["per_link"]) == data["links"] == 14


def test_inspect_bad_file_is_a_clear_error(tmp_path: Path) -> None:
    bad = tmp_path / "x.json"
    bad.write_text("[]")
    result = CliRunner().invoke(main, ["inspect", str(bad)])
    assert result.exit_code == 1 and "not an rgdsl design file" in result.output


def test_count_small_budget_with_cross_check() -> None:
    result = run("count", "standard", "--max-steps", "5", "--enumerate")
    assert result.exit_code == 0
    assert result.output.startswith("1 distinct complete designs")
    assert "cross-check: OK" in result.output


def test_count_reports_minimal_steps() -> None:
    result = run("count", "standard", "--max-steps", "7")
    assert "17 distinct" in result.output and "by minimal steps: 4: 1, 7: 16" in result.output


def test_show_rule_is_dot_with_both_sides() -> None:
    result = run("show", "standard", "append_body")
    assert result.exit_code == 0
    assert "cluster_L" in result.output and "cluster_R" in result.output
    assert "darkgreen" in result.output  # the created body


def test_show_unknown_rule_lists_rules() -> None:
    result = CliRunner().invoke(main, ["show", "standard", "nope"])
    assert result.exit_code == 1 and "Available: make_robot" in result.output


def test_show_design_and_steps(design: Path, tmp_path: Path) -> None:
    assert "digraph" in run("show", str(design)).output
    out = tmp_path / "steps.dot"
    result = run("show", str(design), "--steps", "-o", str(out))
    assert result.exit_code == 0 and len(list(tmp_path.glob("steps-*.dot"))) == 26


@pytest.mark.skipif(shutil.which("dot") is None, reason="Graphviz `dot` is not installed")
def test_show_renders_png(design: Path, tmp_path: Path) -> None:
    out = tmp_path / "design.png"
    assert run("show", str(design), "-o", str(out)).exit_code == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
