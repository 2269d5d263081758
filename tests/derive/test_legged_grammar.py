"""The main job's grammar, `legged`: every design it makes is what its header says it is."""

from __future__ import annotations

import numpy as np
import pytest

from rgdsl.derive import derive
from rgdsl.derive.count_dp import count_designs_dp
from rgdsl.derive.derivation import random_derivation
from rgdsl.derive.design import is_complete
from rgdsl.lang import load_grammar
from rgdsl.robot import build_robot

BODY_RADIUS = 0.045


def _random_robots(count: int):
    grammar = load_grammar("legged")
    rng = np.random.default_rng(0)
    robots = []
    while len(robots) < count:
        derivation = random_derivation(grammar, rng)
        G = derive(grammar, derivation.steps)
        if is_complete(G):
            robots.append(build_robot(G))
    return robots


@pytest.fixture(scope="module")
def robots():
    return _random_robots(40)


def test_every_design_has_two_or_three_body_segments(robots) -> None:
    sizes = {sum(link.radius == BODY_RADIUS for link in robot.links) for robot in robots}
    assert sizes == {2, 3}


def test_every_body_segment_carries_a_mirrored_pair_of_two_link_legs(robots) -> None:
    for robot in robots:
        for segment in (link for link in robot.links if link.radius == BODY_RADIUS):
            mounts = [c for c in robot.children(segment.index) if c.radius != BODY_RADIUS]
            assert sorted(m.mirrored for m in mounts) == [False, True]
            for mount in mounts:
                assert mount.joint_type == "fixed"
                (upper,) = robot.children(mount.index)
                (lower,) = robot.children(upper.index)
                assert upper.is_hinge and lower.is_hinge
                assert robot.children(lower.index) == ()


def test_every_hip_swings_its_leg_about_the_vertical_axis(robots) -> None:
    # the hip is the first hinge below each mount; local y is up (robot/model.py)
    for robot in robots:
        mounts = [link for link in robot.links if link.radius != BODY_RADIUS]
        for mount in (m for m in mounts if robot.links[m.parent].radius == BODY_RADIUS):
            (hip,) = robot.children(mount.index)
            assert tuple(hip.joint_axis) == pytest.approx((0.0, 1.0, 0.0))


def test_the_design_space_is_knee_link_and_body_joint_choices() -> None:
    # per segment 4 knees x 2 x 2 link lengths = 16; 4 body joints between segments
    counts = count_designs_dp(load_grammar("legged"), 30, verify_steps=0)
    assert sum(counts.by_steps.values()) == 4 * 16**2 + 4**2 * 16**3
