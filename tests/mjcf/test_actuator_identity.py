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


def test_the_contact_model_is_part_of_the_store_identity(monkeypatch) -> None:
    """Results simulated with another friction cone or contact softness are never reused."""
    import rgdsl.mjcf.constants as constants
    from rgdsl.app.evaluator import SimEvaluator

    default = SimEvaluator("flat", "quick").identity()
    # MuJoCo's softness is left out, so stores made before these settings keep their identity
    assert default["contact"] == {"cone": "pyramidal", "noslip_iterations": 0}
    changes = {
        "CONE": "elliptic",
        "NOSLIP_ITERATIONS": 10,
        "IMPRATIO": 10.0,
        "CONTACT_SOLREF": (-11520.0, -240.0),  # Bullet's contact law (docs/fidelity.md)
        "CONTACT_SOLIMP": (0.99, 0.99, 0.001, 0.5, 2.0),
    }
    for name, value in changes.items():
        with monkeypatch.context() as patch:
            patch.setattr(constants, name, value)
            assert SimEvaluator("flat", "quick").identity()["contact"] != default["contact"], name


def test_the_emitted_model_uses_the_recorded_contact_model() -> None:
    """Every robot and terrain geom and every explicit pair carries the recorded softness."""
    import dataclasses

    import mujoco

    import rgdsl.mjcf.constants as constants
    from rgdsl.exec.evaluate import build_model

    robot = robots.quadruped()
    model = build_model(robot, "flat")
    assert model.opt.cone == getattr(mujoco.mjtCone, f"mjCONE_{constants.CONE.upper()}")
    assert model.opt.noslip_iterations == constants.NOSLIP_ITERATIONS
    assert model.opt.impratio == constants.IMPRATIO
    assert np.allclose(model.geom_solref, constants.CONTACT_SOLREF)
    assert np.allclose(model.geom_solimp, constants.CONTACT_SOLIMP)
    # links of two frictions: the robot-terrain contacts become explicit pairs
    slippery = dataclasses.replace(robot.links[1], friction=0.3)
    mixed = dataclasses.replace(robot, links=(robot.links[0], slippery, *robot.links[2:]))
    paired = build_model(mixed, "flat")
    assert paired.npair > 0
    assert np.allclose(paired.pair_solref, constants.CONTACT_SOLREF)
    assert np.allclose(paired.pair_solimp, constants.CONTACT_SOLIMP)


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
