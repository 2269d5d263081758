"""The ``constraint`` actuator model: the original's motor as a constraint solved with contacts.

Bullet's motor is a row of the same solve as the contacts, so a joint that carries the robot
holds its target; MuJoCo's actuators are forces applied before the contacts are solved, so the
``bullet`` model's joints give way under load until their (inertia-scaled, soft) springs carry
it. The ``constraint`` model drives each hinge through a joint equality to a dial (see
rgdsl.mjcf.actuators); its step responses are checked against the motor law in
test_motor_reference.py.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from rgdsl.mjcf import ActuatorConfig, compile_model, names
from rgdsl.terrain import load_terrain


def hinge_positions(model: mujoco.MjModel, data: mujoco.MjData, robot) -> np.ndarray:
    joints = [
        mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, names.hinge_name(link.index))
        for link in robot.dof_links
    ]
    return data.qpos[model.jnt_qposadr[joints]]


def test_each_motor_drives_a_geomless_dial_tied_to_its_hinge_by_an_equality(quadruped) -> None:
    model = compile_model(quadruped, None, config=ActuatorConfig(model="constraint"))
    assert model.nu == len(quadruped.dof_links) == model.neq
    for link in quadruped.dof_links:
        actuator = mujoco.mj_name2id(
            model, mujoco.mjtObj.mjOBJ_ACTUATOR, names.actuator_name(link.index)
        )
        dial = model.actuator_trnid[actuator, 0]
        assert mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, dial) == names.dial_name(
            link.index
        )
        assert model.body_geomnum[model.jnt_bodyid[dial]] == 0  # nothing to collide with
        equality = mujoco.mj_name2id(
            model, mujoco.mjtObj.mjOBJ_EQUALITY, names.motor_equality_name(link.index)
        )
        assert model.eq_type[equality] == mujoco.mjtEq.mjEQ_JOINT
        assert model.eq_obj2id[equality] == dial
    # The dials' explicit gains need the explicit (semi-implicit Euler) integrator.
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_EULER


def test_a_loaded_joint_holds_its_target_where_the_bullet_servo_gives_way(quadruped) -> None:
    # Standing on flat ground with zero targets for one second: the legs carry the body.
    sag = {}
    for model_name in ("bullet", "constraint"):
        model = compile_model(
            quadruped, load_terrain("flat"), config=ActuatorConfig(model=model_name)
        )
        data = mujoco.MjData(model)
        mujoco.mj_step(model, data, nstep=240)
        sag[model_name] = np.abs(hinge_positions(model, data, quadruped)).max()
    assert sag["constraint"] < 0.002  # radians (measured 0.0004; bullet 0.14)
    assert sag["bullet"] > 5 * sag["constraint"]


def test_the_constraint_model_has_its_own_store_identity() -> None:
    from rgdsl.app.evaluator import SimEvaluator

    constraint = SimEvaluator("flat", "quick", actuator="constraint").identity()
    assert constraint["actuator"]["model"] == "constraint"
    assert constraint != SimEvaluator("flat", "quick", actuator="bullet").identity()
    assert constraint != SimEvaluator("flat", "quick", actuator="servo").identity()


def test_a_result_records_the_constraint_model(quadruped) -> None:
    from rgdsl.exec.evaluate import EvalResult, build_model, evaluate

    result = evaluate(quadruped, terrain="flat", profile="tiny", actuator="constraint", nthread=1)
    assert result.actuator["model"] == "constraint"
    replay = build_model(
        quadruped, "flat", actuator=EvalResult.from_json(result.to_json()).actuator
    )
    assert replay.neq == len(quadruped.dof_links)


def test_the_dm_control_walker_refuses_the_constraint_level_models(quadruped) -> None:
    from rgdsl.diag import ConfigError
    from rgdsl.envs.walker import RgdslWalker

    with pytest.raises(ConfigError, match="Euler integrator"):
        RgdslWalker(quadruped, config=ActuatorConfig(model="clutch"))
