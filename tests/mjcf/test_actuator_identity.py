"""The actuator model is part of what a result measures: recorded, and never mixed in a store."""

from __future__ import annotations

import numpy as np
import pytest
import robots

from rgdsl.diag import ConfigError
from rgdsl.mjcf import ActuatorConfig


def test_two_actuator_models_give_two_store_identities() -> None:
    from rgdsl.app.evaluator import SimEvaluator

    bullet = SimEvaluator("flat", "quick", actuator="bullet").identity()
    servo = SimEvaluator("flat", "quick", actuator="servo").identity()
    assert bullet != servo
    assert bullet["actuator"]["model"] == "bullet" and servo["actuator"]["model"] == "servo"
    assert SimEvaluator("flat", "quick").identity() == bullet  # the default is recorded too


def test_a_result_records_its_actuator_model_and_replays_with_it() -> None:
    from rgdsl.exec.evaluate import EvalResult, build_model, evaluate

    robot = robots.quadruped()
    result = evaluate(robot, terrain="flat", profile="tiny", actuator="servo", nthread=1)
    assert result.actuator == ActuatorConfig(model="servo").to_dict()
    again = EvalResult.from_json(result.to_json())
    assert again.actuator == result.actuator
    replay = build_model(robot, "flat", actuator=again.actuator)
    assert np.allclose(replay.actuator_biasprm[:, 2], -ActuatorConfig().kv)


def test_an_unknown_actuator_model_or_field_is_a_config_error() -> None:
    with pytest.raises(ConfigError, match="bullet, servo"):
        ActuatorConfig.of("stiff")
    with pytest.raises(ConfigError, match="unknown actuator field"):
        ActuatorConfig.of({"model": "servo", "gain": 3})
