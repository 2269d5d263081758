"""The contact model is chosen per evaluation, recorded in every result, never mixed in a store."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import robots

from rgdsl.diag import ConfigError
from rgdsl.mjcf import CONTACT_MODELS, ContactConfig


def test_the_default_is_mujocos_own_contact_model() -> None:
    import mujoco

    spec = mujoco.MjSpec()
    model = spec.compile()
    default = ContactConfig()
    assert default.cone == "pyramidal" and default.noslip_iterations == 0
    assert default.impratio == model.opt.impratio
    assert CONTACT_MODELS["mujoco"] == default and default.name == "mujoco"


def test_the_store_identity_leaves_mujocos_softness_out() -> None:
    """So every store made before the softness settings existed keeps its identity."""
    from rgdsl.app.evaluator import SimEvaluator

    assert SimEvaluator("flat", "quick").identity()["contact"] == {
        "cone": "pyramidal",
        "noslip_iterations": 0,
    }


@pytest.mark.parametrize("name", [n for n in CONTACT_MODELS if n != "mujoco"])
def test_every_other_contact_model_is_another_store_identity(name: str) -> None:
    from rgdsl.app.evaluator import SimEvaluator

    default = SimEvaluator("flat", "quick").identity()
    other = SimEvaluator("flat", "quick", contact=name).identity()
    assert other["contact"] != default["contact"]
    assert ContactConfig.of(other["contact"]) == CONTACT_MODELS[name]  # the record is complete


@pytest.mark.parametrize("name", list(CONTACT_MODELS))
def test_the_emitted_model_carries_the_contact_model_everywhere(name: str) -> None:
    """Every robot and terrain geom and every explicit pair, and the model options."""
    import mujoco

    from rgdsl.exec.evaluate import build_model

    contact = CONTACT_MODELS[name]
    robot = robots.quadruped()
    model = build_model(robot, "flat", contact=name)
    assert model.opt.cone == getattr(mujoco.mjtCone, f"mjCONE_{contact.cone.upper()}")
    assert model.opt.noslip_iterations == contact.noslip_iterations
    assert model.opt.impratio == contact.impratio
    assert np.allclose(model.geom_solref, contact.solref)
    assert np.allclose(model.geom_solimp, contact.solimp)
    # links of two frictions: the robot-terrain contacts become explicit pairs
    slippery = dataclasses.replace(robot.links[1], friction=0.3)
    mixed = dataclasses.replace(robot, links=(robot.links[0], slippery, *robot.links[2:]))
    paired = build_model(mixed, "flat", contact=contact)
    assert paired.npair > 0
    assert np.allclose(paired.pair_solref, contact.solref)
    assert np.allclose(paired.pair_solimp, contact.solimp)


def test_a_result_records_its_contact_model_and_replays_with_it() -> None:
    from rgdsl.exec.evaluate import EvalResult, build_model, evaluate

    robot = robots.quadruped()
    result = evaluate(robot, terrain="flat", profile="tiny", contact="hard", nthread=1)
    assert ContactConfig.of(result.contact) == CONTACT_MODELS["hard"]
    again = EvalResult.from_json(result.to_json())
    assert again.contact == result.contact
    replay = build_model(robot, "flat", contact=again.contact)
    assert np.allclose(replay.geom_solref, CONTACT_MODELS["hard"].solref)


def test_a_result_from_before_contacts_were_recorded_replays_with_the_default() -> None:
    from rgdsl.exec.evaluate import EvalResult, evaluate

    result = evaluate(robots.quadruped(), terrain="flat", profile="tiny", nthread=1)
    old = result.to_dict()
    del old["contact"]
    assert EvalResult.from_dict(old).contact == {}
    assert ContactConfig.of(EvalResult.from_dict(old).contact or None) == ContactConfig()


def test_the_contact_model_changes_the_simulation() -> None:
    """A test of the tests above: the settings reach MuJoCo's solver."""
    from rgdsl.exec.evaluate import evaluate

    robot = robots.quadruped()
    soft = evaluate(robot, terrain="flat", profile="tiny", nthread=1, seed=1)
    hard = evaluate(robot, terrain="flat", profile="tiny", nthread=1, seed=1, contact="hard")
    assert soft.reward != hard.reward


@pytest.mark.parametrize(
    ("value", "words"),
    [
        ("icy", "unknown contact model 'icy'"),
        ({"cone": "round"}, "must be 'pyramidal' or 'elliptic'"),
        ({"noslip_iterations": -1}, "whole number >= 0"),
        ({"impratio": 0.5}, "impratio must be >= 1"),
        ({"solref": [1.0]}, "solref needs 2 numbers"),
        ({"friction": 1.0}, "unknown contact field(s) friction"),
    ],
)
def test_a_bad_contact_model_is_a_config_error_naming_it(value: object, words: str) -> None:
    with pytest.raises(ConfigError, match=words.replace("(", r"\(").replace(")", r"\)")):
        ContactConfig.of(value)
