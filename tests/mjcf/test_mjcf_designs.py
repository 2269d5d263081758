"""Real derived designs (standard grammar) through emission, validation and simulation."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
import robots

from rgdsl.mjcf import check_design, compile_model, rigid_groups, to_xml_string
from rgdsl.mjcf.placement import robot_aabb
from rgdsl.terrain import load_terrain


def test_the_frozen_lake_design_compiles_with_one_actuator_per_hinge(frozen_lake_robot) -> None:
    model = compile_model(frozen_lake_robot, load_terrain("frozen_lake"))
    assert model.nu == frozen_lake_robot.dof
    assert model.nbody == 1 + len(set(rigid_groups(frozen_lake_robot)))
    assert model.body_mass.sum() == pytest.approx(frozen_lake_robot.total_mass)


def test_the_frozen_lake_design_starts_at_the_origin_on_the_ground(frozen_lake_robot) -> None:
    model = compile_model(frozen_lake_robot)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    lower, upper = robot_aabb(model, data)
    assert upper[0] == pytest.approx(0.0, abs=1e-9) and lower[2] == pytest.approx(0.0, abs=1e-9)


def test_random_complete_designs_emit_deterministically_and_compile(standard_grammar) -> None:
    from rgdsl.derive import random_derivation, replay
    from rgdsl.derive.design import is_complete
    from rgdsl.robot.build import build_robot

    compiled = 0
    for seed in range(30):
        derivation = random_derivation(standard_grammar, np.random.default_rng(seed))
        G = replay(standard_grammar, derivation)
        if not is_complete(G):
            continue
        robot = build_robot(G)
        assert to_xml_string(robot) == to_xml_string(
            build_robot(replay(standard_grammar, derivation))
        )
        if check_design(robot) is None:
            model = compile_model(robot, load_terrain("flat"), validate=False)
            assert model.nu == robot.dof
            compiled += 1
    assert compiled >= 3


def test_provenance_names_the_rule_that_made_each_link(standard_grammar) -> None:
    from rgdsl.derive import replay, replay_indices
    from rgdsl.mjcf import provenance
    from rgdsl.robot.build import build_robot

    G = replay(standard_grammar, replay_indices(standard_grammar, robots.FROZEN_LAKE))
    robot = build_robot(G)
    origin = provenance(robot, G)
    assert origin["geom0"].type_name == "body_segment"
    mounts = [
        o for name, o in origin.items() if name.startswith("geom") and o.type_name == "limb_mount"
    ]
    assert mounts and all(o.rule == "make_body_with_legs" and o.step for o in mounts)
