"""Hand-built robots for the MJCF tests, shaped like the standard grammar's designs.

Until the derivation engine builds robots from designs, these reproduce what
``make_robot`` / ``make_body_with_legs`` and the limb-joint rules (§1.9) produce: body
segments 0.15 m long, radius 0.045, with the body mass normalised to 0.45 kg in total; limb
mounts at offset 0.5 rotated 90° about y (the mirrored twin's quaternion has x, y negated);
limb links 0.1 m, radius 0.025, density 1.
"""

from __future__ import annotations

import math

from rgdsl.robot.model import Link, Robot

#: The original README's FrozenLake design, as rule indices of the standard grammar.
FROZEN_LAKE = [0, 1, 1, 1, 6, 7, 10, 11, 13, 2, 4, 3, 4, 16, 8, 14, 4, 8, 3, 15, 15, 5, 3, 9, 8]

BODY_LENGTH, BODY_RADIUS = 0.15, 0.045
LIMB_LENGTH, LIMB_RADIUS = 0.1, 0.025
TOTAL_BODY_MASS = 0.45


def axis_angle(
    axis: tuple[float, float, float], degrees: float
) -> tuple[float, float, float, float]:
    half = math.radians(degrees) / 2.0
    s = math.sin(half)
    return (math.cos(half), axis[0] * s, axis[1] * s, axis[2] * s)


def mirror_quat(q: tuple[float, float, float, float]) -> tuple[float, float, float, float]:
    return (q[0], -q[1], -q[2], q[3])


def link(
    index: int,
    parent: int,
    *,
    kind: str,
    joint: str = "hinge",
    offset: float = 1.0,
    rotation: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0),
    axis: tuple[float, float, float] = (0.0, 0.0, 1.0),
    mirrored: bool = False,
    density: float = 1.0,
    length: float | None = None,
    control: str = "position",
    shape: str = "capsule",
    radius: float | None = None,
) -> Link:
    body = kind == "body"
    if mirrored:
        rotation = mirror_quat(rotation)
        axis = (axis[0], axis[1], -axis[2])
    return Link(
        index=index,
        parent=parent,
        node=index,
        edge=None if parent < 0 else index - 1,
        symbol=kind,
        shape=shape,
        length=length if length is not None else (BODY_LENGTH if body else LIMB_LENGTH),
        radius=radius if radius is not None else (BODY_RADIUS if body else LIMB_RADIUS),
        density=density,
        friction=0.9,
        color=(0.45, 0.5, 0.55),
        joint_type="free" if parent < 0 else joint,
        joint_offset=offset if parent >= 0 else 0.0,
        joint_rotation=rotation,
        joint_axis=axis,
        joint_kp=0.01,
        joint_kd=0.5,
        joint_torque=1.0,
        joint_control=control,
        joint_limits=None,
        joint_color=(1.0, 0.5, 0.3),
        mirrored=mirrored,
        label=kind,
    )


MOUNT_ROT = axis_angle((0, 1, 0), 90)  # rule 2: mount points sideways
SWING = dict(axis=(0.0, 1.0, 0.0))  # rule 16
OBTUSE_LIFT = dict(rotation=axis_angle((0, 0, 1), 60), axis=(0.0, 0.0, 1.0))  # rule 18


