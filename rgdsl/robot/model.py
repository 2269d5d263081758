"""The kinematic tree a complete design unfolds into (docs/compatibility.md §2.1–§2.3).

A design graph is a DAG: mirrored limb pairs are two parallel edges to one subtree. The robot
is its unfolding, a tree of :class:`Link` records in breadth-first order from the root, each
with the joint to its parent. Frames follow the original (y up, capsules along local x, joint
pivot at ``(offset - 0.5) * parent.length`` from the parent centre, child orientation =
parent × conjugate(joint rotation)); the MuJoCo stage maps them to z up.

Mirroring is already applied here: a link reached through an odd number of mirrored edges has
``mirrored=True`` and its joint's rotation (x, y components negated) and hinge axis (z
negated) are the mirrored ones, so consumers never mirror again.
"""

from __future__ import annotations

from dataclasses import dataclass

from rgdsl.vectors import Quat, Vec3

__all__ = ["Link", "Robot"]


@dataclass(frozen=True)
class Link:
    """One rigid link and the joint that attaches it to its parent.

    ``index`` is the BFS position (the root is 0, with ``parent=-1`` and ``joint_type="free"``).
    ``density`` is after the original's body-mass normalisation (§2.2); ``mass`` is
    ``length * density``. ``node`` is the design-graph node the link came from (several links
    share a node when mirrored branches unfold), ``edge`` the design-graph edge key of its
    parent joint (``None`` for the root).
    """

    index: int
    parent: int
    node: int
    edge: int | None
    symbol: str
    shape: str
    length: float
    radius: float
    density: float
    friction: float
    color: Vec3
    joint_type: str
    joint_offset: float
    joint_rotation: Quat
    joint_axis: Vec3
    joint_kp: float
    joint_kd: float
    joint_torque: float
    joint_control: str
    joint_limits: tuple[float, float] | None
    joint_color: Vec3
    mirrored: bool
    label: str = ""

    @property
    def mass(self) -> float:
        return self.length * self.density

    @property
    def is_hinge(self) -> bool:
        return self.joint_type == "hinge"


@dataclass(frozen=True)
class Robot:
    """A kinematic tree in BFS order; ``links[0]`` is the root (the front body segment)."""

    links: tuple[Link, ...]

    @property
    def dof_links(self) -> tuple[Link, ...]:
        """Hinge links in DOF (= actuator) order."""
        return tuple(link for link in self.links if link.is_hinge)

    @property
    def dof(self) -> int:
        return len(self.dof_links)

    @property
    def total_mass(self) -> float:
        return sum(link.mass for link in self.links)

    def children(self, index: int) -> tuple[Link, ...]:
        return tuple(link for link in self.links if link.parent == index)
