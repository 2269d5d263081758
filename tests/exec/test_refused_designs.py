"""A complete design the simulator refuses, or one that blows up, is a result, not a crash.

The design language rejects an empty joint range itself, so these tests build the refused
design the way a search can still meet one: a real design graph whose joint MuJoCo will not
accept (an older grammar, a hand-edited design, a value the language's checks miss).
"""

from __future__ import annotations

import dataclasses

import pytest

from rgdsl.diag import DeriveError
from rgdsl.exec import EvalResult, evaluate


def _with_empty_joint_range(graph):
    """A copy of ``graph`` whose first hinge has the range [0, 0] MuJoCo refuses."""
    G = graph.copy()
    for u, v, k, label in G.edges(keys=True, data="label"):
        if label.joint is not None and label.joint.type == "hinge":
            joint = dataclasses.replace(label.joint, limits=(0.0, 0.0))
            G.edges[u, v, k]["label"] = dataclasses.replace(label, joint=joint)
            return G
    raise AssertionError("the design has no hinge")


def test_a_design_mujoco_refuses_is_an_invalid_result_with_the_reason(frozen_lake):
    result = evaluate(_with_empty_joint_range(frozen_lake), profile="tiny", nthread=1)
    assert not result.valid and result.reward is None and result.sim_steps == 0
    assert result.reason.startswith("MuJoCo refuses to build this design's model")
    assert "range[0] should be smaller than range[1]" in result.reason


def test_the_refusal_is_one_sentence_without_python_reprs(frozen_lake):
    reason = evaluate(_with_empty_joint_range(frozen_lake), profile="tiny").reason
    assert "\n" not in reason and "Error(" not in reason and reason.endswith(".")


def test_a_refused_design_round_trips_as_a_result_file(frozen_lake):
    result = evaluate(_with_empty_joint_range(frozen_lake), profile="tiny")
    back = EvalResult.from_json(result.to_json())
    assert not back.valid and back.reason == result.reason


def test_a_complete_graph_that_is_no_tree_is_an_invalid_result(frozen_lake):
    G = frozen_lake.copy()
    first_label = next(iter(G.edges(data="label")))[2]
    G.add_edge(len(G) - 1, 0, label=first_label)  # the last link back to the root: a cycle
    result = evaluate(G, profile="tiny")
    assert not result.valid and "cycle" in result.reason


def test_a_partial_design_is_still_the_callers_error(standard):
    from rgdsl.derive import replay, replay_indices

    with pytest.raises(DeriveError, match="partial"):
        evaluate(replay(standard, replay_indices(standard, [0])), profile="tiny")


def test_a_simulation_that_runs_away_is_an_invalid_result_with_the_reason(frozen_lake):
    """Any root speed above ``max_speed`` is the controller's divergence test (NaN included)."""
    result = evaluate(frozen_lake, profile="tiny", overrides={"max_speed": "1e-9"}, nthread=1)
    assert not result.valid and result.reward is None
    assert "diverg" in result.reason
