"""A compiled terrain: the records the terrain file (:mod:`rgdsl.terrain.format`) and its
generators (:mod:`rgdsl.terrain.generators`) produce, and MuJoCo (:mod:`rgdsl.mjcf.terrain`)
consumes. Kept apart from both so that neither imports the other's internals.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from rgdsl.vectors import Rgba, Vec3

__all__ = ["DEFAULT_COLOR", "Box", "Terrain"]

DEFAULT_COLOR: Rgba = (0.55, 0.55, 0.5, 1.0)


@dataclass(frozen=True)
class Box:
    """A static box: centre and half extents in metres, MuJoCo frame."""

    name: str
    center: Vec3
    half_extents: Vec3
    rgba: Rgba = DEFAULT_COLOR


@dataclass(frozen=True)
class Terrain:
    """A compiled terrain: every box placed, every random draw made.

    ``friction`` is the terrain's factor of the original's friction product; the effective
    robot–terrain coefficient is ``friction × link.friction`` (0.5 × 0.9 = 0.45;
    :func:`rgdsl.mjcf.constants.contact_friction`).
    ``horizon`` is the MPPI horizon hint of the ``[control]`` section, ``None`` if absent.
    """

    name: str
    description: str
    friction: float
    seed: int
    boxes: tuple[Box, ...]
    horizon: int | None = None
    source: str = "<string>"
    parameters: dict[str, Any] = field(default_factory=dict, compare=False, repr=False)

    @property
    def top_at_start(self) -> float:
        """Height of the highest box top under x = 0 (where the robot's front starts)."""
        tops = [
            b.center[2] + b.half_extents[2]
            for b in self.boxes
            if abs(b.center[0]) <= b.half_extents[0] and abs(b.center[1]) <= b.half_extents[1]
        ]
        return max(tops) if tops else 0.0
