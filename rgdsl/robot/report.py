"""A robot described as plain data: what ``rgc inspect`` prints and ``--json`` writes.

Beside each link's mass after the original's body-mass normalisation it reports the mass its
attributes say, so the hidden rule of the original (body links get a fixed mass) is visible
wherever the report is shown.
"""

from __future__ import annotations

from collections import Counter
from typing import Any

from rgdsl.robot.mass import is_body_link
from rgdsl.robot.model import Robot

__all__ = ["robot_report"]


def robot_report(robot: Robot, nominal: Robot | None = None) -> dict[str, Any]:
    """The report as plain data.

    ``nominal`` is the same robot built without the body-mass normalisation; with it, each link
    also reports the mass its attributes say (``nominal_mass``) and whether the normalisation
    rewrote it (``normalised``), so the hidden rule of the original is visible.
    """
    nominal_links = nominal.links if nominal is not None else robot.links
    return {
        "links": len(robot.links),
        "dof": robot.dof,
        "joints": dict(sorted(Counter(link.joint_type for link in robot.links).items())),
        "total_mass": robot.total_mass,
        "per_link": [
            {
                "index": link.index,
                "parent": link.parent,
                "node": link.node,
                "symbol": link.symbol,
                "joint": link.joint_type,
                "mirrored": link.mirrored,
                "shape": link.shape,
                "length": link.length,
                "radius": link.radius,
                "mass": link.mass,
                "nominal_mass": plain.mass,
                "normalised": is_body_link(link),
            }
            for link, plain in zip(robot.links, nominal_links, strict=True)
        ],
    }
