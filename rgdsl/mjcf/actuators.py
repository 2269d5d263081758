"""Actuators: MuJoCo servos that behave like the original's Bullet joint motors
(docs/compatibility.md §2.4).

The original drives every hinge with Bullet's multibody motor, a *velocity-level constraint*
(:mod:`rgdsl.mjcf.motor_reference` spells it out): each step it asks for the joint velocity
``v* = kp_b·(q_target − q)/dt + v + kd_b·(v_target − v)`` and applies the impulse that reaches
it, ``m·(v* − v)`` for the DOF's effective inertia m, clipped to ±torque·dt. The response is
therefore the same for every link, ``v' = 2.4·e + 0.5·v`` with the original's kp_b = 0.01,
kd_b = 0.5, dt = 1/240, and the torque it costs scales with the link's inertia.

Four models, picked by :attr:`ActuatorConfig.model`:

``"bullet"`` (default) — the discrete law itself, per DOF. MuJoCo's ``implicitfast``
    integrator takes the actuator's damping implicitly, ``v' = v + dt·(kp·e − kv·v + f) /
    (m + dt·kv)``. Matching that to Bullet's ``v' = (1 − kd_b)·v + (kp_b/dt)·e +
    (1 − kd_b)·dt·f/m`` term by term gives, for each DOF's effective inertia m,

        kv = kd_b/(1 − kd_b) · m/dt,      kp = kp_b/(1 − kd_b) · m/dt²

    (= m/dt and 4.8·m/dt with the defaults), which reproduces the unclipped law exactly,
    external forces included. m is ``1/(M⁻¹)_ii`` of the joint-space inertia at the start
    pose (MuJoCo's ``dof_invweight0``: the rest of the robot free, as Bullet's solver row
    sees it). The force limit is ±torque on MuJoCo's *nominal* force, which is (1 − kd_b)⁻¹
    = 2× the force the step actually applies while unclipped: it clips from half the torque
    on and then applies the full torque, the one place the two differ (measured in
    ``docs/fidelity.md``). Velocity joints (wheels): target velocity ``s·u``, target position
    ``q + s·u·dt`` (s = 5) give ``τ = g·u − kv·q̇`` with ``g = (kp_b + kd_b)·s·m/((1 − kd_b)·dt)``,
    the same kv, so the wheel settles at ``(kp_b/kd_b + 1)·s·u = 5.1·u`` rad/s as in the
    original.

``"servo"`` — the previous fixed-gain servo: ``τ = kp·(u − q) − kv·q̇`` with one kv for
    every joint (default 2 N·m·s/rad) and ``kp = kv·kp_b/(kd_b·dt)`` (9.6 N·m/rad), the
    stiff-limit reading of the law (``q̇ → 4.8·e``). On light links its nominal force reaches
    the limit long before the original's motor would, and the clipped step then applies the
    full torque to a tiny inertia; the evaluations measured in ``docs/fidelity.md`` walk
    slower with it. Velocity joints: ``τ = kv·(s·u − q̇)``.

``"constraint"`` — the law as a constraint row, solved together with the contacts as
    Bullet's motor row is. The actuator drives a *dial*: a contact-free hinge on its own world
    body with an armature (:data:`DIAL_INERTIA`) far above any robot DOF's, integrated with
    explicit gains ``kv = kd_b·I/dt``, ``kp = kp_b·I/dt²`` (the model uses semi-implicit
    Euler), so the dial follows ``ṙ' = (1 − kd_b)·ṙ + kp_b·(u − r)/dt`` exactly, unloaded. A
    joint equality ``q = r`` with direct stiffness kp_b/dt² and damping kd_b/dt and impedance
    :data:`MOTOR_IMPEDANCE` adds the dial's acceleration to the hinge's and corrects the
    difference with the same law; by linearity the hinge then follows ``q̇' = (1 − kd_b)·q̇ +
    kp_b·(u − q)/dt`` whatever the dial's state, and a contact load no longer deflects it (the
    1 − d leak aside). Velocity joints: damping only, target velocity as above. The dial's
    force limit ``torque·I/m`` clips its step where the original clips the unloaded joint's
    impulse. **What it does not reproduce: the torque limit under load.** An equality row's
    force is unbounded, so a stalled or impacted joint pushes with far more than its torque
    (measured in ``docs/fidelity.md``).

``"clutch"`` — the same dial, coupled to the hinge by a fixed tendon ``q − r`` whose
    friction loss (the joint's torque, velocity damping 1/dt) locks the hinge's velocity to
    the dial's: MuJoCo's friction rows are bounded exactly, as Bullet's clipped impulse is, so
    the torque limit holds under load. The price: a friction row is velocity-level (MuJoCo has
    no bounded row with a position term), so every slip stays as an offset between hinge and
    dial that nothing undoes, where Bullet's row recomputes its target from the joint's actual
    position. Unsaturated it follows the law exactly, like ``"constraint"``.

Why not both: Bullet's motor row is bounded *and* position-level. In MuJoCo a bounded row
(friction loss) has no position term, and any coupling that lets position enter through a
second body stores the slip in that body's position; an unbounded equality cannot be clipped.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Literal

from rgdsl.robot.model import Link

__all__ = [
    "ACTUATOR_MODELS",
    "ActuatorConfig",
    "ConstraintMotor",
    "bullet_gains",
    "constraint_motor",
    "servo_gains",
]

ActuatorModel = Literal["bullet", "servo", "constraint", "clutch"]
#: the actuator models :class:`ActuatorConfig` accepts, default first
ACTUATOR_MODELS: tuple[str, ...] = ("bullet", "servo", "constraint", "clutch")

#: ``"constraint"``: the dial's rotational inertia (armature, kg·m²). It only has to dwarf
#: the effective inertia of every robot DOF (at most ~1e-2 kg·m²), so that the equality's
#: reaction (at most the joint's load) barely moves the dial.
DIAL_INERTIA: float = 1.0
#: ``"constraint"``: impedance of the motor equality (MuJoCo's solimp d, flat). The fraction
#: 1 − d of every load on the joint leaks past the constraint, as a spring would.
MOTOR_IMPEDANCE: float = 0.9999


@dataclass(frozen=True)
class ActuatorConfig:
    """How hinges are actuated (see the module docstring for the two models).

    Parameters
    ----------
    model:
        ``"bullet"`` (the original's discrete motor law, per-DOF gains from the effective
        inertia), ``"servo"`` (one fixed-gain servo for every joint), ``"constraint"`` (the
        law as a joint equality to a dial, solved with the contacts) or ``"clutch"`` (the
        dial coupled by a bounded friction row).
    kv:
        ``"servo"`` only: velocity stiffness in N·m·s/rad.
    kp:
        ``"servo"`` only: position gain in N·m/rad for every position joint; ``None`` derives
        it per joint from the link's Bullet gains as ``kv · joint_kp / (joint_kd · timestep)``.
    velocity_scale:
        Velocity-joint command scale s (5 in the original).
    torque:
        Force limit in N·m for every motor; ``None`` uses each link's ``joint_torque``.
    """

    model: ActuatorModel = "bullet"
    kv: float = 2.0
    kp: float | None = None
    velocity_scale: float = 5.0
    torque: float | None = None

    def __post_init__(self) -> None:
        from rgdsl.diag import ConfigError

        if self.model not in ACTUATOR_MODELS:
            raise ConfigError(
                f"ActuatorConfig.model must be one of {', '.join(ACTUATOR_MODELS)}, "
                f"got {self.model!r}"
            )
        if not self.kv > 0.0:
            raise ConfigError(f"ActuatorConfig.kv must be positive, got {self.kv!r}")
        if self.kp is not None and not self.kp > 0.0:
            raise ConfigError(f"ActuatorConfig.kp must be positive or None, got {self.kp!r}")
        if self.torque is not None and not self.torque > 0.0:
            raise ConfigError(
                f"ActuatorConfig.torque must be positive or None, got {self.torque!r}"
            )

    def to_dict(self) -> dict[str, Any]:
        """Every field, JSON-ready: what results and store identities record."""
        return dataclasses.asdict(self)

    @classmethod
    def of(cls, value: object = None) -> ActuatorConfig:
        """A config from itself, a model name (one of :data:`ACTUATOR_MODELS`: that model's
        defaults), a mapping of fields (as results record it) or ``None`` (the
        default)."""
        from rgdsl.settings import config_of

        return config_of(cls, value, "actuator", lambda name: cls(model=name))  # type: ignore[arg-type]


def servo_gains(link: Link, config: ActuatorConfig, timestep: float) -> tuple[float, float]:
    """(kp, kv) of the fixed-gain position servo for ``link``'s hinge."""
    if config.kp is not None:
        return config.kp, config.kv
    if link.joint_kd <= 0.0:
        # No velocity term in the original: fall back to the default ratio (4.8 s⁻¹ at 1/240).
        return config.kv * 0.01 / (0.5 * timestep), config.kv
    return config.kv * link.joint_kp / (link.joint_kd * timestep), config.kv


