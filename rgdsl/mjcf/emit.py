"""Emit a :class:`Robot` (and optionally a terrain) as a MuJoCo model, through ``mujoco.MjSpec``.

The mapping from the original's Bullet robot (docs/compatibility.md §2.3, §3, §9):

- **Bodies.** Each rigid group (a link plus everything welded to it by fixed joints) is one
  MuJoCo body named after its first link; its frame is that link's frame (the capsule
  centre). A hinge child starts a new body. The root body carries a free joint.
- **Frames.** A child's pivot is at ``(offset − 0.5)·L_parent`` along the parent's x, its
  orientation is parent × conj(joint rotation) and its centre lies ``0.5·L_child`` along its
  own x from the pivot. The hinge sits at the pivot with the link's axis (child frame).
- **World.** The root starts at :data:`~rgdsl.mjcf.frames.ROOT_QUAT` (original's 180° about y,
  then y-up → z-up), front (max x of the loose AABB) at x = 0, lowest point at z = 0.
- **Mass.** length × density per link, Bullet's box-approximated capsule inertia, summed per
  body about its centre of mass (``explicitinertial``).
- **Contacts.** condim 3; the friction cone and softness of every geom and pair are the
  :class:`~rgdsl.mjcf.contact.ContactConfig`'s (default MuJoCo's pyramidal cone and soft
  contacts; the elliptic cone with noslip sweeps and Bullet's hard contact law are closer to
  Bullet and cost more per step: :mod:`rgdsl.mjcf.contact`), no restitution.
  Robot–terrain friction is the original's *product*
  ``terrain.friction × link.friction``: terrain geoms get that value and contact priority 1,
  so MuJoCo uses it instead of its default max. Self-collision follows MuJoCo's parent filter,
  which with merged rigid groups reproduces the original's filter (§3, one documented
  difference: a hinge child never touches its parent's welded links).
- **Actuators.** One per hinge in DOF order, see :mod:`rgdsl.mjcf.actuators`.

The output is a pure function of its inputs: the same robot gives byte-identical XML.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Literal

from rgdsl.diag import MjcfCompileError
from rgdsl.mjcf import names
from rgdsl.mjcf.actuators import ActuatorConfig, bullet_gains, constraint_motor, servo_gains
from rgdsl.mjcf.constants import (
    CONDIM,
    GRAVITY,
    ROLLING_FRICTION,
    TIMESTEP,
    TORSIONAL_FRICTION,
    contact_friction,
)
from rgdsl.mjcf.contact import ContactConfig
from rgdsl.mjcf.frames import ROOT_QUAT, quat_conj, quat_rotate, transform_compose
from rgdsl.mjcf.inertia import composite_inertia
from rgdsl.robot.model import Link, Robot
from rgdsl.vectors import Quat, Vec3

if TYPE_CHECKING:
    import mujoco

    from rgdsl.terrain.model import Terrain

__all__ = ["MAX_MJCF_LINKS", "Placement", "emit", "link_poses", "to_spec", "to_xml_string"]

#: The largest robot emitted. MuJoCo's own model building grows quadratically with the number
#: of bodies (about 20-40 s for 10,000 links on one core, so hours at the 100,000 links a
#: design may unfold into); past this a clear error beats an export that never ends.
MAX_MJCF_LINKS = 10_000

Placement = Literal["bullet", "tight"]

_IDENTITY: Quat = (1.0, 0.0, 0.0, 0.0)
_ORIGIN: Vec3 = (0.0, 0.0, 0.0)
#: contype / conaffinity bits: robot geoms collide with each other and with terrain geoms.
ROBOT_CONTYPE, ROBOT_CONAFFINITY = 1, 1
MODEL_NAME = "rgdsl_robot"


def to_spec(
    robot: Robot,
    terrain: Terrain | None = None,
    *,
    config: ActuatorConfig = ActuatorConfig(),
    contact: ContactConfig = ContactConfig(),
    placement: Placement = "bullet",
) -> mujoco.MjSpec:
    """The MjSpec of ``robot`` at its start pose, on ``terrain`` when given.

    ``contact`` is the friction cone and contact softness of every geom and pair
    (:mod:`rgdsl.mjcf.contact`). ``placement`` picks the bounding box used to put the robot's
    front at x = 0 and its lowest point at z = 0: ``"bullet"`` (the original's loose
    rotated-box AABB of each capsule) or ``"tight"`` (the exact capsule extents).
    """
    return emit(robot, terrain, config=config, contact=contact, placement=placement)[0]


def emit(
    robot: Robot,
    terrain: Terrain | None = None,
    *,
    config: ActuatorConfig = ActuatorConfig(),
    contact: ContactConfig = ContactConfig(),
    placement: Placement = "bullet",
) -> tuple[mujoco.MjSpec, mujoco.MjModel, mujoco.MjData]:
    """:func:`to_spec`, plus the robot-only model and data (root at the origin, after
    ``mj_kinematics``) that placement compiled, so callers can detect self-contacts without a
    second compile."""
    from rgdsl.mjcf.placement import start_position

    _validate(robot)
    spec = _robot_spec(robot, config)
    position, model, data = start_position(spec, placement)
    spec.body(names.body_name(0)).pos = position
    if config.model == "bullet":
        _set_bullet_gains(spec, robot, model, config)
    elif config.model in ("constraint", "clutch"):
        _add_constraint_motors(spec, robot, model, config)
    if terrain is not None:
        _add_terrain(spec, robot, terrain)
    contact.apply(spec)  # every geom and pair, the robot's and the terrain's
    return spec, model, data


def to_xml_string(
    robot: Robot,
    terrain: Terrain | None = None,
    *,
    config: ActuatorConfig = ActuatorConfig(),
    contact: ContactConfig = ContactConfig(),
    placement: Placement = "bullet",
) -> str:
    """MJCF text of :func:`to_spec`'s model (loads in MuJoCo and dm_control alike)."""
    return to_spec(robot, terrain, config=config, contact=contact, placement=placement).to_xml()


