"""The original's grammar files, through the DOT importer: the same trace, complete designs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from derive_fixtures import FROZEN_LAKE, trace
from derive_fixtures import FROZEN_LAKE_MATCHES as EXPECTED

from rgdsl.derive import canonical_hash, hash_is_exact, is_complete, random_derivation, replay
from rgdsl.lang import dot


def load(original_grammars: Path, name: str):
    return dot.load_dot(original_grammars / f"{name}.dot")


def test_apr30_reproduces_the_trace(original_grammars: Path) -> None:
    got, G = trace(load(original_grammars, "grammar_apr30"), FROZEN_LAKE)
    assert got == EXPECTED and is_complete(G)


def test_apr30_and_the_hand_built_standard_derive_the_same_design(
    original_grammars: Path, standard
) -> None:
    _, a = trace(load(original_grammars, "grammar_apr30"), FROZEN_LAKE)
    _, b = trace(standard, FROZEN_LAKE)
    assert canonical_hash(a) == canonical_hash(b)


@pytest.mark.parametrize(
    "name",
    [
        "grammar_apr30",
        "grammar_apr30_asym",
        "grammar_apr30_wheel",
        "grammar_apr24",
        "grammar_jan21",
    ],
)
def test_random_derivations_of_every_original_grammar_replay(original_grammars, name) -> None:
    grammar = load(original_grammars, name)
    rng = np.random.default_rng(5)
    for _ in range(10):
        G = replay(grammar, random_derivation(grammar, rng))
        assert hash_is_exact(G) or not is_complete(G)
