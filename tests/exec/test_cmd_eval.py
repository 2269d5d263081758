"""``rgc eval`` on the tiny profile, through click's CliRunner."""

from __future__ import annotations

import json

from click.testing import CliRunner
from rgdsl.cli.main import main


def _run(*args: str):
    return CliRunner().invoke(main, ["eval", *args], catch_exceptions=False)


def test_eval_prints_reward_validity_speed_and_time(standard, frozen_lake_text):
    out = _run("standard", "--indices", frozen_lake_text, "--profile", "tiny", "-j", "1")
    assert out.exit_code == 0, out.output
    assert "(valid)" in out.output and "steps/s" in out.output and "wall time" in out.output


def test_eval_writes_a_replayable_result_file(standard, frozen_lake_text, tmp_path):
    target = tmp_path / "r.json"
    args = ("standard", "--indices", frozen_lake_text, "--profile", "tiny", "-o", str(target))
    out = _run(*args, "--set", "episode=2", "--seed", "5")
    assert out.exit_code == 0, out.output
    data = json.loads(target.read_text())
    assert data["seed"] == 5 and len(data["controls"]) == 2 and data["control_interval"] == 16


def test_unknown_set_field_is_one_error_paragraph(standard, frozen_lake_text):
    out = _run("standard", "--indices", frozen_lake_text, "--profile", "tiny", "--set", "x=1")
    assert out.exit_code == 1
    assert "'x' is not an MPPI config field" in out.output
    assert "Traceback" not in out.output


def test_set_without_equals_is_an_error(standard, frozen_lake_text):
    out = _run("standard", "--indices", frozen_lake_text, "--set", "samples")
    assert out.exit_code == 1 and "FIELD=VALUE" in out.output


def test_grammar_without_a_derivation_is_an_error(standard):
    out = _run("standard", "--profile", "tiny")
    assert out.exit_code == 1 and "--rules" in out.output


def test_partial_design_is_an_error(standard):
    out = _run("standard", "--indices", "0", "--profile", "tiny")
    assert out.exit_code == 1 and "nonterminals" in out.output


def test_eval_reads_a_design_file(standard, frozen_lake_text, tmp_path):
    from rgdsl.derive import replay_indices
    from rgdsl.derive.designfile import save_design

    indices = [int(x) for x in frozen_lake_text.split(",")]
    path = tmp_path / "design.json"
    save_design(path, standard, replay_indices(standard, indices))
    out = _run(str(path), "--profile", "tiny", "-j", "1")
    assert out.exit_code == 0, out.output
    assert "(valid)" in out.output


def test_same_seed_gives_the_same_reward_line(standard, frozen_lake_text):
    args = ("standard", "--indices", frozen_lake_text, "--profile", "tiny")
    first = _run(*args, "-j", "1").output.splitlines()[0]
    second = _run(*args, "-j", "2").output.splitlines()[0]
    assert first == second


def test_missing_design_file_is_one_error_paragraph(tmp_path):
    out = _run(str(tmp_path / "nope.json"), "--profile", "tiny")
    assert out.exit_code == 1 and "nope.json" in out.output and "Traceback" not in out.output
