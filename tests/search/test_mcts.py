"""MCTS: UCT-RAVE on the max reward, transpositions by exact hash, blocking (§6.3)."""

from __future__ import annotations

import math

import pytest

from rgdsl.search import Outcome
from rgdsl.search.mcts import MCTSConfig, MCTSSearch, TreeNode
from rgdsl.search.toy import TOY_OPTIMUM, ToySpace, toy_reward


def _iterate(search: MCTSSearch, evaluate=toy_reward, n: int = 1) -> list:
    proposals = []
    for _ in range(n):
        p = search.propose()
        proposals.append(p)
        search.observe(p, evaluate(p.state))
    return proposals


def test_first_expansions_take_untried_actions_in_lowest_index_order(space: ToySpace) -> None:
    search = MCTSSearch(space, seed=0)
    firsts = [p.state.rules[0] for p in _iterate(search, n=6)]
    # iteration 1 expands the root, whose first playout action is the lowest index (0);
    # the next selections try the root's untried actions 1, 2, 3, 4 in order
    assert firsts[:5] == [0, 1, 2, 3, 4]
    root = search.nodes[space.initial().key]
    assert sorted(root.action_visits) == [0, 1, 2, 3, 4]


def test_uct_score_blends_q_max_and_amaf_max_with_rave_beta(space: ToySpace) -> None:
    search = MCTSSearch(space, seed=0)
    node = TreeNode(visit_count=4)
    node.action_visits[1], node.action_maxes[1] = 2, 0.5
    node.amaf_visits[1], node.amaf_maxes[1] = 3, 0.9
    # worked by hand, k = 10, N_s = 4, N_sa = 2, Q_max = 0.5, AMAF_max = 0.9:
    #   beta = sqrt(10 / (3*4 + 10)) = sqrt(0.4545454545) = 0.6741998625
    #   blend = 0.3258001375 * 0.5 + 0.6741998625 * 0.9 = 0.1629000688 + 0.6067798763
    #         = 0.7696799450
    #   exploration = sqrt(2 * ln 4 / 2) = sqrt(1.3862943611) = 1.1774100225
    #   score = 0.7696799450 + 1.1774100225 = 1.9470899675
    assert search.uct_score(node, 1) == pytest.approx(1.9470899675, abs=1e-9)
    assert search.uct_score(node, 2) == math.inf


def test_uct_score_with_k_1_after_one_visit_is_the_plain_average_of_q_and_amaf() -> None:
    search = MCTSSearch(ToySpace(), MCTSConfig(amaf_threshold=1.0), seed=0)
    node = TreeNode(visit_count=1)
    node.action_visits[3], node.action_maxes[3] = 1, 0.2
    node.amaf_visits[3], node.amaf_maxes[3] = 1, 0.6
    # beta = sqrt(1 / (3*1 + 1)) = 1/2; exploration = sqrt(2 * ln 1 / 1) = 0
    # score = 0.5 * 0.2 + 0.5 * 0.6 + 0 = 0.4
    assert search.uct_score(node, 3) == pytest.approx(0.4, abs=1e-12)


def test_virtual_losses_count_as_visits_that_scored_nothing(space: ToySpace) -> None:
    search = MCTSSearch(space, seed=0)
    node = TreeNode(visit_count=4)
    node.action_visits[1], node.action_maxes[1] = 2, 0.5
    node.amaf_visits[1], node.amaf_maxes[1] = 3, 0.9
    # one playout through action 1 is out: N_s = 5, N_sa + virtual = 3
    #   beta = sqrt(10 / 25) = 0.6324555320
    #   blend = 0.3675444680 * 0.5 + 0.6324555320 * 0.9 = 0.1837722340 + 0.5692099788
    #         = 0.7529822128
    #   exploration = sqrt(2 * ln 5 / 3) = sqrt(1.0729586082) = 1.0358371531
    #   score = 1.7888193659
    assert search.uct_score(node, 1, {1: 1}) == pytest.approx(1.7888193659, abs=1e-9)
    assert search.uct_score(node, 2, {2: 1}) == -math.inf  # being tried already


def test_q_is_the_maximum_not_the_mean(space: ToySpace) -> None:
    search = MCTSSearch(space, seed=0)
    rewards = iter([0.2, 3.0, 1.0])
    _iterate(search, lambda s: Outcome(next(rewards)), n=3)
    root = search.nodes[space.initial().key]
    assert root.result_max == 3.0
    assert max(root.action_maxes.values()) == 3.0
    assert root.result_sum == pytest.approx(4.2)


