"""Dynamics sanity: with zero joint targets a four-legged design stands on flat ground."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from rgdsl.envs import forward_reward
from rgdsl.mjcf import compile_model
from rgdsl.terrain import load_terrain


def test_a_quadruped_stands_for_two_seconds_with_zero_targets(quadruped) -> None:
    model = compile_model(quadruped, load_terrain("flat"))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    start = data.qpos[:3].copy()
    heights = []
    for _ in range(round(2.0 / model.opt.timestep)):
        mujoco.mj_step(model, data)
        heights.append(data.qpos[2])
    assert max(abs(h - start[2]) for h in heights) < 0.03
    assert np.linalg.norm(data.qpos[:2] - start[:2]) < 0.02
    assert forward_reward(data.xmat[1], data.qvel[:3]) > 3.95  # still upright and heading +x


def test_motors_saturate_at_the_torque_limit(quadruped) -> None:
    model = compile_model(quadruped, load_terrain("flat"))
    data = mujoco.MjData(model)
    data.ctrl[:] = 10.0  # far enough from the start pose for the lightest link's motor
    mujoco.mj_step(model, data)
    assert np.abs(data.actuator_force) == pytest.approx(np.full(model.nu, 1.0))
