"""GNN input features per link, as the original's Preprocessor (original-semantics §6.7)."""

from __future__ import annotations

import numpy as np
import pytest

from rgdsl.search.ghs.features import FEATURE_BASE_WIDTH, quat_rotate, robot_features


@pytest.fixture(scope="module")
def space():
    from rgdsl.lang import load_grammar
    from rgdsl.search import GrammarSpace

    return GrammarSpace(load_grammar("standard"))


def _derive(space, n: int, seed: int = 0):
    rng = np.random.default_rng(seed)
    state = space.initial()
    for _ in range(n):
        actions = space.actions(state)
        if not actions:
            break
        state = space.step(state, actions[int(rng.integers(len(actions)))])
    return state


def test_standard_grammar_features_are_41_wide(space) -> None:
    assert space.feature_width == 41
    x, adj = space.features(_derive(space, 12))
    assert x.shape[1] == 41 and adj.shape == (x.shape[0], x.shape[0])


def test_initial_graph_is_one_free_nonterminal_link_labelled_robot(space) -> None:
    x, adj = space.features(space.initial())
    assert x.shape == (1, 41)
    assert list(x[0, 0:4]) == [0, 1, 0, 0]  # joint type: free
    assert list(x[0, 12:15]) == [1, 0, 0]  # shape: none
    labels = ("", "body", "head", "limb", "limb_link", "robot", "tail")
    assert list(x[0, 34:]) == [1.0 if lab == "robot" else 0.0 for lab in labels]
    assert adj.sum() == 0


def test_complete_design_links_are_terminal_and_labelled_empty(space) -> None:
    state = _derive(space, 40, seed=2)
    assert space.is_complete(state)
    x, adj = space.features(state)
    assert np.all(x[:, 34] == 1.0) and np.all(x[:, 35:].sum(axis=1) == 0)
    assert np.all(x[:, 12] == 0)  # no shape 'none' left
    assert np.allclose(adj, adj.T) and np.all(np.diag(adj) == 0)
    assert adj.sum() == 2 * (x.shape[0] - 1)  # a tree


def test_one_hot_groups_have_exactly_one_bit(space) -> None:
    x, _ = space.features(_derive(space, 9, seed=5))
    for lo, hi in [(0, 4), (12, 15), (22, 24), (34, 41)]:
        assert np.all(x[:, lo:hi].sum(axis=1) == 1.0)


def test_world_pose_chains_parent_offsets_and_conjugate_joint_rotations() -> None:
    from rgdsl.robot.model import Link, Robot

    def link(index, parent, *, rot=(1.0, 0.0, 0.0, 0.0), offset=1.0, length=2.0):
        return Link(
            index=index,
            parent=parent,
            node=index,
            edge=None,
            symbol="l",
            shape="capsule",
            length=length,
            radius=0.05,
            density=1.0,
            friction=0.9,
            color=(0, 0, 0),
            joint_type="free" if parent < 0 else "hinge",
            joint_offset=offset,
            joint_rotation=rot,
            joint_axis=(0.0, 0.0, 1.0),
            joint_kp=0.01,
            joint_kd=0.5,
            joint_torque=1.0,
            joint_control="position",
            joint_limits=None,
            joint_color=(0, 0, 0),
            mirrored=False,
        )

    half = np.sqrt(0.5)
    robot = Robot((link(0, -1), link(1, 0, rot=(half, 0.0, half, 0.0)), link(2, 1, offset=0.5)))
    x, _ = robot_features(robot, ("",))
    assert x.shape == (3, FEATURE_BASE_WIDTH + 1)
    np.testing.assert_allclose(x[1, 24:27], [2.0, 0.0, 0.0])  # parent length × offset
    conj = np.array([half, 0.0, -half, 0.0])
    np.testing.assert_allclose(x[1, 27:31], conj)
    expected = np.array([2.0, 0, 0]) + quat_rotate(conj, np.array([1.0, 0, 0]))
    np.testing.assert_allclose(x[2, 24:27], expected, atol=1e-12)
    np.testing.assert_allclose(x[1, 31:34], quat_rotate(conj, np.array([0.0, 0, 1])))


def test_a_step_applies_the_first_applicable_match_whether_or_not_actions_listed_it(
    space,
) -> None:
    """``actions`` remembers each rule's first match for the step that follows; a space that
    never lists a state (so matches afresh) must derive exactly the same design (same node
    order, so the same features)."""
    from rgdsl.lang import load_grammar
    from rgdsl.search import GrammarSpace

    never_listed = GrammarSpace(load_grammar("standard"))
    rng = np.random.default_rng(7)
    state = space.initial()
    for _ in range(25):
        actions = space.actions(state)
        if not actions:
            break
        for a in actions:
            listed = space.step(state, a)
            fresh = never_listed.step(state, a)
            assert listed.key == fresh.key
            assert np.array_equal(space.features(listed)[0], space.features(fresh)[0])
        state = space.step(state, actions[int(rng.integers(len(actions)))])
