"""A dm_control locomotion ``Walker`` of an rgdsl robot, for composer tasks and arenas.

``RgdslWalker(robot)`` drops into dm_control's locomotion tasks (e.g.
``corridors.RunThroughCorridor`` on ``floors.Floor``). It is the robot of
:func:`~rgdsl.mjcf.emit.to_xml_string` without its free joint (composer adds one when it
attaches the walker), with an IMU site (gyro, accelerometer, framequat sensors) and an
egocentric camera on the root link. The attachment frame at the origin puts the robot at its
usual start pose: front at x = 0, lowest point at z = 0, heading +x.

Actions are joint targets in radians, bounded to ±π for dm_control's BoundedArray convention
(the original never clips; targets beyond ±π are never needed for a hinge start at 0).
Note that composer tasks set their own timesteps (the original's are 1/240 s physics and
16/240 s control: pass ``physics_timestep`` / ``control_timestep`` to the task).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from dm_control import mjcf
from dm_control.locomotion.walkers import legacy_base
from dm_env import specs

from rgdsl.mjcf import names
from rgdsl.mjcf.actuators import ActuatorConfig

if TYPE_CHECKING:
    from rgdsl.robot.model import Robot

__all__ = ["RgdslWalker"]


class RgdslWalker(legacy_base.Walker):
    """dm_control walker wrapping one rgdsl :class:`~rgdsl.robot.model.Robot`."""

    def _build(
        self,
        robot: Robot,
        *,
        config: ActuatorConfig | None = None,
        name: str = "rgdsl",
        initializer: Any = None,
    ) -> None:
        from rgdsl.diag import ConfigError
        from rgdsl.mjcf.emit import to_xml_string

        config = config or ActuatorConfig()
        if config.model in ("constraint", "clutch"):
            # Their dials must hang from the world and be integrated by semi-implicit Euler;
            # composer attaches a walker under a moving frame and the arena owns the options.
            raise ConfigError(
                f"the dm_control walker cannot use the {config.model!r} actuator model (its "
                f"motor dials need the world body and MuJoCo's Euler integrator, which a "
                f"composer arena does not give a walker); use ActuatorConfig(model='bullet') "
                f"or 'servo'."
            )
        super()._build(initializer=initializer)
        root = mjcf.from_xml_string(to_xml_string(robot, None, config=config))
        root.model = name
        root.find("joint", names.ROOT_JOINT).remove()
        # The arena owns the scene-wide settings (the task sets the timesteps); keep the
        # implicit-in-velocity integrator the stiff servos need.
        root.visual.headlight.ambient = None
        root.visual.headlight.diffuse = None
        root.option.timestep = None
        self._mjcf_root = root
        self._root_body = root.find("body", names.body_name(0))
        self._joints = [root.find("joint", names.hinge_name(k.index)) for k in robot.dof_links]
        self._actuators = [
            root.find("actuator", names.actuator_name(k.index)) for k in robot.dof_links
        ]
        groups = names.rigid_groups(robot)
        parents = {robot.links[groups[link.index]].parent for link in robot.links}
        leaf_groups = sorted({g for g in groups if g not in {groups[p] for p in parents if p >= 0}})
        self._end_effectors = [root.find("body", names.body_name(g)) for g in leaf_groups]
        imu = self._root_body.add("site", name="imu", size=[0.01])
        root.sensor.add("gyro", name="gyro", site=imu)
        root.sensor.add("accelerometer", name="accelerometer", site=imu)
        root.sensor.add("framequat", name="framequat", objtype="site", objname=imu)
        # Root link frame: local -x is forward, local +y is up, so look along -x.
        self._camera = self._root_body.add(
            "camera", name="egocentric", pos=[-0.1, 0.05, 0.0], xyaxes=[0, 0, -1, 0, 1, 0]
        )

    @property
    def mjcf_model(self) -> mjcf.RootElement:
        return self._mjcf_root

    @property
    def root_body(self) -> Any:
        return self._root_body

    @property
    def observable_joints(self) -> list[Any]:
        return list(self._joints)

    @property
    def actuators(self) -> list[Any]:
        return list(self._actuators)

    @property
    def ground_contact_geoms(self) -> list[Any]:
        return list(self._mjcf_root.find_all("geom"))

    @property
    def end_effectors(self) -> list[Any]:
        return list(self._end_effectors)

    @property
    def egocentric_camera(self) -> Any:
        return self._camera

    @property
    def action_spec(self) -> specs.BoundedArray:
        n = len(self._actuators)
        return specs.BoundedArray(
            shape=(n,),
            dtype=float,
            minimum=[-math.pi] * n,
            maximum=[math.pi] * n,
            name="\t".join(a.name for a in self._actuators),
        )
