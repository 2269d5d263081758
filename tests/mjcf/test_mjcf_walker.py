"""The dm_control locomotion Walker drops into stock composer tasks and arenas."""

from __future__ import annotations

import numpy as np
import pytest


@pytest.fixture
def corridor_env(quadruped):
    from dm_control import composer
    from dm_control.locomotion.arenas import floors
    from dm_control.locomotion.tasks import corridors

    from rgdsl.envs.walker import RgdslWalker

    walker = RgdslWalker(quadruped)
    task = corridors.RunThroughCorridor(
        walker,
        floors.Floor(),
        target_velocity=1.0,
        physics_timestep=1 / 240,
        control_timestep=16 / 240,
        contact_termination=False,
    )
    walker.observables.egocentric_camera.enabled = False  # needs GL; not under test here
    return composer.Environment(task, time_limit=1.0, random_state=0), walker


def test_the_walker_runs_in_a_stock_corridor_task(corridor_env, quadruped) -> None:
    env, walker = corridor_env
    first = env.reset()
    assert first.observation["rgdsl/joints_pos"].shape[-1] == quadruped.dof
    start = env.physics.bind(walker.root_body).xpos.copy()
    for _ in range(10):
        step = env.step(np.zeros(env.action_spec().shape))
    end = env.physics.bind(walker.root_body).xpos
    assert abs(end[2] - start[2]) < 0.03 and abs(end[0] - start[0]) < 0.02  # stands still
    assert np.isfinite(step.reward)


def test_the_walker_keeps_the_originals_timestep_and_servos(corridor_env, quadruped) -> None:
    env, walker = corridor_env
    env.reset()
    assert env.physics.model.opt.timestep == pytest.approx(1 / 240)
    assert env.action_spec().shape == (quadruped.dof,)
    assert len(walker.end_effectors) == 4  # the four lower legs
