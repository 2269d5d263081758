"""dm_control environments of rgdsl robots.

``make_env(robot_or_design, terrain, ...)`` is a plain ``dm_env`` environment that steps like
the original; ``rgdsl.envs.walker.RgdslWalker`` (imported on its own, it pulls in
``dm_control.locomotion``) is a composer Walker for dm_control's stock tasks and arenas.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from rgdsl.envs.env import RobotEnv
from rgdsl.envs.reward import forward_reward
from rgdsl.robot.load import load_robot  # the one robot loader, re-exported for env users

if TYPE_CHECKING:
    from rgdsl.mjcf.actuators import ActuatorConfig
    from rgdsl.mjcf.contact import ContactConfig
    from rgdsl.terrain.model import Terrain

__all__ = ["RobotEnv", "forward_reward", "load_robot", "make_env"]


def make_env(
    robot_or_design: Any,
    terrain: str | Path | Terrain = "flat",
    *,
    seed: int = 0,
    control_interval: int = 16,
    episode_steps: int = 128,
    config: ActuatorConfig | None = None,
    init_noise: float = 0.0,
    contact: ContactConfig | str | None = None,
) -> RobotEnv:
    """A dm_env environment: the robot at its start pose on ``terrain``, with the actuator
    model ``config`` and the contact model ``contact`` (default MuJoCo's, as evaluations).

    Raises :class:`~rgdsl.mjcf.compile.InvalidDesign` when the design self-collides at its
    start pose (the original never simulates such designs).
    """
    from dm_control import mujoco as dm_mujoco

    from rgdsl.mjcf.actuators import ActuatorConfig
    from rgdsl.mjcf.compile import check_design
    from rgdsl.mjcf.contact import ContactConfig
    from rgdsl.mjcf.emit import to_xml_string
    from rgdsl.terrain import Terrain, load_terrain

    robot = load_robot(robot_or_design)
    config = config or ActuatorConfig()
    invalid = check_design(robot, config=config)
    if invalid is not None:
        raise invalid
    ground = terrain if isinstance(terrain, Terrain) else load_terrain(terrain)
    xml = to_xml_string(robot, ground, config=config, contact=ContactConfig.of(contact))
    physics = dm_mujoco.Physics.from_xml_string(xml)
    return RobotEnv(
        physics,
        seed=seed,
        control_interval=control_interval,
        episode_steps=episode_steps,
        init_noise=init_noise,
    )
