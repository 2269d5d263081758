"""MJCF emission: the model MuJoCo and dm_control load matches the Robot it came from."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest
import robots

from rgdsl.diag import MjcfCompileError
from rgdsl.mjcf import ActuatorConfig, compile_model, rigid_groups, to_spec, to_xml_string
from rgdsl.mjcf.frames import ROOT_QUAT, quat_rotate
from rgdsl.mjcf.inertia import link_inertia
from rgdsl.mjcf.placement import robot_aabb
from rgdsl.terrain import load_terrain


def forward(model: mujoco.MjModel) -> mujoco.MjData:
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return data


def geom_id(model: mujoco.MjModel, link: int) -> int:
    return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"geom{link}")


def test_xml_loads_in_mujoco_and_dm_control(quadruped) -> None:
    from dm_control import mjcf
    from dm_control import mujoco as dm_mujoco

    xml = to_xml_string(quadruped, load_terrain("ridged"))
    assert mujoco.MjModel.from_xml_string(xml).nu == quadruped.dof
    assert mjcf.from_xml_string(xml).find("actuator", "motor4") is not None
    assert dm_mujoco.Physics.from_xml_string(xml).model.nu == quadruped.dof


def test_same_robot_gives_byte_identical_xml(quadruped) -> None:
    terrain = load_terrain("gap")
    assert to_xml_string(quadruped, terrain) == to_xml_string(robots.quadruped(), terrain)


def test_fixed_joints_merge_into_their_parents_body(quadruped) -> None:
    model = compile_model(quadruped)
    groups = rigid_groups(quadruped)
    assert model.nbody == 1 + len(set(groups))
    for link in quadruped.links:
        body = model.geom_bodyid[geom_id(model, link.index)]
        assert (
            mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, body) == f"link{groups[link.index]}"
        )
    assert groups[1] == groups[2] == 0 and groups[6] == groups[7] == 3


def test_counts_match_the_robot(quadruped) -> None:
    model = compile_model(quadruped)
    assert model.ngeom == len(quadruped.links)
    assert model.njnt == 1 + quadruped.dof
    assert model.nu == quadruped.dof
    assert model.nv == 6 + quadruped.dof


def test_actuators_follow_dof_order(quadruped) -> None:
    model = compile_model(quadruped)
    for k, link in enumerate(quadruped.dof_links):
        joint = model.actuator_trnid[k, 0]
        assert mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, joint) == f"hinge{link.index}"
        assert mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_ACTUATOR, k) == f"motor{link.index}"


def test_masses_are_length_times_density(quadruped) -> None:
    model = compile_model(quadruped)
    assert model.body_mass.sum() == pytest.approx(quadruped.total_mass)
    assert quadruped.total_mass == pytest.approx(0.45 + 12 * 0.1)
    groups = rigid_groups(quadruped)
    for group in set(groups):
        body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, f"link{group}")
        expected = sum(link.mass for link in quadruped.links if groups[link.index] == group)
        assert model.body_mass[body] == pytest.approx(expected)


def test_single_link_inertia_is_the_bullet_box_approximation(quadruped) -> None:
    model = compile_model(quadruped)
    lower_leg = quadruped.links[8]
    body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "link8")
    m, r, length = 0.1, 0.025, 0.1
    assert link_inertia(lower_leg) == pytest.approx(
        (
            2 / 3 * m * r * r,
            m * ((length + 2 * r) ** 2 + 4 * r * r) / 12,
            m * ((length + 2 * r) ** 2 + 4 * r * r) / 12,
        )
    )
    assert sorted(model.body_inertia[body]) == pytest.approx(
        sorted(link_inertia(lower_leg)), rel=1e-5
    )


def test_hinge_axes_are_the_links_axes_in_the_child_frame(quadruped) -> None:
    model = compile_model(quadruped)
    for link in quadruped.dof_links:
        joint = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, f"hinge{link.index}")
        assert model.jnt_axis[joint] == pytest.approx(link.joint_axis)
        assert model.jnt_pos[joint] == pytest.approx((-0.5 * link.length, 0.0, 0.0))


def test_hinges_are_unlimited_without_damping_or_armature(quadruped) -> None:
    model = compile_model(quadruped)
    hinges = model.jnt_type == mujoco.mjtJoint.mjJNT_HINGE
    assert not model.jnt_limited[hinges].any()
    assert not model.dof_damping.any() and not model.dof_armature.any()


def test_root_link_points_backwards_so_the_robot_walks_head_first_toward_plus_x(quadruped) -> None:
    model = compile_model(quadruped)
    data = forward(model)
    rot = data.xmat[1].reshape(3, 3)
    assert rot[:, 0] == pytest.approx((-1.0, 0.0, 0.0))  # root local +x along world -x
    assert rot[:, 1] == pytest.approx((0.0, 0.0, 1.0))  # the original's "up" is +z
    assert quat_rotate(ROOT_QUAT, (1.0, 0.0, 0.0)) == pytest.approx((-1.0, 0.0, 0.0))
    # The root segment is the front: the second segment lies behind it (smaller x).
    second = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "link3")
    assert data.xpos[second][0] < data.xpos[1][0]


def test_start_pose_puts_the_front_at_x0_and_the_lowest_point_on_the_ground(quadruped) -> None:
    model = compile_model(quadruped, load_terrain("flat"))
    lower, upper = robot_aabb(model, forward(model))
    assert upper[0] == pytest.approx(0.0, abs=1e-9)
    assert lower[2] == pytest.approx(0.0, abs=1e-9)


def test_tight_placement_touches_the_ground_exactly(quadruped) -> None:
    loose = compile_model(quadruped, placement="bullet")
    tight = compile_model(quadruped, placement="tight")
    lower, upper = robot_aabb(tight, forward(tight), tight=True)
    assert lower[2] == pytest.approx(0.0, abs=1e-9) and upper[0] == pytest.approx(0.0, abs=1e-9)
    # The loose box is never inside the capsules, so the original starts the robot a bit higher.
    assert 0.0 <= forward(loose).qpos[2] - forward(tight).qpos[2] < 0.02


def test_mirrored_leg_is_the_mirror_image_of_its_twin(quadruped) -> None:
    model = compile_model(quadruped)
    data = forward(model)
    body_y = data.xpos[1][1]
    for left, right in [(1, 2), (4, 5), (8, 9), (6, 7), (10, 11), (12, 13)]:
        assert quadruped.links[right].mirrored and not quadruped.links[left].mirrored
        a, b = data.geom_xpos[geom_id(model, left)], data.geom_xpos[geom_id(model, right)]
        assert b == pytest.approx((a[0], 2 * body_y - a[1], a[2]), abs=1e-12)
        assert abs(a[1] - body_y) > 0.04  # really off the sagittal plane


def test_position_servos_get_the_bullet_ratio_and_the_torque_limit(quadruped) -> None:
    model = compile_model(quadruped, config=ActuatorConfig(model="servo"))
    kv = ActuatorConfig().kv
    expected_kp = kv * 0.01 / (0.5 * model.opt.timestep)
    assert model.actuator_gainprm[:, 0] == pytest.approx(expected_kp, rel=1e-5)
    assert model.actuator_biasprm[:, 1] == pytest.approx(-expected_kp, rel=1e-5)
    assert model.actuator_biasprm[:, 2] == pytest.approx(-kv)
    assert model.actuator_forcerange == pytest.approx(np.tile((-1.0, 1.0), (model.nu, 1)))
    assert not model.actuator_ctrllimited.any()


def test_servo_gains_are_configurable(quadruped) -> None:
    config = ActuatorConfig(model="servo", kp=3.0, kv=0.5, torque=2.0)
    model = compile_model(quadruped, config=config)
    assert model.actuator_gainprm[:, 0] == pytest.approx(3.0)
    assert model.actuator_biasprm[:, 2] == pytest.approx(-0.5)
    assert model.actuator_forcerange[:, 1] == pytest.approx(2.0)


def test_bullet_motors_scale_with_each_dofs_effective_inertia(quadruped) -> None:
    model = compile_model(quadruped)  # the default model is the original's motor law
    dt = model.opt.timestep
    inertia = 1.0 / model.dof_invweight0[model.jnt_dofadr[model.actuator_trnid[:, 0]]]
    assert len(set(np.round(inertia, 9))) > 1  # the links really differ
    assert model.actuator_biasprm[:, 2] == pytest.approx(-inertia / dt, rel=1e-9)
    assert model.actuator_gainprm[:, 0] == pytest.approx(4.8 * inertia / dt, rel=1e-9)
    assert model.actuator_biasprm[:, 1] == pytest.approx(-4.8 * inertia / dt, rel=1e-9)
    assert model.actuator_forcerange == pytest.approx(np.tile((-1.0, 1.0), (model.nu, 1)))


def test_a_motor_gain_the_law_cannot_represent_is_a_clear_error() -> None:
    from dataclasses import replace

    from rgdsl.diag import MjcfCompileError

    body = robots.link(0, -1, kind="body", density=3.0)
    leg = replace(robots.link(1, 0, kind="upper"), joint_kd=1.0)
    with pytest.raises(MjcfCompileError, match=r"kd=1\.0.*model='servo'"):
        compile_model(robots.Robot((body, leg)))


def wheel_robot() -> robots.Robot:
    wheel = robots.link(
        1, 0, kind="wheel", control="velocity", shape="cylinder", length=0.05, radius=0.1
    )
    return robots.Robot((robots.link(0, -1, kind="body", density=3.0), wheel))


def test_velocity_joints_get_a_velocity_servo_scaled_by_five() -> None:
    model = compile_model(wheel_robot(), config=ActuatorConfig(model="servo"))
    assert model.actuator_gainprm[0, 0] == pytest.approx(5 * ActuatorConfig().kv)
    assert model.actuator_biasprm[0, :3] == pytest.approx((0.0, 0.0, -ActuatorConfig().kv))
    assert model.geom_type[geom_id(model, 1)] == mujoco.mjtGeom.mjGEOM_CYLINDER


def test_bullet_velocity_joints_settle_at_the_originals_wheel_speed() -> None:
    model = compile_model(wheel_robot())
    # (kp/kd + 1) * 5: the target position q + 5u·dt adds kp's share to kd's 5u.
    gain, kv = model.actuator_gainprm[0, 0], -model.actuator_biasprm[0, 2]
    assert gain / kv == pytest.approx(5.1)
    assert model.actuator_biasprm[0, 1] == 0.0


def contact_friction(terrain_name: str, robot) -> float:
    model = compile_model(robot, load_terrain(terrain_name))
    data = mujoco.MjData(model)
    for _ in range(100):
        mujoco.mj_step(model, data)
        if data.ncon:
            return float(data.contact[0].friction[0])
    raise AssertionError("the robot never touched the ground")


@pytest.mark.parametrize(("terrain", "mu"), [("flat", 0.45), ("frozen_lake", 0.045)])
def test_robot_terrain_friction_is_the_originals_product(
    quadruped, terrain: str, mu: float
) -> None:
    assert contact_friction(terrain, quadruped) == pytest.approx(mu)


def test_links_of_different_friction_get_explicit_pairs_with_each_product(quadruped) -> None:
    from dataclasses import replace

    links = list(quadruped.links)
    links[8] = replace(links[8], friction=0.5)
    robot = robots.Robot(tuple(links))
    model = compile_model(robot, load_terrain("flat"))
    assert model.npair == len(robot.links)
    pair = next(
        p
        for p in range(model.npair)
        if geom_id(model, 8) in (model.pair_geom1[p], model.pair_geom2[p])
    )
    assert model.pair_friction[pair, 0] == pytest.approx(0.25)


def test_a_partial_design_is_refused_with_the_link_named() -> None:
    from dataclasses import replace

    quad = robots.quadruped()
    broken = robots.Robot(
        (*quad.links[:4], replace(quad.links[4], joint_type="none"), *quad.links[5:])
    )
    with pytest.raises(MjcfCompileError, match=r"link 4 .*'none'"):
        to_spec(broken)


def test_single_segment_has_no_actuators() -> None:
    model = compile_model(robots.single_segment())
    assert model.nu == 0 and model.njnt == 1


def test_timestep_and_gravity_are_the_originals(quadruped) -> None:
    model = compile_model(quadruped)
    assert model.opt.timestep == pytest.approx(1 / 240)
    assert model.opt.gravity == pytest.approx((0.0, 0.0, -9.81))
    assert math.isclose(model.geom_solref[0, 1], 1.0)  # critically damped contacts: no bounce


def test_a_hinge_with_limits_gets_a_limited_range(quadruped) -> None:
    from dataclasses import replace

    links = list(quadruped.links)
    links[8] = replace(links[8], joint_limits=(-0.5, 0.25))
    model = compile_model(robots.Robot(tuple(links)))
    joint = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "hinge8")
    assert model.jnt_limited[joint] and model.jnt_range[joint] == pytest.approx((-0.5, 0.25))
    assert model.jnt_limited.sum() == 1


def test_an_unknown_placement_is_refused(quadruped) -> None:
    with pytest.raises(MjcfCompileError, match="'bullet' or 'tight'"):
        to_spec(quadruped, placement="snug")  # type: ignore[arg-type]
