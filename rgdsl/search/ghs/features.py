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

:class:`DesignFeatures` computes the same arrays straight from a design graph, remembering
each link's row by its path from the root (a search meets the same limbs in thousands of
designs). numpy only (no torch), so the design space can compute features without importing
torch.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from rgdsl.derive.attrs import is_body_radius
from rgdsl.robot.build import body_density, joint_fields, link_fields, unfold
from rgdsl.robot.quaternion import quat_conj, quat_mul, quat_rotate
from rgdsl.vectors import Quat, Vec3

__all__ = [
    "CONTROL_MODES",
    "FEATURE_BASE_WIDTH",
    "JOINT_TYPES",
    "PATH_LIMIT",
    "SHAPES",
    "DesignFeatures",
    "robot_features",
]

JOINT_TYPES = ("none", "free", "hinge", "fixed")
SHAPES = ("none", "capsule", "cylinder")
CONTROL_MODES = ("position", "velocity")
#: columns before the label one-hot
FEATURE_BASE_WIDTH = 34
#: the density column (the one body-mass normalisation changes per design)
DENSITY = 17
#: the world pose columns (position, rotation, joint axis): the ones a link's path changes
POSE = slice(24, 34)
#: :class:`DesignFeatures` forgets its rows when it holds more paths than this (about
#: 0.7 kB each: a row, a pose and a key)
PATH_LIMIT = 100_000


def _one_hot(value: str, choices: Sequence[str], what: str) -> list[float]:
    if value not in choices:
        raise ValueError(f"unknown {what} {value!r} for GNN features; expected one of {choices}")
    return [1.0 if value == c else 0.0 for c in choices]


def _pose(
    parent_pos: Vec3, parent_rot: Quat, parent_length: float, offset: float, joint_rot: Quat
) -> tuple[Vec3, Quat]:
    """A child's feature pose (the module doc) from its parent's."""
    shift = quat_rotate(parent_rot, (parent_length * offset, 0.0, 0.0))
    pos = (parent_pos[0] + shift[0], parent_pos[1] + shift[1], parent_pos[2] + shift[2])
    return pos, quat_mul(parent_rot, quat_conj(joint_rot))


_ROOT_POSE: tuple[Vec3, Quat] = ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0))


def _row(
    link: Mapping[str, Any], pos: Vec3, rot: Quat, label_col: int, nlabels: int
) -> list[float]:
    """One link's row (the module doc's layout) from its :class:`~rgdsl.robot.model.Link`
    fields and feature pose."""
    joint_rot = tuple(float(c) for c in link["joint_rotation"])
    axis = tuple(float(c) for c in link["joint_axis"])
    label = [0.0] * nlabels
    label[label_col] = 1.0
    return [
        *_one_hot(link["joint_type"], JOINT_TYPES, "joint type"),
        link["joint_offset"],
        *joint_rot,
        *axis,
        *_one_hot(link["shape"], SHAPES, "shape"),
        link["length"],
        link["radius"],
        link["density"],
        link["friction"],
        link["joint_kp"],
        link["joint_kd"],
        link["joint_torque"],
        *_one_hot(link["joint_control"], CONTROL_MODES, "control mode"),
        *pos,
        *rot,
        *quat_rotate(rot, axis),
        *label,
    ]


def _label_col(label_index: Mapping[str, int], label: str) -> int:
    return label_index.get(label, label_index.get("", 0))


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
    poses: list[tuple[Vec3, Quat]] = []
    for i, link in enumerate(links):
        if link.parent >= 0:
            p = link.parent
            joint_rot = tuple(float(c) for c in link.joint_rotation)
            poses.append(_pose(*poses[p], links[p].length, link.joint_offset, joint_rot))
            adj[i, p] = adj[p, i] = 1.0
        else:
            poses.append(_ROOT_POSE)
        col = _label_col(label_index, link.label)
        rows.append(_row(vars(link), *poses[i], col, len(labels)))
    return np.array(rows, dtype=float).reshape(n, FEATURE_BASE_WIDTH + len(labels)), adj