def test_amaf_counts_each_later_action_once(space: ToySpace) -> None:
    search = MCTSSearch(space, seed=0)
    search.nodes["S"] = TreeNode()
    search._backpropagate(["S", "aS", "aaS", "aac"], [0, 0, 3], 2.0)
    root = search.nodes["S"]
    assert root.visit_count == 1
    assert root.action_visits == {0: 1}
    assert root.amaf_visits == {0: 1, 3: 1}


def test_transpositions_share_one_node_keyed_by_the_exact_hash(space: ToySpace) -> None:
    a = space.step(space.step(space.initial(), 0), 1)  # a S -> a S a
    b = space.step(space.step(space.initial(), 1), 0)  # S a -> a S a
    assert a.rules != b.rules and a.key == b.key
    search = MCTSSearch(space, MCTSConfig(max_tries=20), seed=1)
    through = {"S aS aSa": 0, "S Sa aSa": 0}
    for _ in range(400):
        p = search.propose()
        o = toy_reward(p.state)
        path = " ".join(p.info["_keys"][:3])
        if o.valid and "aSa" in search.nodes and path in through:
            through[path] += 1
        search.observe(p, o)
    assert all(through.values()), through
    assert search.nodes["aSa"].visit_count == sum(through.values())


def test_node_is_blocked_after_max_tries_failed_playouts(space: ToySpace) -> None:
    search = MCTSSearch(space, MCTSConfig(max_tries=4), seed=0)
    invalid = Outcome(None, "always invalid")
    for _ in range(3):
        p = search.propose()
        search.observe(p, invalid)
    assert not any(n.blocked for n in search.nodes.values())  # three failures: not yet
    p = search.propose()
    search.observe(p, invalid)
    # the first iteration's leaf is the root: its fourth failed playout blocks it
    assert [k for k, n in search.nodes.items() if n.blocked] == ["S"]
    assert search.iterations_done == 0


def test_blocked_nodes_are_not_selected_again(space: ToySpace) -> None:
    search = MCTSSearch(space, MCTSConfig(max_tries=3), seed=0)
    # every design whose string starts with b is invalid: the root's playouts all begin with
    # rule 0 (a S) and succeed, so the root is not blocked, but the leaf "bS" (rule 2), once
    # expanded, fails all its playouts and is blocked
    evaluate = lambda s: Outcome(None, "x") if s.graph.startswith("b") else toy_reward(s)  # noqa: E731
    for _ in range(40):
        p = search.propose()
        search.observe(p, evaluate(p.state))
    blocked = {k for k, n in search.nodes.items() if n.blocked}
    assert "bS" in blocked and "S" not in blocked
    for _ in range(30):
        p = search.propose()
        assert p is not None
        assert not blocked & set(p.info["_keys"]), p.info["_keys"]
        search.observe(p, evaluate(p.state))


def test_a_root_that_can_never_succeed_exhausts_the_search() -> None:
    search = MCTSSearch(ToySpace(max_depth=1), MCTSConfig(max_tries=2), seed=0)
    for _ in range(200):
        p = search.propose()
        if p is None:
            break
        search.observe(p, Outcome(None, "invalid"))
    assert search.propose() is None


def test_finds_the_toy_optimum(space: ToySpace) -> None:
    search = MCTSSearch(space, MCTSConfig(max_tries=20), seed=0)
    best = max(
        (o.reward for p in _iterate(search, n=1) for o in [toy_reward(p.state)] if o.valid),
        default=-math.inf,
    )
    for _ in range(1500):
        p = search.propose()
        o = toy_reward(p.state)
        search.observe(p, o)
        if o.valid:
            best = max(best, o.reward)
    assert best == TOY_OPTIMUM


def test_checkpoint_restores_an_identical_search(space: ToySpace) -> None:
    a = MCTSSearch(space, MCTSConfig(max_tries=5), seed=4)
    _iterate(a, n=30)
    b = MCTSSearch(space, MCTSConfig(max_tries=5), seed=99)
    b.restore(a.checkpoint())
    assert [p.state.rules for p in _iterate(a, n=20)] == [p.state.rules for p in _iterate(b, n=20)]