def bullet_gains(
    link: Link, inertia: float, config: ActuatorConfig, timestep: float
) -> tuple[float, float]:
    """(gain, kv) reproducing the original's motor on a DOF of effective ``inertia`` (kg·m²).

    Position joints: gain is kp of ``τ = kp·(u − q) − kv·q̇``; velocity joints: gain is g of
    ``τ = g·u − kv·q̇``. Raises :class:`MjcfCompileError` for a motor gain the law cannot
    represent (kd ≥ 1 asks for the whole velocity each step, an infinite damper).
    """
    from rgdsl.diag import MjcfCompileError

    kp_b, kd_b = link.joint_kp, link.joint_kd
    if not 0.0 <= kd_b < 1.0 or kp_b < 0.0:
        raise MjcfCompileError(
            f"link {link.index} (design node {link.node}, symbol {link.symbol!r}): motor gains "
            f"kp={kp_b}, kd={kd_b} cannot be reproduced by the 'bullet' actuator model, which "
            f"needs 0 <= kd < 1 and kp >= 0; change the joint's kd or use "
            f"ActuatorConfig(model='servo')."
        )
    keep = 1.0 - kd_b
    kv = kd_b / keep * inertia / timestep
    if link.joint_control == "velocity":
        return (kp_b + kd_b) * config.velocity_scale * inertia / (keep * timestep), kv
    return kp_b / keep * inertia / timestep**2, kv