def link_poses(
    robot: Robot,
) -> tuple[tuple[int, ...], list[tuple[Vec3, Quat]], dict[int, tuple[Vec3, Quat]]]:
    """Rigid groups, each link's pose in its body frame, and each body's pose in its parent body.

    Returns ``(groups, in_body, body_pose)``: ``groups[i]`` is link i's group root,
    ``in_body[i]`` the (centre, orientation) of link i in that body's frame, and
    ``body_pose[g]`` the pose of body g in its parent body's frame (the root's is identity).
    """
    groups = names.rigid_groups(robot)
    in_body: list[tuple[Vec3, Quat]] = []
    body_pose: dict[int, tuple[Vec3, Quat]] = {0: (_ORIGIN, _IDENTITY)}
    for link in robot.links:
        if link.parent < 0:
            in_body.append((_ORIGIN, _IDENTITY))
            continue
        parent = robot.links[link.parent]
        rel_quat = quat_conj(link.joint_rotation)
        along = quat_rotate(rel_quat, (0.5 * link.length, 0.0, 0.0))
        pivot_x = (link.joint_offset - 0.5) * parent.length
        rel_pos = (pivot_x + along[0], along[1], along[2])
        ppos, pquat = in_body[link.parent]
        pose = transform_compose(ppos, pquat, rel_pos, rel_quat)
        if groups[link.index] == link.index:
            body_pose[link.index] = pose
            in_body.append((_ORIGIN, _IDENTITY))
        else:
            in_body.append(pose)
    return groups, in_body, body_pose


def _validate(robot: Robot) -> None:
    """Reject robots MuJoCo could not simulate the way the original does, naming the link."""
    if not robot.links:
        raise MjcfCompileError("the robot has no links; a complete design has at least one")
    if len(robot.links) > MAX_MJCF_LINKS:
        raise MjcfCompileError(
            f"the robot has {len(robot.links)} links, more than the {MAX_MJCF_LINKS} rgdsl "
            f"emits as a MuJoCo model (MuJoCo's model building grows quadratically with the "
            f"number of bodies); derive a smaller design"
        )
    for position, link in enumerate(robot.links):
        where = f"link {link.index} (design node {link.node}, symbol {link.symbol!r})"
        if link.index != position or (link.parent < 0) != (link.index == 0):
            raise MjcfCompileError(f"{where}: links must be in BFS order with the root first")
        if link.parent >= link.index:
            raise MjcfCompileError(f"{where}: its parent {link.parent} comes after it")
        if link.index > 0 and link.joint_type not in ("fixed", "hinge"):
            raise MjcfCompileError(
                f"{where}: joint type {link.joint_type!r} cannot be simulated; only 'fixed' "
                f"and 'hinge' joints are (is the design complete?)"
            )
        if link.shape not in ("capsule", "cylinder"):
            raise MjcfCompileError(f"{where}: unknown shape {link.shape!r}")
        if not (link.length > 0.0 and link.radius > 0.0 and link.density > 0.0):
            raise MjcfCompileError(
                f"{where}: length, radius and density must be positive "
                f"(got {link.length}, {link.radius}, {link.density})"
            )


