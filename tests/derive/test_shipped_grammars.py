"""Every shipped grammar derives, replays, hashes exactly and builds robots."""

from __future__ import annotations

import numpy as np
import pytest
from derive_fixtures import compiled_standard

from rgdsl.derive import (
    canonical_hash,
    hash_is_exact,
    is_complete,
    random_derivation,
    replay,
)
from rgdsl.robot import build_robot

SHIPPED = ["standard", "simple", "asymmetric", "wheel", "headtail"]


@pytest.mark.parametrize("name", SHIPPED)
def test_random_derivations_replay_and_build(name: str) -> None:
    compiled_standard()  # skip while the compiler is missing
    from rgdsl.lang import load_grammar

    grammar = load_grammar(name)
    rng = np.random.default_rng(7)
    complete = 0
    for _ in range(15):
        d = random_derivation(grammar, rng)
        G = replay(grammar, d)
        assert hash_is_exact(G)
        assert canonical_hash(replay(grammar, d)) == canonical_hash(G)
        robot = build_robot(G)
        assert robot.links[0].parent == -1
        complete += is_complete(G)
    assert complete > 0
