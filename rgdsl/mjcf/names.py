"""MJCF element names and the link → body grouping, as pure functions of a :class:`Robot`.

Names are derived from link indices only, so they are stable, short, valid in MuJoCo and in
dm_control's PyMJCF (which forbids ``/`` in identifiers), and the same robot always gets the
same names:

- body ``link{i}`` for each *rigid group* (a link and every link welded to it by fixed joints,
  merged into one MuJoCo body named after the group's first link; docs/compatibility.md §3);
- geom ``geom{i}`` for every link, in the body of its rigid group;
- joint ``root`` (the free joint of link 0) and ``hinge{i}`` for each hinge link;
- actuator ``motor{i}`` for each hinge link, in DOF order;
- terrain geoms ``terrain_{name}``.

:func:`provenance` maps each name back to the design: link index, design-graph node and edge,
symbol and label, so a message about ``geom7`` can name the rule node it came from.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from rgdsl.robot.model import Robot

__all__ = [
    "ROOT_JOINT",
    "TRACK_CAMERA",
    "LinkOrigin",
    "actuator_name",
    "body_name",
    "dial_body_name",
    "dial_name",
    "geom_name",
    "hinge_name",
    "hinge_of_actuator_name",
    "link_of_geom_name",
    "motor_equality_name",
    "provenance",
    "rigid_groups",
    "terrain_geom_name",
]

#: MJCF geom name of a terrain box: this prefix + the box name.
TERRAIN_PREFIX = "terrain_"

ROOT_JOINT = "root"
TRACK_CAMERA = "track"


def body_name(group_root: int) -> str:
    return f"link{group_root}"


def geom_name(link: int) -> str:
    return f"geom{link}"


def hinge_name(link: int) -> str:
    return f"hinge{link}"


def actuator_name(link: int) -> str:
    return f"motor{link}"


def hinge_of_actuator_name(name: str) -> str:
    """The hinge actuator ``name`` moves (``motor7`` → ``hinge7``), whatever it drives."""
    return hinge_name(int(name[len("motor") :]))


def dial_body_name(link: int) -> str:
    """The ``"constraint"`` actuator model's dial body for hinge ``link`` (no geoms)."""
    return f"dial{link}"


def dial_name(link: int) -> str:
    return f"dialhinge{link}"


def motor_equality_name(link: int) -> str:
    return f"motoreq{link}"


def terrain_geom_name(name: str) -> str:
    return TERRAIN_PREFIX + name


def link_of_geom_name(name: str) -> int | None:
    """The link index a robot geom name refers to, or ``None`` for any other geom."""
    if name.startswith("geom") and name[4:].isdigit():
        return int(name[4:])
    return None


def rigid_groups(robot: Robot) -> tuple[int, ...]:
    """For each link, the index of the first link of its rigid group (its MuJoCo body).

    The root and every hinge child start a group; a fixed child joins its parent's group.
    Links are in BFS order, so a parent's group is known before its children's.
    """
    group: list[int] = []
    for link in robot.links:
        if link.parent < 0 or link.joint_type != "fixed":
            group.append(link.index)
        else:
            group.append(group[link.parent])
    return tuple(group)


@dataclass(frozen=True)
class LinkOrigin:
    """Where an MJCF element came from in the design.

    ``rule``, ``step``, ``rhs_name`` and ``type_name`` (the rule that created the link's
    design node, its derivation step, the node's name in that rule's right-hand side and its
    component type) are known only when :func:`provenance` is given the design graph.
    """

    link: int
    node: int
    edge: int | None
    symbol: str
    label: str
    body: str
    mirrored: bool
    rule: str | None = None
    step: int | None = None
    rhs_name: str | None = None
    type_name: str | None = None


def provenance(robot: Robot, graph: Any = None) -> dict[str, LinkOrigin]:
    """Map every robot element name (bodies, geoms, hinges, motors) to its design origin.

    ``graph`` is the design graph the robot was built from (a networkx MultiDiGraph whose
    nodes carry ``rule``, ``step``, ``name`` and ``label.type_name``), for rule provenance.
    """
    groups = rigid_groups(robot)
    out: dict[str, LinkOrigin] = {}
    for link in robot.links:
        attrs = graph.nodes[link.node] if graph is not None and link.node in graph else {}
        origin = LinkOrigin(
            link=link.index,
            node=link.node,
            edge=link.edge,
            symbol=link.symbol,
            label=link.label,
            body=body_name(groups[link.index]),
            mirrored=link.mirrored,
            rule=attrs.get("rule"),
            step=attrs.get("step"),
            rhs_name=attrs.get("name"),
            type_name=getattr(attrs.get("label"), "type_name", None),
        )
        out[geom_name(link.index)] = origin
        if groups[link.index] == link.index:
            out[body_name(link.index)] = origin
        if link.is_hinge:
            out[hinge_name(link.index)] = origin
            out[actuator_name(link.index)] = origin
    return out
