"""Terrain → MuJoCo geometry: a compiled terrain's boxes as static geoms of a model.

The terrain stage (:mod:`rgdsl.terrain`) only places boxes; how they touch a robot is a
simulation matter and lives here (friction and condim; the cone and softness are the
evaluation's :class:`~rgdsl.mjcf.contact.ContactConfig`, applied to the finished model).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from rgdsl.mjcf.constants import CONDIM, ROLLING_FRICTION, TORSIONAL_FRICTION, contact_friction
from rgdsl.mjcf.names import terrain_geom_name
from rgdsl.terrain.model import Terrain

if TYPE_CHECKING:
    import mujoco

__all__ = ["TERRAIN_CONAFFINITY", "TERRAIN_CONTYPE", "add_terrain"]

#: Terrain geoms collide with robot geoms (contype 1) but not with each other.
TERRAIN_CONTYPE, TERRAIN_CONAFFINITY = 2, 1


def add_terrain(
    spec: mujoco.MjSpec,
    terrain: Terrain,
    *,
    link_friction: float | None = 0.9,
    collide: bool = True,
) -> None:
    """Add ``terrain``'s boxes to ``spec``'s world body as static geoms named ``terrain_<box>``.

    MuJoCo combines two geoms' friction with max, the original with a product. With
    ``link_friction`` given (all robot links share it; 0.9 is a link's default), every terrain
    geom gets the product (:func:`~rgdsl.mjcf.constants.contact_friction`) and contact
    priority 1, so MuJoCo uses exactly that value for robot–terrain contacts; ``None`` gives
    the terrain's own factor. ``collide=False`` turns the automatic contacts off (the caller
    then adds explicit ``<pair>``s, e.g. when links differ in friction). The other contact
    parameters are the simulation's (sliding friction only, as in Bullet).
    """
    import mujoco

    mu = (
        terrain.friction
        if link_friction is None
        else contact_friction(terrain.friction, link_friction)
    )
    for box in terrain.boxes:
        geom = spec.worldbody.add_geom(
            name=terrain_geom_name(box.name),
            type=mujoco.mjtGeom.mjGEOM_BOX,
            pos=box.center,
            size=box.half_extents,
            rgba=box.rgba,
        )
        geom.friction = (mu, TORSIONAL_FRICTION, ROLLING_FRICTION)
        geom.condim = CONDIM
        geom.priority = 1
        geom.contype = TERRAIN_CONTYPE if collide else 0
        geom.conaffinity = TERRAIN_CONAFFINITY if collide else 0
