"""One robot loader (``rgdsl.robot.load``): a Robot, a design graph, a loaded design file and a
design file's path all give the same robot; a partial design is an error, never a robot."""

from __future__ import annotations

from pathlib import Path

import pytest

from rgdsl.derive import initial_graph, replay, replay_indices
from rgdsl.derive.designfile import load_design, save_design
from rgdsl.diag import DeriveError, DesignFileError
from rgdsl.lang import load_grammar
from rgdsl.robot import build_robot
from rgdsl.robot.load import load_robot, robot_and_graph

FROZEN_LAKE = [0, 1, 1, 1, 6, 7, 10, 11, 13, 2, 4, 3, 4, 16, 8, 14, 4, 8, 3, 15, 15, 5, 3, 9, 8]


@pytest.fixture(scope="module")
def design_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    grammar = load_grammar("standard")
    path = tmp_path_factory.mktemp("designs") / "frozen_lake.json"
    save_design(path, grammar, replay_indices(grammar, FROZEN_LAKE))
    return path


def test_every_way_of_naming_a_design_gives_the_same_robot(design_file: Path) -> None:
    loaded = load_design(design_file)
    expected = build_robot(loaded.graph)
    for source in (design_file, str(design_file), loaded, loaded.graph):
        assert load_robot(source) == expected, type(source).__name__


def test_a_robot_is_its_own_robot_and_has_no_graph(design_file: Path) -> None:
    robot = load_robot(design_file)
    assert robot_and_graph(robot) == (robot, None)


def test_the_graph_comes_with_the_robot_for_messages_that_name_rules(design_file: Path) -> None:
    robot, graph = robot_and_graph(design_file)
    assert {link.node for link in robot.links} == set(graph.nodes)


def test_a_partial_design_graph_is_an_error_naming_what_is_left() -> None:
    grammar = load_grammar("standard")
    partial = replay(grammar, replay_indices(grammar, FROZEN_LAKE[:3]))
    with pytest.raises(DeriveError, match=r"partial \(\d+ nonterminal node"):
        load_robot(partial)
    with pytest.raises(DeriveError, match="partial"):
        load_robot(initial_graph(grammar))


def test_a_partial_design_file_is_an_error_naming_the_file(tmp_path: Path) -> None:
    grammar = load_grammar("standard")
    path = tmp_path / "partial.json"
    save_design(path, grammar, replay_indices(grammar, FROZEN_LAKE[:3]))
    with pytest.raises(DesignFileError, match=r"partial\.json"):
        load_robot(path)
