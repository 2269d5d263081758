"""One way from whatever names a design to its robot: a Robot, a design graph, a loaded design
file, or a design file's path.

Every consumer (``rgdsl.exec.evaluate``, ``rgdsl.envs.make_env``, ``rgc export``, ``rgc
render``, ``rgc inspect``) goes through here, so they agree on what a design is: a partial
design (nonterminals left) is the caller's mistake and an error naming what is left, never a
robot with parts missing. Building the robot itself may still fail for a complete design; that
is :func:`~rgdsl.robot.build.build_robot`'s error, which an evaluation records as a result.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from rgdsl.diag import DeriveError
from rgdsl.robot.build import build_robot
from rgdsl.robot.model import Robot

if TYPE_CHECKING:
    import networkx as nx

__all__ = ["complete_design", "load_robot", "robot_and_graph"]


def complete_design(design: Any) -> Robot | nx.MultiDiGraph:
    """The robot, or the complete design graph, that ``design`` names.

    ``design`` is a :class:`Robot` (returned as it is), a design graph, a loaded design file
    (anything with a ``.graph``) or a design file's path (read with
    :func:`rgdsl.derive.designfile.load_design`, which names the file in its errors).
    DeriveError when the graph is partial.
    """
    if isinstance(design, Robot):
        return design
    if isinstance(design, str | Path):
        from rgdsl.derive.designfile import load_design

        return load_design(design, require_complete=True).graph
    import networkx as nx

    from rgdsl.derive import is_complete, nonterminals

    if not isinstance(design, nx.Graph):  # a loaded design file (rgdsl.derive.designfile)
        design = getattr(design, "graph", design)
    if not is_complete(design):
        nodes, edges = nonterminals(design)
        raise DeriveError(
            f"the design is partial ({len(nodes)} nonterminal node(s), {len(edges)} "
            f"nonterminal edge(s) left), so it has no robot to evaluate; derive it until it "
            f"is complete."
        )
    return design


def robot_and_graph(design: Any, *, normalize_mass: bool = True) -> tuple[Robot, Any]:
    """The robot of ``design`` and its design graph (``None`` when given a Robot): the graph
    names links by creating rule and component type in messages and provenance maps."""
    found = complete_design(design)
    if isinstance(found, Robot):
        return found, None
    return build_robot(found, normalize_mass=normalize_mass), found


def load_robot(design: Any, *, normalize_mass: bool = True) -> Robot:
    """The robot of ``design`` (see :func:`complete_design` for what it may be)."""
    return robot_and_graph(design, normalize_mass=normalize_mass)[0]