@dataclass(frozen=True)
class ConstraintMotor:
    """What the ``"constraint"`` model emits for one motor (see :func:`constraint_motor`)."""

    dial_armature: float
    dial_mass: float
    gain: float
    kv: float
    dial_force: float
    solref: tuple[float, float]
    solimp: tuple[float, float, float, float, float]
    clutch_torque: float
    clutch_solref: tuple[float, float]
    clutch_solimp: tuple[float, float, float, float, float]


def constraint_motor(
    link: Link, inertia: float, config: ActuatorConfig, timestep: float
) -> ConstraintMotor:
    """The dial and motor equality reproducing the original's motor on a DOF of ``inertia``.

    The dial follows the discrete law unloaded, integrated explicitly (the model uses MuJoCo's
    semi-implicit Euler, so the constraint solver and the integrator see the same dial
    acceleration): ``kv = kd_b·I/dt``, ``kp = kp_b·I/dt²`` give ``ṙ' = (1 − kd_b)·ṙ +
    kp_b·(u − r)/dt`` exactly. Its force limit ``torque·I/inertia`` clips the dial's step where
    the original clips the joint's unloaded impulse. The equality ``q = r`` with direct
    stiffness kp_b/dt² and damping kd_b/dt (velocity mode: damping only) then gives the joint
    ``q̇' = (1 − kd_b)·q̇ + kp_b·(u − q)/dt`` whatever the dial's state, solved together with
    the contacts.
    """
    from rgdsl.diag import MjcfCompileError

    kp_b, kd_b = link.joint_kp, link.joint_kd
    if not 0.0 <= kd_b < 1.0 or kp_b < 0.0:
        raise MjcfCompileError(
            f"link {link.index} (design node {link.node}, symbol {link.symbol!r}): motor gains "
            f"kp={kp_b}, kd={kd_b} cannot be reproduced by the 'constraint' actuator model, "
            f"which needs 0 <= kd < 1 and kp >= 0; change the joint's kd or use "
            f"ActuatorConfig(model='servo')."
        )
    dial_mass = 1e-6
    dial = DIAL_INERTIA + dial_mass
    kv = kd_b * dial / timestep
    if link.joint_control == "velocity":
        gain = (kp_b + kd_b) * config.velocity_scale * dial / timestep
        stiffness = 0.0
    else:
        gain = kp_b * dial / timestep**2
        stiffness = kp_b / timestep**2
    torque = config.torque if config.torque is not None else link.joint_torque
    # Flat impedance d: MuJoCo's direct solref then gives the row exactly this stiffness and
    # damping (its acceleration is d·aref + (1 − d)·the unconstrained one).
    d = MOTOR_IMPEDANCE
    return ConstraintMotor(
        dial_armature=DIAL_INERTIA,
        dial_mass=dial_mass,
        gain=gain,
        kv=kv,
        dial_force=torque * dial / inertia,
        solref=(-stiffness, -kd_b / timestep),
        solimp=(d, d, 0.001, 0.5, 2.0),
        clutch_torque=torque,
        # Friction rows have no stiffness; damping 1/dt locks the velocities within the step.
        clutch_solref=(-1.0, -1.0 / timestep),
        clutch_solimp=(d, d, 0.001, 0.5, 2.0),
    )