class DesignFeatures:
    """``robot_features(build_robot(G), labels)`` for design graphs, bit for bit, without
    building the robot.

    A link's row depends only on its *path*: the node and edge labels (and mirror flags) from
    the root down to it, which fix its fields and its feature pose; only the density column
    also depends on the whole design (body-mass normalisation) and is filled in per design.
    Rows are kept per path, so a design costs its unfolding plus one lookup per link: a
    GHS design phase scores ~10^5 designs built from some 10^4 paths. Paths are keyed by the
    identities of the label objects, which are kept alive with the rows (so an identity is
    never reused while a row is keyed by it); past :data:`PATH_LIMIT` paths all are
    forgotten (bounded memory; later designs compute their rows again, to the same bits).
    """

    def __init__(self, labels: Sequence[str], *, limit: int = PATH_LIMIT) -> None:
        self.labels = tuple(labels)
        self.limit = limit
        self._label_index = {lab: i for i, lab in enumerate(self.labels)}
        self._forget()

    def _forget(self) -> None:
        # Per path, nothing the garbage collector has to walk (numbers, tuples of floats,
        # shared dicts): a design phase keeps ~10^5 paths, and collections walk all it keeps.
        #: (parent path or -1, id(edge label), mirrored, id(node label)) -> path index
        self._paths: dict[tuple[int, int, bool, int], int] = {}
        self._table = np.empty((1024, FEATURE_BASE_WIDTH + len(self.labels)))  # rows by path
        self._body = np.zeros(1024, dtype=bool)  # is the path's link a body link
        self._fields: list[dict] = []  # per path: its link fields, density not normalised
        self._poses: list[tuple[Vec3, Quat]] = []  # per path: its feature pose
        #: id -> (the label object, kept alive so that no other label takes its id; its link
        #: fields)
        self._labels_seen: dict[int, tuple[Any, dict]] = {}
        #: (id(node label), id(edge label), mirrored) -> what a path's row takes from its own
        #: link and joint alone: the row with its pose columns still to fill, the joint's
        #: offset, rotation and axis, and the link fields (a few dozen per grammar, where new
        #: paths are ~10^5)
        self._locals: dict[tuple[int, int, bool], tuple[np.ndarray, float, Quat, Vec3, dict]] = {}

    def __call__(self, G: Any) -> tuple[np.ndarray, np.ndarray]:
        """Features and adjacency of design graph ``G`` (as :func:`robot_features`)."""
        if len(self._paths) > self.limit:
            self._forget()
        entries = unfold(G)
        nodes = G._node
        paths = self._paths
        n = len(entries)
        at = [0] * n
        adj = np.zeros((n, n))
        for i, (node, parent, _, edge, mirror) in enumerate(entries):
            label = nodes[node]["label"]
            key = (at[parent] if parent >= 0 else -1, id(edge), mirror, id(label))
            path = paths.get(key)
            if path is None:
                path = self._new_path(key, label, edge, mirror)
            at[i] = path
            if parent >= 0:
                adj[i, parent] = adj[parent, i] = 1.0
        x = self._table[at]
        body = self._body[at]
        if body.any():
            fields = self._fields
            density = body_density([fields[p] for p in at])
            if density is not None:
                x[body, DENSITY] = density
        return x, adj

    def _local(
        self, label: Any, edge: Any, mirror: bool
    ) -> tuple[np.ndarray, float, Quat, Vec3, dict]:
        key = (id(label), id(edge), mirror)
        hit = self._locals.get(key)
        if hit is not None:
            return hit
        seen = self._labels_seen.get(id(label))
        if seen is None:
            seen = self._labels_seen[id(label)] = (label, link_fields(label))
        self._labels_seen.setdefault(id(edge), (edge, {}))
        fields = seen[1]
        link = {**fields, **joint_fields(edge, mirror)}
        row = np.array(
            _row(link, *_ROOT_POSE, _label_col(self._label_index, link["label"]), len(self.labels))
        )
        joint_rot = tuple(float(c) for c in link["joint_rotation"])
        axis = tuple(float(c) for c in link["joint_axis"])
        hit = self._locals[key] = (row, link["joint_offset"], joint_rot, axis, fields)
        return hit

    def _new_path(
        self, key: tuple[int, int, bool, int], label: Any, edge: Any, mirror: bool
    ) -> int:
        row, offset, joint_rot, axis, fields = self._local(label, edge, mirror)
        if key[0] < 0:
            pose = _ROOT_POSE
        else:
            up = key[0]
            pose = _pose(*self._poses[up], self._fields[up]["length"], offset, joint_rot)
        path = len(self._fields)
        if path == len(self._table):
            self._table = np.concatenate([self._table, np.empty_like(self._table)])
            self._body = np.concatenate([self._body, np.zeros_like(self._body)])
        self._table[path] = row
        self._table[path, POSE] = (*pose[0], *pose[1], *quat_rotate(pose[1], axis))
        self._body[path] = is_body_radius(fields["radius"])
        self._fields.append(fields)
        self._poses.append(pose)
        self._paths[key] = path
        return path
