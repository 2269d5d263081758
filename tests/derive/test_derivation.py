"""Derivations: replay, the original's index mode, random walks and their errors."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from derive_fixtures import FROZEN_LAKE

from rgdsl.derive import (
    Derivation,
    DeriveError,
    NoMatchError,
    Step,
    canonical_hash,
    derive,
    is_complete,
    random_derivation,
    replay,
    replay_indices,
)


def test_replay_indices_records_rule_names_at_match_zero(standard) -> None:
    d = replay_indices(standard, [0, 7])
    assert d.steps == (Step("make_robot", 0), Step("end_head", 0))
    assert d.grammar_name == "standard" and d.grammar_hash == standard.content_hash


def test_replay_reproduces_the_index_sequence(standard) -> None:
    d = replay_indices(standard, FROZEN_LAKE)
    assert d.rule_indices(standard) == FROZEN_LAKE
    assert is_complete(replay(standard, d))


def test_a_later_match_index_selects_another_site(standard) -> None:
    base = [Step("make_robot"), Step("append_body")]
    a = derive(standard, [*base, Step("make_body_with_legs", 0)])
    b = derive(standard, [*base, Step("make_body_with_legs", 1)])
    assert canonical_hash(a) != canonical_hash(b)


def test_missing_match_names_step_and_rule(standard) -> None:
    with pytest.raises(NoMatchError, match=r"step 2: rule 'end_limb'"):
        derive(standard, [Step("make_robot"), Step("end_limb")])


def test_match_index_beyond_the_applicable_ones_is_refused(standard) -> None:
    with pytest.raises(NoMatchError, match="it has 1"):
        derive(standard, [Step("make_robot"), Step("end_head", 1)])


def test_unknown_rule_lists_the_available_ones(standard) -> None:
    with pytest.raises(DeriveError, match=r"no rule .fly.*Available: make_robot"):
        derive(standard, [Step("fly")])


def test_index_without_match_is_refused(standard) -> None:
    with pytest.raises(NoMatchError, match=r"step 1: rule 5 \('end_limb'\)"):
        replay_indices(standard, [5])


def test_index_out_of_range_is_refused(standard) -> None:
    with pytest.raises(DeriveError, match="out of range"):
        replay_indices(standard, [0, 20])


def test_replay_refuses_another_grammar_hash_unless_forced(standard) -> None:
    d = replace(replay_indices(standard, [0, 7]), grammar_hash="0" * 64)
    with pytest.raises(DeriveError, match="changed since"):
        replay(standard, d)
    assert len(replay(standard, d, force=True)) == 2


def test_replay_refuses_another_grammar_name(standard) -> None:
    d = Derivation("other", standard.content_hash, (Step("make_robot"),))
    with pytest.raises(DeriveError, match="'other'"):
        replay(standard, d)


def test_random_derivation_is_reproducible_from_the_seed(standard) -> None:
    a = random_derivation(standard, np.random.default_rng(3))
    b = random_derivation(standard, np.random.default_rng(3))
    assert a == b and len(a) <= standard.max_steps


def test_random_derivation_stops_at_the_step_limit(standard) -> None:
    d = random_derivation(standard, np.random.default_rng(0), max_steps=3)
    assert len(d) == 3


def test_random_derivations_are_valid_replays(standard) -> None:
    rng = np.random.default_rng(11)
    complete = 0
    for _ in range(30):
        d = random_derivation(standard, rng)
        G = replay(standard, d)
        complete += is_complete(G)
    assert complete > 0


def test_next_states_are_the_applicable_rules_at_their_first_match(standard) -> None:
    from rgdsl.derive import applicable_rules, iter_next_states

    G = derive(standard, [Step("make_robot"), Step("append_body")])
    nxt = list(iter_next_states(standard, G))
    assert [i for i, _, _ in nxt] == applicable_rules(standard, G)
    i, _, H = nxt[0]
    expected = derive(
        standard, [Step("make_robot"), Step("append_body"), Step(standard.rules[i].name)]
    )
    assert canonical_hash(H) == canonical_hash(expected)
