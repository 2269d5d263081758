"""The dm_env environment: specs, stepping, episode length and the original's reward."""

from __future__ import annotations

import dm_env
import numpy as np
import pytest
import robots

from rgdsl.envs import forward_reward, make_env
from rgdsl.mjcf import InvalidDesign


@pytest.fixture
def env(quadruped):
    return make_env(quadruped, "flat", episode_steps=4)


def test_specs_describe_joint_targets_and_proprioception(env, quadruped) -> None:
    assert env.action_spec().shape == (quadruped.dof,)
    spec = env.observation_spec()
    assert list(spec) == [
        "joint_pos",
        "joint_vel",
        "base_pos",
        "base_quat",
        "base_linvel",
        "base_angvel",
    ]
    first = env.reset()
    assert first.first()
    for name, array_spec in spec.items():
        array_spec.validate(first.observation[name])


def test_an_upright_robot_standing_still_scores_four_per_step(env, quadruped) -> None:
    env.reset()
    step = env.step(np.zeros(quadruped.dof))
    assert step.reward == pytest.approx(4.0, abs=0.05)


def test_the_episode_ends_after_episode_steps(env, quadruped) -> None:
    env.reset()
    kinds = [env.step(np.zeros(quadruped.dof)).step_type for _ in range(4)]
    assert kinds == [dm_env.StepType.MID] * 3 + [dm_env.StepType.LAST]
    assert env.step(np.zeros(quadruped.dof)).first()  # auto-reset


def test_reset_returns_to_the_start_pose(env, quadruped) -> None:
    start = env.reset().observation["base_pos"]
    for _ in range(3):
        env.step(np.full(quadruped.dof, 0.3))
    assert env.reset().observation["base_pos"] == pytest.approx(start)


def test_a_self_colliding_design_gets_no_environment() -> None:
    with pytest.raises(InvalidDesign):
        make_env(robots.folded_leg())


def test_reward_rewards_forward_speed_and_punishes_tipping() -> None:
    upright = np.array([[-1, 0, 0], [0, 0, 1], [0, 1, 0]], dtype=float)  # root x -> -x, y -> +z
    assert forward_reward(upright, np.zeros(3)) == pytest.approx(4.0)
    assert forward_reward(upright.ravel(), np.array([1.0, 0.5, 0.0])) == pytest.approx(6.0)
    on_its_back = np.array([[-1, 0, 0], [0, 0, -1], [0, -1, 0]], dtype=float)
    assert forward_reward(on_its_back, np.zeros(3)) == pytest.approx(0.0)
    turned_around = np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]], dtype=float)
    assert forward_reward(turned_around, np.zeros(3)) == pytest.approx(0.0)


def test_reward_is_vectorised_over_states() -> None:
    upright = np.array([-1, 0, 0, 0, 0, 1, 0, 1, 0], dtype=float)
    rewards = forward_reward(np.tile(upright, (5, 1)), np.tile([0.5, 0, 0], (5, 1)))
    assert rewards == pytest.approx(np.full(5, 5.0))


def test_an_environment_can_be_made_from_a_design_file(
    frozen_lake_design, frozen_lake_robot
) -> None:
    env = make_env(frozen_lake_design, "frozen_lake", episode_steps=1)
    assert env.action_spec().shape == (frozen_lake_robot.dof,)
    assert env.step(np.zeros(frozen_lake_robot.dof)).first()


def test_an_environment_takes_the_contact_model_of_an_evaluation() -> None:
    import mujoco

    physics = make_env(robots.quadruped(), contact="elliptic").physics
    assert physics.model.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
    assert physics.model.opt.noslip_iterations == 10
    default = make_env(robots.quadruped()).physics
    assert default.model.opt.cone == mujoco.mjtCone.mjCONE_PYRAMIDAL
