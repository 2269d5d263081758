"""Actuators: MuJoCo servos that behave like the original's Bullet joint motors (§2.4).

The original drives every hinge with Bullet's multibody motor, a *velocity-level constraint*:
each step it asks for the joint velocity ``v* = kp_b·(q_target − q)/dt + v − kd_b·v`` and
applies whatever torque reaches it, clipped to ±torque (1 N·m). With kp_b = 0.01, kd_b = 0.5
and dt = 1/240 the steady state is a velocity servo ``v = kp_b/(kd_b·dt) · e = 4.8 e`` that
holds against loads up to the torque limit: stiff and torque-saturated, not a soft PD.

MuJoCo's position actuator ``τ = kp·(u − q) − kv·q̇`` (clamped to ``forcerange``) reproduces
it when ``kv`` is large and ``kp/kv`` equals the original's ratio: then ``q̇ → (kp/kv)·e``
whenever the torque is below the limit. We therefore choose ``kv`` (the velocity stiffness,
default 2 N·m·s/rad: a velocity error of 0.5 rad/s already saturates the 1 N·m motor) and set

    kp = kv · kp_b / (kd_b · dt)        (= 9.6 N·m/rad with the defaults)

from each joint's own Bullet gains. The implicit-in-velocity integrator (``implicitfast``)
keeps the large ``kv`` stable on the lightest links. Velocity-mode joints (wheels) get a
velocity servo ``τ = kv·(5u − q̇)``: the original scales wheel commands by 5.
"""

from __future__ import annotations

from dataclasses import dataclass

from rgdsl.robot.model import Link

__all__ = ["ActuatorConfig", "servo_gains"]


@dataclass(frozen=True)
class ActuatorConfig:
    """How hinges are actuated.

    Parameters
    ----------
    kv:
        Velocity stiffness in N·m·s/rad (MuJoCo ``kv``), for position and velocity joints.
    kp:
        Position gain in N·m/rad for every position joint; ``None`` derives it per joint
        from the link's Bullet gains as ``kv · joint_kp / (joint_kd · timestep)``.
    velocity_scale:
        Velocity-joint command scale: the target velocity is ``velocity_scale · u`` (5 in the
        original).
    torque:
        Force limit in N·m for every motor; ``None`` uses each link's ``joint_torque``.
    """

    kv: float = 2.0
    kp: float | None = None
    velocity_scale: float = 5.0
    torque: float | None = None

    def __post_init__(self) -> None:
        from rgdsl.diag import ConfigError

        if not self.kv > 0.0:
            raise ConfigError(f"ActuatorConfig.kv must be positive, got {self.kv!r}")
        if self.kp is not None and not self.kp > 0.0:
            raise ConfigError(f"ActuatorConfig.kp must be positive or None, got {self.kp!r}")
        if self.torque is not None and not self.torque > 0.0:
            raise ConfigError(
                f"ActuatorConfig.torque must be positive or None, got {self.torque!r}"
            )


def servo_gains(link: Link, config: ActuatorConfig, timestep: float) -> tuple[float, float]:
    """(kp, kv) of the position servo for ``link``'s hinge."""
    if config.kp is not None:
        return config.kp, config.kv
    if link.joint_kd <= 0.0:
        # No velocity term in the original: fall back to the default ratio (4.8 s⁻¹ at 1/240).
        return config.kv * 0.01 / (0.5 * timestep), config.kv
    return config.kv * link.joint_kp / (link.joint_kd * timestep), config.kv
