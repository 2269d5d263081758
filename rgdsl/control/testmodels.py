"""Small hand-written robots for tests, benchmarks and examples of the control stage.

Each model follows the reward's frame convention (:mod:`rgdsl.control.reward`): a free
capsule root along its local x, local y up, rotated so local +x points along world −x
(quaternion (0, 0, √½, √½)), and position-servo hinge legs with forcerange ±1 at
dt = 1/240 s, on a plane with RoboGrammar's effective friction 0.45. They let the control
stage be developed and checked without grammars or the MJCF emitter, in the way MuJoCo's
own rollout tests use inline models.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from rgdsl.control.rollout import initial_state

if TYPE_CHECKING:
    import mujoco

__all__ = ["initial_state", "legged_robot_xml", "load_legged_robot"]

#: root orientation: local x → world −x, local y → world +z
ROOT_QUAT = "0 0 0.70710678118654757 0.70710678118654757"


def _leg(
    name: str, x: float, z: float, nlink: int, kp: float, force: float | None
) -> tuple[str, str]:
    """One leg hanging along the root's local −y, its hinges about local z."""
    bodies, actuators = "", ""
    close = ""
    for i in range(nlink):
        pos = f"{x} 0 {z}" if i == 0 else "0 -0.1 0"
        joint = f"{name}{i}"
        bodies += (
            f'<body name="{joint}" pos="{pos}">'
            f'<joint name="{joint}" type="hinge" axis="0 0 1" limited="false"/>'
            f'<geom type="capsule" fromto="0 0 0 0 -0.1 0" size="0.03" mass="0.1"/>'
        )
        close += "</body>"
        limit = (
            f'forcelimited="true" forcerange="{-force} {force}"'
            if force is not None
            else 'forcelimited="false"'
        )
        actuators += f'<position joint="{joint}" kp="{kp}" kv="0.05" {limit}/>'
    return bodies + close, actuators


def legged_robot_xml(
    nlegs: int = 4, links_per_leg: int = 2, *, kp: float = 2.0, force: float | None = 1.0
) -> str:
    """MJCF of a capsule body with ``nlegs`` legs of ``links_per_leg`` hinged links.

    ``nlegs`` is 2 (one pair) or 4 (two pairs); ``nu = nlegs · links_per_leg``. ``force``
    is the actuators' force limit (None: unlimited, to provoke divergence in tests).
    """
    spots = [(0.06, 0.05), (0.06, -0.05), (-0.06, 0.05), (-0.06, -0.05)][:nlegs]
    bodies, actuators = "", ""
    for n, (x, z) in enumerate(spots):
        b, a = _leg(f"leg{n}_", x, z, links_per_leg, kp, force)
        bodies += b
        actuators += a
    height = 0.1 * links_per_leg + 0.03 + 0.002
    return f"""
<mujoco model="legged_{nlegs}x{links_per_leg}">
  <option timestep="{1.0 / 240.0!r}" gravity="0 0 -9.81"/>
  <default><geom friction="0.45 0.005 0.0001" condim="3"/></default>
  <worldbody>
    <geom name="floor" type="plane" size="20 20 0.1"/>
    <body name="root" pos="0 0 {height}" quat="{ROOT_QUAT}">
      <freejoint name="root"/>
      <geom type="capsule" fromto="-0.075 0 0 0.075 0 0" size="0.045" mass="0.45"/>
      {bodies}
    </body>
  </worldbody>
  <actuator>{actuators}</actuator>
</mujoco>
"""


def load_legged_robot(
    nlegs: int = 4, links_per_leg: int = 2, *, kp: float = 2.0, force: float | None = 1.0
) -> mujoco.MjModel:
    """Compiled :func:`legged_robot_xml` model."""
    import mujoco

    xml = legged_robot_xml(nlegs, links_per_leg, kp=kp, force=force)
    return mujoco.MjModel.from_xml_string(xml)
