"""Random search: uniform over applicable rules, resampling invalid designs (§6.2)."""

from __future__ import annotations

from collections import Counter

import numpy as np

from rgdsl.search import Outcome
from rgdsl.search.random_search import RandomSearch, RandomSearchConfig, random_walk
from rgdsl.search.toy import ToySpace, toy_reward


def test_first_step_is_uniform_over_the_applicable_rules(space: ToySpace) -> None:
    rng = np.random.default_rng(7)
    n = 5000
    counts = Counter(random_walk(space, rng).rules[0] for _ in range(n))
    expected = n / len(space.rule_names)
    chi2 = sum((counts[a] - expected) ** 2 / expected for a in range(len(space.rule_names)))
    # 4 degrees of freedom: P(chi2 > 18.47) = 0.001
    assert set(counts) == set(range(len(space.rule_names)))
    assert chi2 < 18.47


def test_walk_stops_at_the_depth_limit() -> None:
    space = ToySpace(max_depth=3)
    rng = np.random.default_rng(0)
    assert all(random_walk(space, rng).depth <= 3 for _ in range(200))


def test_incomplete_walks_are_never_proposed() -> None:
    search = RandomSearch(ToySpace(max_depth=2), seed=3)
    for _ in range(50):
        proposal = search.propose()
        assert proposal is not None and "S" not in proposal.state.graph
        search.observe(proposal, toy_reward(proposal.state))


def test_an_invalid_result_keeps_the_iteration_open(space: ToySpace) -> None:
    search = RandomSearch(space, seed=0)
    proposal = search.propose()
    search.observe(proposal, Outcome(None, "self-collision"))
    assert search.iterations_done == 0
    search.observe(search.propose(), Outcome(1.0))
    assert search.iterations_done == 1


def test_the_iteration_ends_after_max_tries_invalid_results(space: ToySpace) -> None:
    search = RandomSearch(space, RandomSearchConfig(max_tries=3), seed=0)
    for _ in range(3):
        search.observe(search.propose(), Outcome(None, "invalid"))
    assert search.iterations_done == 1


def test_a_space_without_complete_designs_is_exhausted() -> None:
    search = RandomSearch(ToySpace(max_depth=0), RandomSearchConfig(max_tries=5), seed=0)
    assert search.propose() is None


def test_same_seed_same_proposals(space: ToySpace) -> None:
    def run(seed: int) -> list[tuple[int, ...]]:
        search = RandomSearch(space, seed=seed)
        out = []
        for _ in range(20):
            p = search.propose()
            out.append(p.state.rules)
            search.observe(p, toy_reward(p.state))
        return out

    assert run(5) == run(5)
    assert run(5) != run(6)
