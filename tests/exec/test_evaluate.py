"""evaluate(): a design becomes a reproducible, serialisable result."""

from __future__ import annotations

from unittest import mock

import numpy as np
import pytest

from rgdsl.diag import ConfigError, DesignFileError
from rgdsl.exec import EvalResult, evaluate, load_result
from rgdsl.exec.evaluate import resolve_config


def test_a_real_design_gets_a_valid_reward_on_flat_ground(frozen_lake):
    result = evaluate(frozen_lake, terrain="flat", profile="tiny", nthread=1)
    assert result.valid and result.reason == ""
    assert 3.0 < result.reward < 6.0
    assert result.controls.shape == (result.config["episode"], 10)
    assert result.sim_steps > 0 and result.wall_time > 0


def test_result_records_every_constant_and_is_identical_across_threads(frozen_lake):
    one = evaluate(frozen_lake, profile="tiny", seed=3, nthread=1)
    two = evaluate(frozen_lake, profile="tiny", seed=3, nthread=2)
    assert one.reward == two.reward
    np.testing.assert_array_equal(one.controls, two.controls)
    assert one.config["seed"] == 3 and one.config["samples"] == 4
    assert one.config["nthread"] == 1 and two.config["nthread"] == 2


def test_json_round_trip_keeps_the_replayable_controls(frozen_lake, tmp_path):
    result = evaluate(frozen_lake, profile="tiny", nthread=1)
    path = tmp_path / "result.json"
    path.write_text(result.to_json())
    back = load_result(path)
    assert back.reward == result.reward and back.config == result.config
    np.testing.assert_array_equal(back.controls, result.controls)
    assert back.control_interval == 16


def test_overrides_reach_the_controller(frozen_lake):
    result = evaluate(frozen_lake, profile="tiny", overrides={"episode": "2"}, nthread=1)
    assert result.controls.shape[0] == 2


def test_bad_override_is_a_config_error(frozen_lake):
    with pytest.raises(ConfigError, match="Fields:"):
        evaluate(frozen_lake, profile="tiny", overrides={"horizn": "8"})


def test_self_colliding_design_is_invalid_and_not_simulated(frozen_lake):
    from rgdsl.mjcf.compile import InvalidDesign

    invalid = InvalidDesign("the design collides with itself at its start pose: link 1 ...")
    with (
        mock.patch("rgdsl.mjcf.compile.check_design", autospec=True, return_value=invalid),
        mock.patch("rgdsl.control.mppi.run_episode", autospec=True) as run,
    ):
        result = evaluate(frozen_lake, profile="tiny")
    assert not result.valid and "collides with itself" in result.reason
    assert result.reward is None and result.sim_steps == 0
    run.assert_not_called()


def test_wall_terrain_hint_sets_the_paper_horizon_to_32():
    from rgdsl.terrain import load_terrain

    assert resolve_config("paper", {}, terrain=load_terrain("wall")).horizon == 32
    assert resolve_config("paper", {}, terrain=load_terrain("flat")).horizon == 16
    explicit = resolve_config("paper", {"horizon": "8"}, terrain=load_terrain("wall"))
    assert explicit.horizon == 8


def test_a_foreign_json_file_is_refused():
    with pytest.raises(DesignFileError, match="not an rgdsl evaluation result"):
        EvalResult.from_json('{"format": "something-else"}', source="x.json")


def test_invalid_results_serialise_without_a_reward():
    back = EvalResult.from_json(EvalResult(reward=None, valid=False, reason="r").to_json())
    assert back.reward is None and not back.valid and back.reason == "r"


def test_a_loaded_design_file_and_its_graph_evaluate_alike(standard, frozen_lake_text, tmp_path):
    from rgdsl.derive import replay_indices
    from rgdsl.derive.designfile import load_design, save_design

    path = tmp_path / "design.json"
    indices = [int(x) for x in frozen_lake_text.split(",")]
    save_design(path, standard, replay_indices(standard, indices))
    design = load_design(path)
    a = evaluate(design, profile="tiny", nthread=1)
    b = evaluate(design.graph, profile="tiny", nthread=1)
    assert a.valid and a.reward == b.reward


@pytest.mark.slow
def test_quick_profile_is_thread_count_independent_on_a_real_design(frozen_lake):
    one = evaluate(frozen_lake, profile="quick", seed=1, nthread=1)
    two = evaluate(frozen_lake, profile="quick", seed=1, nthread=2)
    assert one.valid and one.reward == two.reward
    np.testing.assert_array_equal(one.controls, two.controls)


def test_a_partial_design_is_an_error_naming_the_problem(standard):
    from rgdsl.derive import replay, replay_indices
    from rgdsl.diag import DeriveError

    partial = replay(standard, replay_indices(standard, [0, 1]))
    with pytest.raises(DeriveError, match="partial"):
        evaluate(partial, profile="tiny")