def _new_spec() -> mujoco.MjSpec:
    """An empty model with the original's options and a light to render by."""
    import mujoco

    spec = mujoco.MjSpec()
    spec.modelname = MODEL_NAME
    spec.compiler.degree = False
    spec.option.timestep = TIMESTEP
    spec.option.gravity = GRAVITY
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.visual.headlight.ambient = (0.35, 0.35, 0.35)
    spec.visual.headlight.diffuse = (0.5, 0.5, 0.5)
    spec.worldbody.add_light(
        name="sun", pos=(0.0, 0.0, 4.0), dir=(0.3, 0.2, -1.0), castshadow=False
    )
    return spec


def _robot_spec(robot: Robot, config: ActuatorConfig) -> mujoco.MjSpec:

    spec = _new_spec()
    groups, in_body, body_pose = link_poses(robot)
    bodies: dict[int, mujoco.MjsBody] = {}
    for link in robot.links:
        group = groups[link.index]
        if group == link.index:
            if link.parent < 0:
                body = spec.worldbody.add_body(name=names.body_name(0), quat=ROOT_QUAT)
                body.add_freejoint(name=names.ROOT_JOINT)
            else:
                pos, quat = body_pose[link.index]
                body = bodies[groups[link.parent]].add_body(
                    name=names.body_name(link.index), pos=pos, quat=quat
                )
                _add_hinge(body, link)
            bodies[group] = body
        _add_geom(bodies[group], link, *in_body[link.index])
    parts: dict[int, list[tuple[Link, Vec3, Quat]]] = {group: [] for group in bodies}
    for link in robot.links:
        parts[groups[link.index]].append((link, *in_body[link.index]))
    for group, body in bodies.items():
        body.explicitinertial = True
        body.mass, body.ipos, body.fullinertia = composite_inertia(parts[group])
    for link in robot.dof_links:
        _add_actuator(spec, link, config)
    return spec


def _add_hinge(body: mujoco.MjsBody, link: Link) -> None:
    import mujoco

    joint = body.add_joint(
        name=names.hinge_name(link.index),
        type=mujoco.mjtJoint.mjJNT_HINGE,
        pos=(-0.5 * link.length, 0.0, 0.0),
        axis=link.joint_axis,
    )
    if link.joint_limits is not None:
        joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE
        joint.range = link.joint_limits
    else:
        joint.limited = mujoco.mjtLimited.mjLIMITED_FALSE


def _add_geom(body: mujoco.MjsBody, link: Link, pos: Vec3, quat: Quat) -> None:
    import mujoco

    axis = quat_rotate(quat, (0.5 * link.length, 0.0, 0.0))
    start = (pos[0] - axis[0], pos[1] - axis[1], pos[2] - axis[2])
    end = (pos[0] + axis[0], pos[1] + axis[1], pos[2] + axis[2])
    shape = (
        mujoco.mjtGeom.mjGEOM_CYLINDER
        if link.shape == "cylinder"
        else mujoco.mjtGeom.mjGEOM_CAPSULE
    )
    geom = body.add_geom(
        name=names.geom_name(link.index),
        type=shape,
        fromto=(*start, *end),
        size=(link.radius, 0.0, 0.0),
        rgba=(*link.color, 1.0),
    )
    geom.friction = (link.friction, TORSIONAL_FRICTION, ROLLING_FRICTION)
    geom.condim = CONDIM
    geom.contype = ROBOT_CONTYPE
    geom.conaffinity = ROBOT_CONAFFINITY


def _add_actuator(spec: mujoco.MjSpec, link: Link, config: ActuatorConfig) -> None:
    import mujoco

    torque = config.torque if config.torque is not None else link.joint_torque
    actuator = spec.add_actuator(
        name=names.actuator_name(link.index),
        target=names.hinge_name(link.index),
        trntype=mujoco.mjtTrn.mjTRN_JOINT,
    )
    if link.joint_control == "velocity":
        actuator.gaintype = mujoco.mjtGain.mjGAIN_FIXED
        actuator.biastype = mujoco.mjtBias.mjBIAS_AFFINE
        actuator.gainprm[0] = config.kv * config.velocity_scale
        actuator.biasprm[:3] = (0.0, 0.0, -config.kv)
    else:
        kp, kv = servo_gains(link, config, TIMESTEP)
        actuator.set_to_position(kp=kp, kv=kv)
    actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE
    actuator.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
    actuator.forcerange = (-torque, torque)


