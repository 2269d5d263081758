"""The reward follows the frame convention: upright and still scores 4."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from rgdsl.control import MPPIConfig, StateLayout, step_rewards
from rgdsl.diag import EvaluationError
from rgdsl.envs.reward import forward_reward

CONFIG = MPPIConfig()


def _state(model, qpos=None, qvel=None):
    data = mujoco.MjData(model)
    if qpos is not None:
        data.qpos[:] = qpos
    if qvel is not None:
        data.qvel[:] = qvel
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    out = np.empty(mujoco.mj_stateSize(model, spec))
    mujoco.mj_getState(model, data, out, spec)
    return out


def test_upright_still_robot_scores_four(quadruped):
    layout = StateLayout.from_model(quadruped)
    assert step_rewards(_state(quadruped), layout, CONFIG) == pytest.approx(4.0)


def test_forward_speed_adds_twice_the_velocity(quadruped):
    qvel = np.zeros(quadruped.nv)
    qvel[0] = 1.0
    layout = StateLayout.from_model(quadruped)
    assert step_rewards(_state(quadruped, qvel=qvel), layout, CONFIG) == pytest.approx(6.0)


def _random_poses(model, rng, count):
    """``count`` random root orientations and velocities, kinematics done: (data, qpos, qvel)."""
    data = mujoco.MjData(model)
    for _ in range(count):
        qpos = model.qpos0.copy()
        quat = rng.normal(size=4)
        qpos[3:7] = quat / np.linalg.norm(quat)
        qvel = rng.normal(size=model.nv)
        data.qpos[:], data.qvel[:] = qpos, qvel
        mujoco.mj_kinematics(model, data)
        yield data, qpos, qvel


def test_reward_matches_the_rotation_matrix_of_any_pose(quadruped):
    rng = np.random.default_rng(0)
    layout = StateLayout.from_model(quadruped)
    for data, qpos, qvel in _random_poses(quadruped, rng, 5):
        rot = data.xmat[1].reshape(3, 3)
        expected = -2 * rot[0, 0] + 2 * rot[2, 1] + 2 * qvel[0]
        got = step_rewards(_state(quadruped, qpos, qvel), layout, CONFIG)
        assert got == pytest.approx(expected)


def test_the_environments_score_every_state_as_the_evaluation_does(quadruped):
    """Two implementations of one reward (MPPI's, on state rows; dm_control's, on xmat) with
    the weights from one place: they agree on any pose and velocity, in a real model."""
    rng = np.random.default_rng(1)
    layout = StateLayout.from_model(quadruped)
    for data, qpos, qvel in _random_poses(quadruped, rng, 8):
        mppi = step_rewards(_state(quadruped, qpos, qvel), layout, CONFIG)
        assert forward_reward(data.xmat[1], data.qvel[0:3]) == pytest.approx(mppi, abs=1e-12)


def test_rewards_are_computed_for_a_whole_batch_of_states(quadruped):
    layout = StateLayout.from_model(quadruped)
    states = np.tile(_state(quadruped), (3, 5, 1))
    np.testing.assert_allclose(step_rewards(states, layout, CONFIG), np.full((3, 5), 4.0))


def test_a_model_without_a_free_joint_has_no_reward():
    model = mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><body><joint type='hinge'/><geom size='0.1'/></body>"
        "</worldbody></mujoco>"
    )
    with pytest.raises(EvaluationError, match="0 free joints"):
        StateLayout.from_model(model)
