"""Per-link GNN input features: the original's ``Preprocessor`` (docs/compatibility.md §6.7).

One GNN node per *link* of the unfolded robot (mirrored copies are separate nodes); each node
covers the link and its parent joint. Row layout (width ``34 + len(labels)``, 41 for the
standard grammar)::

    0-3    one-hot joint type: none, free, hinge, fixed (the root is free)
    4      joint offset
    5-8    joint rotation quaternion (w, x, y, z), after mirroring
    9-11   joint axis, after mirroring
    12-14  one-hot shape: none, capsule, cylinder
    15-21  length, radius, density (normalised), friction, kp, kd, torque
    22-23  one-hot control mode: position, velocity
    24-26  world position
    27-30  world rotation quaternion (w, x, y, z)
    31-33  world joint axis
    34-    one-hot of the link's label over the grammar's pattern labels ('' = terminal)

The world pose is the original's feature pose, not the simulator's: the base sits at the
origin with identity rotation, a child's position is the parent's plus the parent rotation
applied to ``(L_parent * offset, 0, 0)``, and its rotation is ``parent * conj(joint_rot)``.

numpy only (no torch), so the design space can compute features without importing torch.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from rgdsl.robot.quaternion import quat_conj, quat_mul, quat_rotate
from rgdsl.vectors import Quat, Vec3

__all__ = ["CONTROL_MODES", "FEATURE_BASE_WIDTH", "JOINT_TYPES", "SHAPES", "robot_features"]

JOINT_TYPES = ("none", "free", "hinge", "fixed")
SHAPES = ("none", "capsule", "cylinder")
CONTROL_MODES = ("position", "velocity")
#: columns before the label one-hot
FEATURE_BASE_WIDTH = 34


def _one_hot(value: str, choices: Sequence[str], what: str) -> list[float]:
    if value not in choices:
        raise ValueError(f"unknown {what} {value!r} for GNN features; expected one of {choices}")
    return [1.0 if value == c else 0.0 for c in choices]


def robot_features(robot: Any, labels: Sequence[str]) -> tuple[np.ndarray, np.ndarray]:
    """Features and adjacency of a (partial) robot.

    Parameters
    ----------
    robot
        A :class:`~rgdsl.robot.model.Robot` (links in BFS order, parents before children).
    labels
        The grammar's :attr:`~rgdsl.derive.grammar.Grammar.pattern_labels`.

    Returns
    -------
    x : ndarray, shape (nlink, 34 + len(labels))
    adj : ndarray, shape (nlink, nlink)
        Symmetric 0/1 parent-child matrix, no self-loops (the GNN adds them where needed).
    """
    links = robot.links
    n = len(links)
    label_index = {lab: i for i, lab in enumerate(labels)}
    rows: list[list[float]] = []
    adj = np.zeros((n, n))
    pos: list[Vec3] = []
    rot: list[Quat] = []
    for i, link in enumerate(links):
        joint_rot = tuple(float(c) for c in link.joint_rotation)
        if link.parent >= 0:
            p = link.parent
            shift = quat_rotate(rot[p], (links[p].length * link.joint_offset, 0.0, 0.0))
            pos.append((pos[p][0] + shift[0], pos[p][1] + shift[1], pos[p][2] + shift[2]))
            rot.append(quat_mul(rot[p], quat_conj(joint_rot)))
            adj[i, p] = adj[p, i] = 1.0
        else:
            pos.append((0.0, 0.0, 0.0))
            rot.append((1.0, 0.0, 0.0, 0.0))
        axis = tuple(float(c) for c in link.joint_axis)
        label = [0.0] * len(labels)
        label[label_index.get(link.label, label_index.get("", 0))] = 1.0
        rows.append(
            [
                *_one_hot(link.joint_type, JOINT_TYPES, "joint type"),
                link.joint_offset,
                *joint_rot,
                *axis,
                *_one_hot(link.shape, SHAPES, "shape"),
                link.length,
                link.radius,
                link.density,
                link.friction,
                link.joint_kp,
                link.joint_kd,
                link.joint_torque,
                *_one_hot(link.joint_control, CONTROL_MODES, "control mode"),
                *pos[i],
                *rot[i],
                *quat_rotate(rot[i], axis),
                *label,
            ]
        )
    return np.array(rows, dtype=float).reshape(n, FEATURE_BASE_WIDTH + len(labels)), adj
