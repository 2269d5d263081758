"""Every worker busy: proposals made before any outcome is back spread out (virtual loss)."""

from __future__ import annotations

from rgdsl.search import get_backend
from rgdsl.search.toy import toy_reward


def _mcts(space):
    return get_backend("mcts")(space, seed=0)


def test_mcts_proposals_in_flight_take_different_first_steps_from_their_leaf(space) -> None:
    mcts = _mcts(space)
    first = mcts.propose()
    leaf = len(mcts.leaf) - 1  # the playout starts where the selection path ends
    second = mcts.propose()
    assert first.info["_actions"][leaf] != second.info["_actions"][leaf]


def test_virtual_losses_are_gone_once_every_outcome_is_back(space) -> None:
    mcts = _mcts(space)
    out = [mcts.propose() for _ in range(3)]
    assert mcts.virtual
    for p in out:
        mcts.observe(p, toy_reward(p.state, 0))
    assert mcts.virtual == {}


def test_random_search_counts_every_walk_that_was_out_at_once(space) -> None:
    """Four walks proposed together: each valid one ends an iteration, none is wasted."""
    from rgdsl.search.base import Outcome

    rs = get_backend("random")(space, seed=0)
    out = [rs.propose() for _ in range(4)]
    for p in out:
        rs.observe(p, Outcome(1.0, ""))
    assert rs.iterations_done == 4
