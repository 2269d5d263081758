"""The robot builder: root, BFS order, mirroring, partial designs, mass normalisation."""

from __future__ import annotations

import math
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "derive"))

import derive_fixtures as fx
from derive_fixtures import FROZEN_LAKE, nt, nt_edge, standard_grammar

from rgdsl.derive import replay, replay_indices
from rgdsl.derive.attrs import JointAttrs, LinkAttrs
from rgdsl.derive.design import from_records
from rgdsl.derive.rule import NodeLabel
from rgdsl.diag import DeriveError
from rgdsl.robot import build_robot, find_root

G0 = standard_grammar()


def design(seq):
    return replay(G0, replay_indices(G0, seq))


@pytest.fixture
def frozen():
    return build_robot(design(FROZEN_LAKE))


def test_root_is_the_physical_front_segment(frozen) -> None:
    # after end_head the front body segment is node 3 (original-semantics §1.11)
    G = design(FROZEN_LAKE[:6])
    assert find_root(G) == 3
    assert frozen.links[0].parent == -1 and frozen.links[0].joint_type == "free"


def test_base_flag_forces_the_root() -> None:
    nodes = [
        (NodeLabel("link", LinkAttrs()), "a", {}),
        (NodeLabel("link", LinkAttrs(base=True)), "b", {}),
    ]
    G = from_records(nodes, [(0, 1, nt_edge(None))])
    assert find_root(G) == 1


def test_frozen_lake_robot_has_the_expected_tree(frozen) -> None:
    # 4 body segments, 2 legged ones: one 2-link leg pair and one 1-link leg pair... unfolded
    assert len(frozen.links) == 14
    assert sum(link.radius == 0.045 for link in frozen.links) == 4
    assert frozen.dof == 10
    parents = [link.parent for link in frozen.links]
    assert parents == sorted(parents)  # BFS: parents appear before children


def test_mirrored_pair_unfolds_into_two_mirror_image_links(frozen) -> None:
    pairs = [
        link for link in frozen.links if link.joint_type == "fixed" and link.joint_offset == 0.5
    ]
    left, right = pairs[:2]
    assert left.node == right.node and (left.mirrored, right.mirrored) == (False, True)
    w, x, y, z = left.joint_rotation
    assert right.joint_rotation == (w, -x, -y, z)
    assert right.joint_axis[2] == -left.joint_axis[2]


def test_mirroring_propagates_to_the_whole_subtree(frozen) -> None:
    mirrored = {link.index for link in frozen.links if link.mirrored}
    for link in frozen.links:
        if link.parent in mirrored:
            assert link.mirrored


def test_body_mass_is_normalised_to_045_kg(frozen) -> None:
    body = [link for link in frozen.links if link.radius == 0.045]
    assert math.isclose(sum(link.mass for link in body), 0.45)
    legs = [link for link in frozen.links if link.radius == 0.025]
    assert all(link.density == 1.0 for link in legs)


def test_normalisation_can_be_turned_off() -> None:
    robot = build_robot(design(FROZEN_LAKE), normalize_mass=False)
    assert all(link.density == 3.0 for link in robot.links if link.radius == 0.045)


def test_partial_design_builds_with_none_shapes_and_joints() -> None:
    robot = build_robot(design([0, 1, 2]))
    shapes = [link.shape for link in robot.links]
    assert "none" in shapes and robot.links[0].symbol == "head"
    nonterminal = [link for link in robot.links if link.shape == "none"]
    assert all(link.length == 0.0 and link.radius == 0.0 for link in nonterminal)
    assert all(link.label == link.symbol for link in nonterminal)
    assert "none" in {link.joint_type for link in robot.links}


def test_start_graph_builds_a_single_link() -> None:
    from rgdsl.derive import initial_graph

    robot = build_robot(initial_graph(G0))
    assert len(robot.links) == 1 and robot.links[0].label == "robot"


def test_empty_graph_is_an_error() -> None:
    import networkx as nx

    with pytest.raises(DeriveError, match="no nodes"):
        build_robot(nx.MultiDiGraph())


def test_cycle_is_an_error_not_a_hang() -> None:
    G = from_records(
        [(nt("x"), "x", {}), (nt("x"), "x", {})], [(0, 1, nt_edge(None)), (1, 0, nt_edge(None))]
    )
    with pytest.raises(DeriveError, match="cycle"):
        build_robot(G)


def test_builder_normalisation_agrees_with_mass_module() -> None:
    from rgdsl.robot import normalize_mass

    G = design(FROZEN_LAKE)
    raw = build_robot(G, normalize_mass=False)
    assert build_robot(G).links == normalize_mass(raw.links)


def test_design_without_body_links_keeps_densities() -> None:
    # two limb-radius links (0.025 m, not the body's 0.045 m) and no body segment at all
    arm = LinkAttrs(length=0.1, radius=0.025, density=2.0)
    hand = LinkAttrs(length=0.15, radius=0.025, density=5.0)
    G = from_records(
        [(fx.link(arm), "arm", {}), (fx.link(hand), "hand", {})],
        [(0, 1, fx.joint(JointAttrs(type="hinge")))],
    )
    robot = build_robot(G)
    assert [lk.density for lk in robot.links] == [2.0, 5.0]
    assert [lk.mass for lk in robot.links] == pytest.approx([0.2, 0.75])  # length x density


def test_a_single_body_segment_keeps_its_own_mass() -> None:
    G = design([0, 1, 2])  # partial: one terminal body segment, the rest nonterminal
    body = [lk for lk in build_robot(G).links if lk.radius == 0.045]
    # normalised density = 0.15 m x 3 kg/m / 0.15 m = 3 kg/m, so the mass stays 0.45 kg
    assert len(body) == 1 and body[0].density == pytest.approx(3.0)
    assert body[0].mass == pytest.approx(0.45)