def _set_bullet_gains(
    spec: mujoco.MjSpec, robot: Robot, model: mujoco.MjModel, config: ActuatorConfig
) -> None:
    """Per-DOF gains of the ``"bullet"`` actuator model from the placement model's inertia.

    ``dof_invweight0`` is diag(M⁻¹) at the start pose (compiled with the root free, which is
    how Bullet's solver sees a motor row); actuator i drives ``robot.dof_links[i]``.
    """
    import mujoco

    for link in robot.dof_links:
        joint = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, names.hinge_name(link.index))
        inertia = 1.0 / float(model.dof_invweight0[model.jnt_dofadr[joint]])
        gain, kv = bullet_gains(link, inertia, config, TIMESTEP)
        actuator = spec.actuator(names.actuator_name(link.index))
        actuator.gainprm[0] = gain
        if link.joint_control == "velocity":
            actuator.biasprm[:3] = (0.0, 0.0, -kv)
        else:
            actuator.biasprm[:3] = (0.0, -gain, -kv)


def _add_constraint_motors(
    spec: mujoco.MjSpec, robot: Robot, model: mujoco.MjModel, config: ActuatorConfig
) -> None:
    """The ``"constraint"`` actuator model: a dial per motor and a joint equality to it.

    Each motor's actuator drives a contact-free *dial* (a hinge on its own world body whose
    armature dwarfs the robot's links), which follows the original's motor law unloaded; a
    joint equality ``hinge = dial`` with the law's stiffness and damping, solved with the
    contacts, makes the hinge follow (see :mod:`rgdsl.mjcf.actuators`).
    """
    import mujoco

    spec.option.integrator = mujoco.mjtIntegrator.mjINT_EULER
    for link in robot.dof_links:
        joint = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, names.hinge_name(link.index))
        inertia = 1.0 / float(model.dof_invweight0[model.jnt_dofadr[joint]])
        motor = constraint_motor(link, inertia, config, TIMESTEP)
        dial = spec.worldbody.add_body(name=names.dial_body_name(link.index))
        dial.explicitinertial = True
        dial.mass = motor.dial_mass
        dial.inertia = (motor.dial_mass,) * 3
        dial.add_joint(
            name=names.dial_name(link.index),
            type=mujoco.mjtJoint.mjJNT_HINGE,
            axis=(0.0, 0.0, 1.0),
            armature=motor.dial_armature,
            limited=mujoco.mjtLimited.mjLIMITED_FALSE,
        )
        actuator = spec.actuator(names.actuator_name(link.index))
        actuator.target = names.dial_name(link.index)
        actuator.gainprm[0] = motor.gain
        if link.joint_control == "velocity":
            actuator.biasprm[:3] = (0.0, 0.0, -motor.kv)
        else:
            actuator.biasprm[:3] = (0.0, -motor.gain, -motor.kv)
        actuator.forcerange = (-motor.dial_force, motor.dial_force)
        if config.model == "clutch":
            clutch = spec.add_tendon(name=names.motor_equality_name(link.index))
            clutch.wrap_joint(names.hinge_name(link.index), 1.0)
            clutch.wrap_joint(names.dial_name(link.index), -1.0)
            clutch.frictionloss = motor.clutch_torque
            clutch.solref_friction = motor.clutch_solref
            clutch.solimp_friction = motor.clutch_solimp
            continue
        equality = spec.add_equality(
            name=names.motor_equality_name(link.index),
            type=mujoco.mjtEq.mjEQ_JOINT,
            name1=names.hinge_name(link.index),
            name2=names.dial_name(link.index),
        )
        equality.data[:5] = (0.0, 1.0, 0.0, 0.0, 0.0)
        equality.solref = motor.solref
        equality.solimp = motor.solimp


def _add_terrain(spec: mujoco.MjSpec, robot: Robot, terrain: Terrain) -> None:
    from rgdsl.mjcf.terrain import add_terrain

    frictions = sorted({link.friction for link in robot.links})
    if len(frictions) == 1:
        add_terrain(spec, terrain, link_friction=frictions[0])
        return
    # Links disagree: one explicit contact pair per (link, terrain geom) carries each product.
    add_terrain(spec, terrain, link_friction=None, collide=False)
    for link in robot.links:
        for box in terrain.boxes:
            mu = contact_friction(terrain.friction, link.friction)
            spec.add_pair(
                geomname1=names.geom_name(link.index),
                geomname2=names.terrain_geom_name(box.name),
                condim=CONDIM,
                friction=(mu, mu, TORSIONAL_FRICTION, ROLLING_FRICTION, ROLLING_FRICTION),
            )
