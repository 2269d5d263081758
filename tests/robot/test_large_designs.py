"""Large designs: built in linear time, exported without a collision pass, refused past the cap."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "derive"))

from derive_fixtures import large_design

from rgdsl.diag import MjcfCompileError
from rgdsl.mjcf.compile import check_self_collision
from rgdsl.mjcf.emit import MAX_MJCF_LINKS, emit, to_xml_string
from rgdsl.robot import build_robot


def test_a_robot_past_the_mjcf_cap_is_refused_before_any_mujoco_work() -> None:
    segments = MAX_MJCF_LINKS // 5 + 1
    robot = build_robot(large_design(segments, fanout=3))
    assert len(robot.links) > MAX_MJCF_LINKS
    with pytest.raises(MjcfCompileError, match=f"more than the {MAX_MJCF_LINKS}"):
        to_xml_string(robot)


def test_placement_computes_no_contacts_but_the_collision_check_still_does() -> None:
    robot = build_robot(large_design(4, fanout=3))  # every segment at one place: overlaps
    _, _, data = emit(robot)
    assert data.ncon == 0
    assert check_self_collision(robot)
