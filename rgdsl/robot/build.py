"""Unfolding a design graph into a :class:`~rgdsl.robot.model.Robot` (docs/compatibility.md §2.1).

Root
    The first node (in node order) whose link has ``base=True``; otherwise start at node 0 and
    follow the source of the *first* incoming edge (edge order) at most ``|E|`` times.
Traversal
    Breadth-first from the root with a FIFO queue. Popping an entry appends a link (so link
    index = pop order); then every outgoing edge of that node, **in edge order**, pushes one
    child entry. A node reached along k edge paths becomes k links: that is how the two
    parallel edges of a mirrored pair produce a left and a right copy of a limb.
Mirroring
    An entry's mirror flag is its parent's XOR its edge's. A mirrored link's joint rotation has
    its quaternion x and y negated and its hinge axis z negated (a reflection z → −z).

Partial designs build too (the GNN sees robots of partial designs, §6.7): a nonterminal node
becomes a link with shape ``"none"`` and zero length and radius (density and friction keep the
original's struct defaults), and a nonterminal edge a joint of type ``"none"`` with the
original's default joint fields.
"""

from __future__ import annotations

from collections import deque

import networkx as nx

from rgdsl.derive.attrs import JointAttrs, LinkAttrs, is_body_radius
from rgdsl.derive.design import ordered_edges
from rgdsl.derive.rule import EdgeLabel, NodeLabel
from rgdsl.diag import DeriveError
from rgdsl.robot.model import Link, Robot

__all__ = [
    "MAX_LINKS",
    "Unfolded",
    "body_density",
    "build_robot",
    "find_root",
    "joint_fields",
    "link_fields",
    "unfold",
]

#: Unfolding more links than this means an absurd fan-out of parallel paths.
MAX_LINKS = 100_000

_DEFAULT_LINK = LinkAttrs()
_DEFAULT_JOINT = JointAttrs()


def find_root(
    G: nx.MultiDiGraph, edges: list[tuple[int, int, int, EdgeLabel]] | None = None
) -> int:
    """The kinematic root, chosen exactly as the original does (see the module doc).

    ``edges`` is ``ordered_edges(G)`` where the caller has it already."""
    if len(G) == 0:
        raise DeriveError("the design graph has no nodes, so it has no robot")
    for v in range(len(G)):
        link = G._node[v]["label"].link
        if link is not None and link.base:
            return v
    first_in: dict[int, int] = {}
    if edges is None:
        edges = ordered_edges(G)
    for u, v, _, _ in edges:
        first_in.setdefault(v, u)
    root = 0
    for _ in range(len(edges)):
        if root not in first_in:
            break
        root = first_in[root]
    return root


def _has_cycle_from(G: nx.MultiDiGraph, root: int) -> bool:
    """True if a directed cycle is reachable from ``root`` (iterative three-colour DFS)."""
    state: dict[int, int] = {root: 1}  # 1 = on the current path, 2 = finished
    stack = [(root, iter(G._succ[root]))]
    while stack:
        v, children = stack[-1]
        for c in children:
            mark = state.get(c)
            if mark == 1:
                return True
            if mark is None:
                state[c] = 1
                stack.append((c, iter(G._succ[c])))
                break
        else:
            state[v] = 2
            stack.pop()
    return False


def joint_fields(label: EdgeLabel | None, mirror: bool) -> dict:
    """A :class:`Link`'s joint fields for the edge ``label`` (``None``: the root's free
    joint), mirrored if asked."""
    if label is None:
        return {
            "joint_type": "free",
            "joint_offset": 0.0,
            "joint_rotation": (1.0, 0.0, 0.0, 0.0),
            "joint_axis": (0.0, 0.0, 0.0),
            "joint_kp": 0.0,
            "joint_kd": 0.0,
            "joint_torque": 0.0,
            "joint_control": "position",
            "joint_limits": None,
            "joint_color": _DEFAULT_JOINT.color,
        }
    j = label.joint if label.joint is not None else _DEFAULT_JOINT
    w, x, y, z = j.quaternion
    ax, ay, az = j.axis
    if mirror:
        x, y, az = -x + 0.0, -y + 0.0, -az + 0.0  # + 0.0: no negative zeros in output
    return {
        "joint_type": j.type if label.joint is not None else "none",
        "joint_offset": j.offset,
        "joint_rotation": (w, x, y, z),
        "joint_axis": (ax, ay, az),
        "joint_kp": j.kp,
        "joint_kd": j.kd,
        "joint_torque": j.torque,
        "joint_control": j.control,
        "joint_limits": j.limits,
        "joint_color": j.color,
    }


