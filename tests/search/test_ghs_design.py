"""GHS's design phase computes exactly what the plain pipeline does, only faster (issue 14):
GNN inputs straight from the design graph, and next states shared between states whose
graphs are equal."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from rgdsl.lang import load_grammar
from rgdsl.robot.build import build_robot, unfold
from rgdsl.search import GrammarSpace, Outcome
from rgdsl.search.ghs import GHSConfig, GHSSearch
from rgdsl.search.ghs import ghs as ghs_module
from rgdsl.search.ghs.features import DesignFeatures, robot_features

GRAMMARS = ("standard", "simple", "legged", "headtail", "wheel", "asymmetric")


def _random_states(space: GrammarSpace, walks: int, seed: int) -> list:
    """Every state of ``walks`` random derivations (partial designs included)."""
    rng = np.random.default_rng(seed)
    states = []
    for _ in range(walks):
        state = space.initial()
        states.append(state)
        while actions := space.actions(state):
            state = space.step(state, actions[int(rng.integers(len(actions)))])
            states.append(state)
    return states


def _same_bits(a: tuple[np.ndarray, np.ndarray], b: tuple[np.ndarray, np.ndarray]) -> bool:
    return all(x.shape == y.shape and x.tobytes() == y.tobytes() for x, y in zip(a, b, strict=True))


@pytest.mark.parametrize("grammar", GRAMMARS)
def test_design_features_are_the_built_robots_features_bit_for_bit(grammar: str) -> None:
    space = GrammarSpace(load_grammar(grammar))
    labels = space.grammar.pattern_labels
    states = _random_states(space, walks=6, seed=1)
    for state in states + states:  # the second pass reads every row from the path table
        expected = robot_features(build_robot(state.graph), labels)
        assert _same_bits(space.features(state), expected)


def test_forgetting_the_paths_changes_no_bit() -> None:
    space = GrammarSpace(load_grammar("standard"))
    labels = space.grammar.pattern_labels
    forgetful = DesignFeatures(labels, limit=5)  # forgets its rows every few designs
    states = _random_states(space, walks=4, seed=2)
    for state in states:
        assert _same_bits(forgetful(state.graph), robot_features(build_robot(state.graph), labels))
    assert len(forgetful._paths) <= 5 + max(len(unfold(s.graph)) for s in states)


class _PlainSpace(GrammarSpace):
    """The pipeline without the design phase's shortcuts: GNN inputs from the built robot."""

    def features(self, state: Any) -> tuple[np.ndarray, np.ndarray]:
        return robot_features(build_robot(state.graph), self.grammar.pattern_labels)


def _run(space: GrammarSpace, iterations: int, **config: object) -> list[tuple]:
    cfg = GHSConfig(
        num_iterations=iterations,
        num_samples=4,
        opt_iter=2,
        max_nodes=16,
        eps_start=0.3,
        eps_sample_start=0.0,
        eps_sample_end=0.0,
        **config,
    )
    search = GHSSearch(space, cfg, seed=3)
    out = []
    for _ in range(iterations):
        p = search.propose()
        out.append((p.state.rules, p.state.key, p.info["predicted"]))
        x, _ = space.features(p.state)
        search.observe(p, Outcome(4.0 + float(x[:, 2].sum()) / 8.0 - 0.02 * len(x)))
    return out


def test_the_design_phase_proposes_exactly_what_the_uncached_pipeline_does(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Same rules, same designs, the same predicted values to the bit, against a search that
    caches no next state and builds the robot for every GNN input; and the shared next
    states were actually used."""
    reused = []
    same_graph = ghs_module._same_graph

    def counting(a: object, b: object) -> bool:
        equal = same_graph(a, b)
        reused.append(equal)
        return equal

    monkeypatch.setattr(ghs_module, "_same_graph", counting)
    grammar = load_grammar("standard")
    fast = _run(GrammarSpace(grammar, max_depth=10), 6)
    assert any(reused)
    plain = _run(_PlainSpace(grammar, max_depth=10), 6, transition_cache=0)
    assert fast == plain
