"""The ``bullet`` and ``constraint`` motors follow the original's discrete motor law.

Each test drives a contact-free robot (gravity off, root floating) twice from the same start:
once through MuJoCo with the emitted actuators, once through the numpy reference of Bullet's
motor (rgdsl.mjcf.motor_reference), and compares the joint trajectories over one second (240
steps).

Stated tolerances, as a fraction of the commanded step:

- ``bullet``: 0.1 % for a single hinge (the mapping is exact there: the residue is MuJoCo's
  velocity-dependent bias forces), 2 % for the two-link chain while no motor saturates
  (MuJoCo's per-DOF gains see each joint's own effective inertia; Bullet's Gauss–Seidel solves
  the two motor rows jointly), 5 % through saturation (MuJoCo clips the nominal force, which is
  twice the applied one: see rgdsl.mjcf.actuators).
- ``constraint``, ``clutch``: 0.01 % for a single hinge and 0.2 % for the two-link chain (the
  motor rows are solved jointly, as Bullet's are; the residue is the rows' impedance, 1e-4 of
  the motion leaks), 0.1 % for the wheel, 10 % through saturation (``constraint`` clips only the
  unloaded dial, so the joint's own torque is not bounded; ``clutch`` bounds it exactly but
  keeps each slip as an offset from its dial: see rgdsl.mjcf.actuators).
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
import robots

from rgdsl.mjcf import ActuatorConfig, compile_model, names
from rgdsl.mjcf.motor_reference import BulletMotor, MotorReference
from rgdsl.robot.model import Robot

BODY_DENSITY = robots.TOTAL_BODY_MASS / robots.BODY_LENGTH
LIFT = dict(axis=(0.0, 0.0, 1.0))


def single_hinge(**leg: object) -> Robot:
    return Robot(
        (
            robots.link(0, -1, kind="body", density=BODY_DENSITY),
            robots.link(1, 0, kind="upper", **{**LIFT, **leg}),  # type: ignore[arg-type]
        )
    )


def two_link_chain() -> Robot:
    return Robot(
        (
            robots.link(0, -1, kind="body", density=BODY_DENSITY),
            robots.link(1, 0, kind="upper", **LIFT),  # type: ignore[arg-type]
            robots.link(2, 1, kind="lower", **robots.OBTUSE_LIFT),  # type: ignore[arg-type]
        )
    )


def wheel() -> Robot:
    return Robot(
        (
            robots.link(0, -1, kind="body", density=BODY_DENSITY),
            robots.link(
                1,
                0,
                kind="wheel",
                control="velocity",
                shape="cylinder",
                length=0.05,
                radius=0.1,
                axis=(1.0, 0.0, 0.0),
            ),
        )
    )


def responses(robot: Robot, command: list[float], nstep: int = 240, **config: object):
    """(MuJoCo, reference) joint positions and velocities after every step, and torques."""
    model = compile_model(robot, None, config=ActuatorConfig(**config), validate=False)  # type: ignore[arg-type]
    model.opt.gravity[:] = 0.0
    joints = [
        mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, names.hinge_name(link.index))
        for link in robot.dof_links
    ]
    qadr, dofs = model.jnt_qposadr[joints], model.jnt_dofadr[joints]
    torque = config.get("torque")
    motors = [
        BulletMotor(
            torque=float(torque) if torque is not None else link.joint_torque,  # type: ignore[arg-type]
            mode="velocity" if link.joint_control == "velocity" else "position",
        )
        for link in robot.dof_links
    ]
    ref = MotorReference(model, list(dofs), motors)
    ref.reset()
    data = mujoco.MjData(model)
    data.ctrl[:] = command
    out = {k: [] for k in ("q_mj", "q_ref", "v_mj", "v_ref", "f_mj", "f_ref")}
    for _ in range(nstep):
        mujoco.mj_step(model, data)
        out["f_ref"].append(ref.step(np.asarray(command, float)))
        # The torque on each hinge: its actuator's (bullet, servo) or its motor equality's.
        out["f_mj"].append(data.qfrc_actuator[dofs] + data.qfrc_constraint[dofs])
        out["q_mj"].append(data.qpos[qadr].copy())
        out["q_ref"].append(ref.qpos[qadr].copy())
        out["v_mj"].append(data.qvel[dofs].copy())
        out["v_ref"].append(ref.qvel[dofs].copy())
    return {k: np.array(v) for k, v in out.items()}


def test_the_reference_asks_for_the_originals_velocity_and_clips_the_impulse() -> None:
    # One hinge from rest, 0.3 rad away: v' = 2.4·e exactly (kp/dt = 2.4, v_free = 0).
    robot = single_hinge()
    model = compile_model(robot, None, validate=False)
    model.opt.gravity[:] = 0.0
    dof = int(model.jnt_dofadr[model.actuator_trnid[0, 0]])
    ref = MotorReference(model, [dof], [BulletMotor()])
    ref.reset()
    torque = ref.step(np.array([0.3]))
    assert ref.qvel[dof] == pytest.approx(2.4 * 0.3, rel=1e-9)
    # A weak motor cannot reach it: the torque sits at its limit.
    weak = MotorReference(model, [dof], [BulletMotor(torque=0.01)])
    weak.reset()
    assert weak.step(np.array([0.3]))[0] == pytest.approx(0.01)
    assert 0.0 < torque[0] < 1.0


def test_a_hinge_follows_the_originals_motor_step_for_step() -> None:
    run = responses(single_hinge(), [0.3])
    assert np.abs(run["q_mj"] - run["q_ref"]).max() < 1e-3 * 0.3
    assert run["q_ref"][-1, 0] == pytest.approx(0.3, abs=0.01)  # settled within the second


def test_a_two_link_chain_follows_the_law_within_two_percent() -> None:
    run = responses(two_link_chain(), [0.3, -0.3])
    assert np.abs(run["f_ref"]).max() < 1.0  # no saturation in this test
    assert np.abs(run["q_mj"] - run["q_ref"]).max() < 0.02 * 0.3


def test_a_saturating_step_follows_the_law_within_five_percent() -> None:
    run = responses(two_link_chain(), [1.5, 1.5], torque=0.2)
    assert np.isclose(np.abs(run["f_ref"]), 0.2).any()  # the reference saturates
    assert np.abs(run["f_mj"]).max() <= 0.2 + 1e-12  # MuJoCo never exceeds the limit
    assert np.abs(run["q_mj"] - run["q_ref"]).max() < 0.05 * 1.5


def test_a_wheel_follows_the_velocity_mode_law() -> None:
    run = responses(wheel(), [1.0])
    # Both settle at (kp/kd + 1)·5·u = 5.1 rad/s for u = 1.
    assert run["v_ref"][-1, 0] == pytest.approx(5.1, rel=1e-3)
    assert np.abs(run["v_mj"] - run["v_ref"]).max() < 1e-3 * 5.1


def test_the_fixed_gain_servo_is_kept_as_an_alternative() -> None:
    run = responses(single_hinge(), [0.3], model="servo")
    # Stiffer than the original on a light link: a tenth of a second ahead of it at step 10.
    assert run["q_mj"][10, 0] > 2 * run["q_ref"][10, 0]


def test_a_constraint_motor_follows_the_law_on_one_hinge() -> None:
    run = responses(single_hinge(), [0.3], model="constraint")
    assert np.abs(run["q_mj"] - run["q_ref"]).max() < 1e-4 * 0.3
    assert np.abs(run["f_mj"] - run["f_ref"]).max() < 1e-3 * np.abs(run["f_ref"]).max()


def test_constraint_motors_on_a_two_link_chain_are_solved_jointly() -> None:
    # The per-DOF servo of the bullet model is 1.4 % off here; jointly solved rows are exact.
    run = responses(two_link_chain(), [0.3, -0.3], model="constraint")
    assert np.abs(run["f_ref"]).max() < 1.0  # no saturation in this test
    assert np.abs(run["q_mj"] - run["q_ref"]).max() < 0.002 * 0.3


def test_a_saturating_constraint_motor_follows_the_law_within_ten_percent() -> None:
    run = responses(two_link_chain(), [1.5, 1.5], torque=0.2, model="constraint")
    assert np.isclose(np.abs(run["f_ref"]), 0.2).any()  # the reference saturates
    assert np.abs(run["q_mj"] - run["q_ref"]).max() < 0.10 * 1.5


def test_a_constraint_wheel_follows_the_velocity_mode_law() -> None:
    run = responses(wheel(), [1.0], model="constraint")
    assert run["v_mj"][-1, 0] == pytest.approx(5.1, rel=1e-3)
    assert np.abs(run["v_mj"] - run["v_ref"]).max() < 1e-3 * 5.1


def test_a_clutch_motor_follows_the_law_and_never_exceeds_its_torque() -> None:
    free = responses(two_link_chain(), [0.3, -0.3], model="clutch")
    assert np.abs(free["q_mj"] - free["q_ref"]).max() < 0.002 * 0.3
    run = responses(two_link_chain(), [1.5, 1.5], torque=0.2, model="clutch")
    assert np.abs(run["f_mj"]).max() <= 0.2 * (1 + 1e-6)  # a friction row's exact bound
    # A slip stays as an offset from the dial (Bullet's motor forgets it): 6.3 % measured.
    assert np.abs(run["q_mj"] - run["q_ref"]).max() < 0.10 * 1.5
