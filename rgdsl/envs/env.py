"""A ``dm_env`` environment around one robot on one terrain, stepping like the original.

Each :meth:`RobotEnv.step` applies the action (one joint target per hinge, in DOF order, not
clipped, as in the original) for ``control_interval`` sim steps of 1/240 s and returns the
*mean* per-sim-step reward of :func:`~rgdsl.envs.reward.forward_reward` over them, so the
mean reward over an episode equals the original's evaluation result (docs/compatibility.md
§4.1: mean over 2048 sim steps with 16-step control and 128 control steps).

Observations (``collections.OrderedDict`` of float64 arrays):
``joint_pos`` (nu,), ``joint_vel`` (nu,), ``base_pos`` (3,) world position of the root link's
centre, ``base_quat`` (4,) its world orientation (w, x, y, z), ``base_linvel`` (3,) world
linear velocity, ``base_angvel`` (3,) angular velocity in the root body frame.
"""

from __future__ import annotations

from collections import OrderedDict
from typing import TYPE_CHECKING

import dm_env
import numpy as np
from dm_env import specs

from rgdsl.envs.reward import forward_reward
from rgdsl.mjcf import names

if TYPE_CHECKING:
    from dm_control import mujoco as dm_mujoco

__all__ = ["RobotEnv"]


class RobotEnv(dm_env.Environment):
    """dm_env over a ``dm_control.mujoco.Physics`` of an emitted rgdsl model."""

    def __init__(
        self,
        physics: dm_mujoco.Physics,
        *,
        seed: int = 0,
        control_interval: int = 16,
        episode_steps: int = 128,
        init_noise: float = 0.0,
    ) -> None:
        self.physics = physics
        self.control_interval = control_interval
        self.episode_steps = episode_steps
        self.init_noise = init_noise
        self._rng = np.random.RandomState(seed)
        model = physics.model
        self._root = model.name2id("link0", "body")
        self._nu = int(model.nu)
        # Hinge qpos/qvel addresses in actuator (= DOF) order. Looked up by name: the
        # "constraint" actuator model's actuators drive dials, not the hinges (motor{i} drives
        # hinge{i} in every model).
        joints = [
            model.name2id(names.hinge_of_actuator_name(model.id2name(a, "actuator")), "joint")
            for a in range(model.nu)
        ]
        self._qadr = np.array([model.jnt_qposadr[j] for j in joints], dtype=int)
        self._vadr = np.array([model.jnt_dofadr[j] for j in joints], dtype=int)
        self._steps = 0
        self._reset_next = True

    # -- dm_env API ---------------------------------------------------------------------------
    def reset(self) -> dm_env.TimeStep:
        self.physics.reset()
        if self.init_noise > 0.0 and self._nu:
            qpos = self.physics.data.qpos
            qpos[self._qadr] += self._rng.normal(0.0, self.init_noise, self._nu)
        self.physics.forward()
        self._steps = 0
        self._reset_next = False
        return dm_env.restart(self._observation())

    def step(self, action: np.ndarray) -> dm_env.TimeStep:
        if self._reset_next:
            return self.reset()
        action = np.asarray(action, dtype=float)
        if action.shape != (self._nu,):
            from rgdsl.diag import ConfigError

            raise ConfigError(f"expected an action of shape ({self._nu},), got {action.shape}")
        data = self.physics.data
        data.ctrl[:] = action
        total = 0.0
        for _ in range(self.control_interval):
            self.physics.step()
            total += self._reward()
        self._steps += 1
        reward = total / self.control_interval
        if self._steps >= self.episode_steps:
            self._reset_next = True
            return dm_env.truncation(reward, self._observation())
        return dm_env.transition(reward, self._observation())

    def observation_spec(self) -> OrderedDict[str, specs.Array]:
        nu = self._nu
        shapes = {
            "joint_pos": nu,
            "joint_vel": nu,
            "base_pos": 3,
            "base_quat": 4,
            "base_linvel": 3,
            "base_angvel": 3,
        }
        return OrderedDict((k, specs.Array((n,), np.float64, name=k)) for k, n in shapes.items())

    def action_spec(self) -> specs.Array:
        # The original never bounds joint targets, so the spec is unbounded too.
        return specs.Array((self._nu,), np.float64, name="joint_targets")

    # -- helpers ------------------------------------------------------------------------------
    def _reward(self) -> float:
        data = self.physics.data
        return float(forward_reward(data.xmat[self._root], data.qvel[0:3]))

    def _observation(self) -> OrderedDict[str, np.ndarray]:
        data = self.physics.data
        return OrderedDict(
            joint_pos=data.qpos[self._qadr].copy(),
            joint_vel=data.qvel[self._vadr].copy(),
            base_pos=data.xpos[self._root].copy(),
            base_quat=data.xquat[self._root].copy(),
            base_linvel=data.qvel[0:3].copy(),
            base_angvel=data.qvel[3:6].copy(),
        )