def quadruped(*, body_joint: str = "hinge") -> Robot:
    """Two body segments (joined by a lift hinge), each with a mirrored pair of 2-link legs.

    BFS order: 0 body, 1-2 mounts, 3 body, 4-5 upper legs, 6-7 mounts, 8-9 lower legs,
    10-11 upper legs, 12-13 lower legs. 9 hinges (the body joint and 8 leg joints).
    """
    d = TOTAL_BODY_MASS / (2 * BODY_LENGTH)
    links = [
        link(0, -1, kind="body", density=d),
        link(1, 0, kind="mount", joint="fixed", offset=0.5, rotation=MOUNT_ROT),
        link(2, 0, kind="mount", joint="fixed", offset=0.5, rotation=MOUNT_ROT, mirrored=True),
        link(3, 0, kind="body", joint=body_joint, density=d, axis=(0.0, 0.0, 1.0)),
        link(4, 1, kind="upper", **SWING),
        link(5, 2, kind="upper", mirrored=True, **SWING),
        link(6, 3, kind="mount", joint="fixed", offset=0.5, rotation=MOUNT_ROT),
        link(7, 3, kind="mount", joint="fixed", offset=0.5, rotation=MOUNT_ROT, mirrored=True),
        link(8, 4, kind="lower", **OBTUSE_LIFT),
        link(9, 5, kind="lower", mirrored=True, **OBTUSE_LIFT),
        link(10, 6, kind="upper", **SWING),
        link(11, 7, kind="upper", mirrored=True, **SWING),
        link(12, 10, kind="lower", **OBTUSE_LIFT),
        link(13, 11, kind="lower", mirrored=True, **OBTUSE_LIFT),
    ]
    return Robot(tuple(links))


def single_segment() -> Robot:
    """One body segment and nothing else: no DOF."""
    return Robot((link(0, -1, kind="body", density=TOTAL_BODY_MASS / BODY_LENGTH),))


def folded_leg() -> Robot:
    """A leg that folds back through its own mount: link 3 overlaps the mount and the body.

    Link 2 turns 180° about z (its x axis is minus its parent's), so link 3 continues past the
    mount into the body segment: neither is its parent, so this is a self-collision.
    """
    d = TOTAL_BODY_MASS / BODY_LENGTH
    return Robot(
        (
            link(0, -1, kind="body", density=d),
            link(1, 0, kind="mount", joint="fixed", offset=0.5, rotation=MOUNT_ROT),
            link(2, 1, kind="upper", **SWING),
            link(3, 2, kind="lower", rotation=axis_angle((0, 0, 1), 180), axis=(0.0, 0.0, 1.0)),
            link(4, 3, kind="lower", axis=(0.0, 0.0, 1.0), length=0.15),
        )
    )


def chain(nsegments: int, legs_per_segment: int = 1, leg_links: int = 2) -> Robot:
    """A body of ``nsegments`` hinged segments with mirrored legs, for benchmarks."""
    d = TOTAL_BODY_MASS / (nsegments * BODY_LENGTH)
    links: list[Link] = []

    def add(parent: int, **kw: object) -> int:
        index = len(links)
        links.append(link(index, parent, **kw))  # type: ignore[arg-type]
        return index

    body = add(-1, kind="body", density=d)
    queue = [body]
    for s in range(nsegments):
        seg = queue[s]
        if legs_per_segment:
            for mirrored in (False, True):
                tip = add(
                    seg,
                    kind="mount",
                    joint="fixed",
                    offset=0.5,
                    rotation=MOUNT_ROT,
                    mirrored=mirrored,
                )
                for k in range(leg_links):
                    params = SWING if k == 0 else OBTUSE_LIFT
                    tip = add(tip, kind="upper" if k == 0 else "lower", mirrored=mirrored, **params)
        if s + 1 < nsegments:
            queue.append(add(seg, kind="body", density=d))
    # Re-sort into BFS order so the robot obeys the builder's contract.
    return _bfs(links)


def _bfs(links: list[Link]) -> Robot:
    from dataclasses import replace

    order: list[int] = []
    frontier = [0]
    while frontier:
        i = frontier.pop(0)
        order.append(i)
        frontier.extend(link.index for link in links if link.parent == i)
    new_index = {old: new for new, old in enumerate(order)}
    out = [
        replace(
            links[old],
            index=new_index[old],
            parent=-1 if links[old].parent < 0 else new_index[links[old].parent],
            node=new_index[old],
        )
        for old in order
    ]
    return Robot(tuple(out))
