"""Compile emitted models and reject designs that cannot be simulated faithfully.

:func:`compile_model` is the one entry point the evaluator needs: robot (+ terrain) → a
validated ``MjModel`` at the start pose. A design whose links interpenetrate at the start pose
is *invalid* (the original rejects it in ``presimulate``, docs/compatibility.md §3):
:func:`check_self_collision` lists the colliding link pairs, :func:`check_design` returns an
:class:`InvalidDesign` (or ``None``) without raising, and :func:`compile_model` raises it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from rgdsl.diag import MjcfCompileError
from rgdsl.mjcf import names
from rgdsl.mjcf.actuators import ActuatorConfig
from rgdsl.mjcf.constants import SELF_PENETRATION_TOLERANCE
from rgdsl.mjcf.contact import ContactConfig
from rgdsl.mjcf.emit import Placement, emit
from rgdsl.mjcf.placement import refusal
from rgdsl.robot.model import Robot

if TYPE_CHECKING:
    import mujoco

    from rgdsl.terrain.model import Terrain

__all__ = [
    "InvalidDesign",
    "check_design",
    "check_self_collision",
    "compile_model",
    "compile_spec",
    "describe_link",
    "self_contacts",
]


class InvalidDesign(MjcfCompileError):
    """A complete design that must not be simulated; ``reason`` says why in one sentence.

    ``pairs`` lists the self-colliding (link, link) index pairs when that is the reason.
    """

    def __init__(self, reason: str, pairs: tuple[tuple[int, int], ...] = ()) -> None:
        super().__init__(reason)
        self.reason = reason
        self.pairs = pairs


def compile_spec(spec: mujoco.MjSpec) -> mujoco.MjModel:
    """``spec.compile()`` with MuJoCo's refusal turned into :class:`MjcfCompileError`."""
    try:
        return spec.compile()
    except ValueError as err:
        raise MjcfCompileError(refusal(err)) from err


def check_self_collision(
    robot: Robot, *, config: ActuatorConfig = ActuatorConfig()
) -> list[tuple[int, int]]:
    """Link pairs (i < j) whose geoms interpenetrate at the start pose, with no terrain.

    Contacts MuJoCo filters (geoms in one rigid body, parent and child bodies) never count,
    which mirrors the original's collision filter (§3). Sorted, without duplicates.
    """
    _, model, data = emit(robot, None, config=config)
    _collide(robot, model, data)
    return self_contacts(model, data)


def _collide(robot: Robot, model: mujoco.MjModel, data: mujoco.MjData) -> None:
    """Contacts at the start pose. Placement computes the kinematics only, so an export
    never pays for collision detection (its arena reached 1.7 GB at 10k overlapping links)."""
    import mujoco

    try:
        mujoco.mj_forward(model, data)
    except mujoco.FatalError as err:
        raise InvalidDesign(
            f"the design's {len(robot.links)} links make more contacts with each other at its "
            f"start pose than MuJoCo's memory arena holds ({err}); it cannot be simulated. "
            f"Use a smaller design, or one whose links do not overlap."
        ) from None


def self_contacts(model: mujoco.MjModel, data: mujoco.MjData) -> list[tuple[int, int]]:
    """Penetrating robot–robot link pairs among ``data``'s current contacts (after mj_forward)."""

    pairs: set[tuple[int, int]] = set()
    for contact in data.contact[: data.ncon]:
        if contact.dist >= -SELF_PENETRATION_TOLERANCE:
            continue
        a = names.link_of_geom_name(_geom_name(model, contact.geom1))
        b = names.link_of_geom_name(_geom_name(model, contact.geom2))
        if a is not None and b is not None:
            pairs.add((min(a, b), max(a, b)))
    return sorted(pairs)


def _geom_name(model: mujoco.MjModel, geom: int) -> str:
    import mujoco

    return mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, geom) or ""


def describe_link(robot: Robot, index: int, graph: Any = None) -> str:
    """``link 15 (long_limb_link, created by rule 'make_body_with_legs')``: how a user finds it.

    Every link's symbol is usually just ``link``, so the component type and the rule that
    created the link's design node say which part of the grammar it is. They come from the
    design graph's node provenance; without a graph only the symbol is known.
    """
    link = robot.links[index]
    attrs = graph.nodes[link.node] if graph is not None and link.node in graph else {}
    type_name = getattr(attrs.get("label"), "type_name", None)
    rule = attrs.get("rule")
    parts = [type_name or link.symbol]
    if rule:
        parts.append(f"created by rule {rule!r}")
    elif graph is not None:
        parts.append("the start node")
    if link.mirrored:
        parts.append("mirrored")
    return f"link {index} ({', '.join(parts)})"


def _invalid(robot: Robot, pairs: list[tuple[int, int]], graph: Any = None) -> InvalidDesign | None:
    if not pairs:
        return None
    shown = ", ".join(
        f"{describe_link(robot, a, graph)} with {describe_link(robot, b, graph)}"
        for a, b in pairs[:4]
    )
    more = f" and {len(pairs) - 4} more pairs" if len(pairs) > 4 else ""
    return InvalidDesign(
        f"the design collides with itself at its start pose: {shown}{more}. The original "
        f"rejects such designs before simulating them; change the joint rotations or link "
        f"lengths (to look at it anyway: rgc render --allow-invalid, which colours the "
        f"colliding links red, or rgc export --allow-invalid).",
        tuple(pairs),
    )


def check_design(
    robot: Robot, *, config: ActuatorConfig = ActuatorConfig(), graph: Any = None
) -> InvalidDesign | None:
    """Why ``robot`` must not be simulated, or ``None`` when it may be.

    ``graph``, the design graph the robot was built from, lets the reason name each link by
    its component type and the rule that made it.
    """
    return _invalid(robot, check_self_collision(robot, config=config), graph)


def compile_model(
    robot: Robot,
    terrain: Terrain | None = None,
    *,
    config: ActuatorConfig = ActuatorConfig(),
    contact: ContactConfig = ContactConfig(),
    placement: Placement = "bullet",
    validate: bool = True,
) -> mujoco.MjModel:
    """A compiled model of ``robot`` at its start pose on ``terrain``.

    Raises :class:`InvalidDesign` when ``validate`` and the robot self-collides, and
    :class:`MjcfCompileError` when MuJoCo refuses the model.
    """
    spec, model, data = emit(robot, terrain, config=config, contact=contact, placement=placement)
    if validate:
        _collide(robot, model, data)
        invalid = _invalid(robot, self_contacts(model, data))
        if invalid is not None:
            raise invalid
    return compile_spec(spec)