def link_fields(label: NodeLabel) -> dict:
    """A :class:`Link`'s own fields for the node ``label``, density before normalisation."""
    if label.link is None:
        a = _DEFAULT_LINK
        return {
            "symbol": label.symbol,
            "shape": "none",
            "length": 0.0,
            "radius": 0.0,
            "density": a.density,
            "friction": a.friction,
            "color": a.color,
            "label": label.symbol,
        }
    a = label.link
    return {
        "symbol": label.symbol,
        "shape": a.shape,
        "length": a.length,
        "radius": a.radius,
        "density": a.density,
        "friction": a.friction,
        "color": a.color,
        "label": "",
    }


#: one link of the unfolding: (node, parent link index, edge key, edge label, mirrored);
#: the root's parent is -1 and its edge ``None``
Unfolded = tuple[int, int, int | None, EdgeLabel | None, bool]


def unfold(G: nx.MultiDiGraph) -> list[Unfolded]:
    """The links of ``G``'s robot in BFS order, as plain tuples (the module doc's root,
    traversal and mirroring): what :func:`build_robot` and the GNN features both start from.

    Raises
    ------
    DeriveError
        As :func:`build_robot`.
    """
    edges = ordered_edges(G)
    root = find_root(G, edges)
    if _has_cycle_from(G, root):
        raise DeriveError(
            f"the design graph has a directed cycle reachable from its root (node {root}); a "
            f"robot is a tree, so this graph has no robot"
        )
    out_edges: dict[int, list[tuple[int, int, EdgeLabel]]] = {}
    for u, v, k, label in edges:
        out_edges.setdefault(u, []).append((v, k, label))
    entries: list[Unfolded] = []
    queue: deque[Unfolded] = deque()
    queue.append((root, -1, None, None, False))
    while queue:
        entry = queue.popleft()
        index = len(entries)
        if index >= MAX_LINKS:
            raise DeriveError(
                f"the design graph unfolds into more than {MAX_LINKS} links (too many parallel "
                f"paths); no simulator could handle such a robot"
            )
        entries.append(entry)
        mirror = entry[4]
        for child, k, label in out_edges.get(entry[0], ()):
            queue.append((child, index, k, label, mirror != label.mirror))
    return entries


def build_robot(G: nx.MultiDiGraph, *, normalize_mass: bool = True) -> Robot:
    """The robot (kinematic tree in BFS order) that design graph ``G`` unfolds into.

    Parameters
    ----------
    G
        A design graph, complete or partial.
    normalize_mass
        Apply the original's body-mass normalisation (§2.2), as it does for simulation, collision
        checks and GNN features alike.

    Raises
    ------
    DeriveError
        The graph is empty, has a cycle reachable from its root, or unfolds into more than
        :data:`MAX_LINKS` links.
    """
    # First the BFS (cheap tuples), then the links, built once with their final density.
    entries = unfold(G)
    fields = [link_fields(G._node[e[0]]["label"]) for e in entries]
    if normalize_mass:
        density = body_density(fields)
        if density is not None:
            for f in fields:
                if is_body_radius(f["radius"]):
                    f["density"] = density
    links = tuple(
        Link(
            index=index,
            parent=parent,
            node=node,
            edge=key,
            mirrored=mirror,
            **f,
            **joint_fields(edge, mirror),
        )
        for index, ((node, parent, key, edge, mirror), f) in enumerate(
            zip(entries, fields, strict=True)
        )
    )
    return Robot(links)


def body_density(fields: list[dict]) -> float | None:
    """The normalised body density (:mod:`rgdsl.robot.mass`), or None without body links."""
    body = [f for f in fields if is_body_radius(f["radius"])]
    total = sum(f["length"] for f in body)
    if not body or total <= 0.0:
        return None
    return body[-1]["length"] * body[-1]["density"] / total
