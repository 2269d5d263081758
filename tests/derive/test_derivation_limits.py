"""Derivations stop at documented limits with a clear error, never after minutes."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from rgdsl.derive import Step, derive, random_derivation
from rgdsl.derive.limits import MAX_DERIVATION_STEPS
from rgdsl.diag import DeriveError
from rgdsl.lang import load_grammar

SUPERCRITICAL = """rg 1
grammar super
start tree
max_steps 10000
node tree
terminal node link
terminal edge joint
link seg { length: 0.1 m, radius: 0.02 m }
joint hinge_y { type: hinge, axis: [0, 1, 0] }
rule branch {
  lhs { tree: tree }
  rhs {
    tree: seg
    a: tree
    b: tree
    c: tree
    tree -> a: hinge_y
    tree -> b: hinge_y
    tree -> c: hinge_y
  }
}
rule leaf: tree => seg
"""


@pytest.fixture
def supercritical(tmp_path: Path):
    path = tmp_path / "super.rg"
    path.write_text(SUPERCRITICAL)
    return load_grammar(path)


def test_a_growing_random_derivation_stops_at_the_node_cap(
    supercritical, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr("rgdsl.derive.derivation.MAX_DERIVED_NODES", 60)
    rng = np.random.default_rng(6)  # a seed whose walk keeps branching
    with pytest.raises(DeriveError, match=r"grown to \d+ nodes, more than the 60"):
        random_derivation(supercritical, rng)


def test_replaying_past_the_node_cap_names_the_step(
    supercritical, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr("rgdsl.derive.derivation.MAX_DERIVED_NODES", 10)
    with pytest.raises(DeriveError, match=r"^step 4: the design has grown to 13 nodes"):
        derive(supercritical, [Step("branch")] * 5)


def test_more_random_steps_than_the_limit_are_refused_up_front(supercritical) -> None:
    with pytest.raises(DeriveError, match=f"the limit is {MAX_DERIVATION_STEPS} steps"):
        random_derivation(supercritical, np.random.default_rng(0), MAX_DERIVATION_STEPS + 1)


def test_the_state_search_stops_at_its_memory_budget(supercritical) -> None:
    from rgdsl.derive.count import BYTES_PER_ELEMENT, count_designs
    from rgdsl.diag import ConfigError

    with pytest.raises(ConfigError, match=r"raise --max-memory \(max_memory=\)"):
        count_designs(supercritical, 100, max_memory=2_000 * BYTES_PER_ELEMENT)


def test_the_state_search_stops_at_its_state_budget(supercritical) -> None:
    from rgdsl.derive.count import count_designs
    from rgdsl.diag import ConfigError

    with pytest.raises(ConfigError, match="more than the limit of 50 distinct states"):
        count_designs(supercritical, 100, max_states=50)


def test_the_state_search_reports_progress_per_step(supercritical) -> None:
    from rgdsl.derive.count import count_designs

    seen: list[tuple[int, int]] = []
    count_designs(supercritical, 4, progress=lambda depth, states: seen.append((depth, states)))
    assert [d for d, _ in seen] == [1, 2, 3, 4] and seen[-1][1] >= seen[0][1]
