"""A numpy reference of the original's joint motor: Bullet's discrete velocity-level law.

This is the specification :mod:`rgdsl.mjcf.actuators` is measured against, written out step
by step so a test can put the two side by side (docs/compatibility.md §2.4, §3). It lives beside
the actuators because it describes what they emulate; it uses MuJoCo only for the rigid-body
terms (joint-space inertia ``M(q)`` and bias forces ``c(q, v)``) of the model it steps, so the
motor law is the only thing being compared. It is slow (Python per step) and contact-free,
which is all a step-response test needs.

One step of length dt, as Bullet's multibody world takes it:

1. **Unconstrained velocity.** ``v_free = v + dt·M⁻¹(−c)`` (gravity, Coriolis; no motor).
2. **Motor targets.** Each motor asks for the joint velocity
   ``v* = kp·(q_t − q)/dt + v_free + kd·(v_t − v_free)`` (Bullet's internal ERP is 1):
   position mode holds ``q_t = u, v_t = 0``; velocity mode (wheels) sets ``v_t = s·u`` and
   ``q_t = q + s·u·dt`` with the scale s = 5. With kp 0.01, kd 0.5, dt 1/240 that is
   ``v* = 2.4·(u − q) + 0.5·v_free``.
3. **Impulses.** Bullet's projected Gauss–Seidel over the motor rows: row i adds
   ``(v*_i − v_i)·m_i`` with ``m_i = 1/(M⁻¹)_ii`` (the DOF's effective inertia, the rest of
   the body free), and the accumulated impulse is clipped to ±torque·dt. Ten sweeps, as
   Bullet's default solver.
4. **Integrate.** ``v ← v_free + M⁻¹·λ``, then ``q ← q + dt·v`` (semi-implicit Euler).

Unclipped, each motor's own velocity therefore follows ``v' = 2.4·e + 0.5·v_free`` whatever
its inertia: a servo of time constant ≈ 0.2 s whose torque is ``m_i·(v* − v_free)/dt``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np

if TYPE_CHECKING:
    import mujoco

__all__ = ["BulletMotor", "MotorReference"]


@dataclass(frozen=True)
class BulletMotor:
    """One joint motor's constants, as the original reads them from the design's edge."""

    kp: float = 0.01
    kd: float = 0.5
    torque: float = 1.0
    mode: Literal["position", "velocity"] = "position"
    velocity_scale: float = 5.0


class MotorReference:
    """Steps a contact-free MuJoCo model with the original's motors instead of its actuators.

    Parameters
    ----------
    model : mujoco.MjModel
        Any model; only its kinematic tree, inertia and gravity are used (its actuators and
        contacts are ignored).
    dofs : sequence of int
        The DOF each motor drives, in command order.
    motors : sequence of BulletMotor
        One per DOF.
    iterations : int
        Gauss–Seidel sweeps (Bullet's default is 10).
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        dofs: list[int] | tuple[int, ...],
        motors: list[BulletMotor] | tuple[BulletMotor, ...],
        *,
        iterations: int = 10,
    ) -> None:
        import mujoco

        if len(dofs) != len(motors):
            raise ValueError(f"{len(dofs)} DOFs but {len(motors)} motors")
        self._mj = mujoco
        self.model = model
        self.data = mujoco.MjData(model)
        self.dofs = np.asarray(dofs, int)
        self.motors = tuple(motors)
        self.iterations = int(iterations)
        self.dt = float(model.opt.timestep)
        jnt = model.dof_jntid[self.dofs]
        self._qadr = model.jnt_qposadr[jnt]

    def reset(self, qpos: np.ndarray | None = None, qvel: np.ndarray | None = None) -> None:
        """Start from ``qpos`` (default the model's ``qpos0``) and ``qvel`` (default rest)."""
        self.data.qpos[:] = self.model.qpos0 if qpos is None else qpos
        self.data.qvel[:] = 0.0 if qvel is None else qvel

    @property
    def qpos(self) -> np.ndarray:
        return self.data.qpos

    @property
    def qvel(self) -> np.ndarray:
        return self.data.qvel

    def step(self, command: np.ndarray) -> np.ndarray:
        """Advance one dt with ``command`` (one value per motor); returns each motor's torque."""
        mj, m, d = self._mj, self.model, self.data
        dt = self.dt
        mj.mj_forward(m, d)  # M(q) and c(q, v) at the step's start
        minv_c = np.empty(m.nv)
        mj.mj_solveM(m, d, minv_c.reshape(1, -1), (-d.qfrc_bias).reshape(1, -1))
        v = d.qvel + dt * minv_c
        unit = np.zeros((len(self.dofs), m.nv))
        unit[np.arange(len(self.dofs)), self.dofs] = 1.0
        cols = np.empty_like(unit)  # row i: M⁻¹ e_i (M is symmetric)
        mj.mj_solveM(m, d, cols, unit)
        q = d.qpos[self._qadr]
        v_free = v[self.dofs].copy()
        target = np.empty(len(self.dofs))
        for i, (motor, u) in enumerate(zip(self.motors, np.asarray(command, float), strict=True)):
            if motor.mode == "velocity":
                vel_t = motor.velocity_scale * u
                pos_err = vel_t * dt
            else:
                vel_t = 0.0
                pos_err = u - q[i]
            target[i] = motor.kp * pos_err / dt + v_free[i] + motor.kd * (vel_t - v_free[i])
        bound = np.array([motor.torque * dt for motor in self.motors])
        impulse = np.zeros(len(self.dofs))
        for _ in range(self.iterations):
            for i, dof in enumerate(self.dofs):
                delta = (target[i] - v[dof]) / cols[i, dof]
                new = float(np.clip(impulse[i] + delta, -bound[i], bound[i]))
                v += (new - impulse[i]) * cols[i]
                impulse[i] = new
        d.qvel[:] = v
        mj.mj_integratePos(m, d.qpos, d.qvel, dt)
        d.time += dt
        return impulse / dt
