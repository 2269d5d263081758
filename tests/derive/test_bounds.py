"""CompletionBound: a lower bound on the steps that finish a partial design, never above them."""

from __future__ import annotations

import numpy as np
import pytest

from rgdsl.derive import CompletionBound, initial_graph, is_complete
from rgdsl.lang import load_grammar
from rgdsl.search import GrammarSpace

SHIPPED = ["standard", "simple", "asymmetric", "wheel", "headtail"]


def _finished_walks(name: str, n: int, seed: int):
    """``n`` uniformly random derivations of ``name`` that end complete, as state lists."""
    space = GrammarSpace(load_grammar(name))
    rng = np.random.default_rng(seed)
    walks = []
    while len(walks) < n:
        state, states = space.initial(), []
        while True:
            states.append(state)
            actions = space.actions(state)
            if not actions:
                break
            state = space.step(state, actions[int(rng.integers(len(actions)))])
        if space.is_complete(state):
            walks.append(states)
    return walks


@pytest.mark.parametrize("name", SHIPPED)
def test_the_bound_never_exceeds_the_steps_a_finished_derivation_still_took(name: str) -> None:
    bound = CompletionBound(load_grammar(name))
    for states in _finished_walks(name, 25, seed=1):
        total = len(states) - 1
        for depth, state in enumerate(states):
            assert bound(state.graph) <= total - depth, (name, state.rules)


@pytest.mark.parametrize("name", SHIPPED)
def test_the_bound_is_zero_exactly_for_complete_designs(name: str) -> None:
    grammar = load_grammar(name)
    bound = CompletionBound(grammar)
    assert bound(initial_graph(grammar)) >= 1
    for states in _finished_walks(name, 5, seed=2):
        assert bound(states[-1].graph) == 0 and is_complete(states[-1].graph)
        assert all(bound(s.graph) >= 1 for s in states[:-1])


def test_finishing_a_limb_link_and_refining_its_joint_are_counted_separately() -> None:
    # limb_link => normal_limb_link finishes the node but leaves its limb_joint to refine:
    # the bound counts both, so a walk is stopped before it needs one step more than it has.
    grammar = load_grammar("standard")
    space = GrammarSpace(grammar)
    state = space.initial()
    for name in ("make_robot", "make_body_with_legs"):
        state = space.step(state, grammar.rule_index(name))
    bound = CompletionBound(grammar)
    # head, body_joint x2 (to head and tail: deletable with them), tail, limb_link, limb,
    # limb_joint: nonterminal nodes head, tail, limb_link, limb (4), plus the limb_joint (1)
    assert bound(state.graph) == 5


def test_one_rule_lowers_the_potential_by_at_most_one_in_the_shipped_grammars() -> None:
    assert CompletionBound(load_grammar("standard")).per_step == 1
