"""The §1.11 test vector: first-match node indices at every step of the FrozenLake sequence."""

from __future__ import annotations

import pytest
from derive_fixtures import FROZEN_LAKE, trace
from derive_fixtures import FROZEN_LAKE_MATCHES as EXPECTED

from rgdsl.derive import (
    derive,
    is_complete,
    ordered_edges,
    replay_indices,
)


def test_first_match_indices_match_the_original_at_every_step(any_standard) -> None:
    got, _ = trace(any_standard, FROZEN_LAKE)
    assert got == EXPECTED


def test_after_end_head_the_root_segment_is_not_node_0(any_standard) -> None:
    G = derive(any_standard, replay_indices(any_standard, FROZEN_LAKE[:6]).steps)
    assert [G.nodes[v]["label"].symbol for v in G] == ["body"] * 4
    assert [(u, v) for u, v, _, _ in ordered_edges(G)] == [(3, 0), (0, 1), (1, 2)]


def test_frozen_lake_sequence_derives_a_complete_design(any_standard) -> None:
    _, G = trace(any_standard, FROZEN_LAKE)
    assert is_complete(G)
    assert len(G) == 9


SEQUENCES = {
    "one segment, no legs": [0, 7, 6, 3],
    "two segments with a lift joint": [0, 1, 7, 6, 13, 3, 3],
    "wasted joint on the head edge": [0, 12, 7, 6, 3],
    "legged segment with a two-link leg": [0, 7, 6, 2, 4, 5, 8, 9, 16, 18],
}


@pytest.mark.parametrize("name", sorted(SEQUENCES))
def test_hand_written_sequences_derive_complete_designs(any_standard, name: str) -> None:
    _, G = trace(any_standard, SEQUENCES[name])
    assert is_complete(G)
