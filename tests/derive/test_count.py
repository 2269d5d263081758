"""Counting designs: the state DP against naive enumeration and against hand counts."""

from __future__ import annotations

from collections import Counter

import pytest
from iso_reference import IsoClasses

from rgdsl.derive import canonical_hash, is_complete
from rgdsl.derive.count import count_designs, iter_derivations
from rgdsl.diag import ConfigError


def naive(grammar, n: int, mode: str = "all") -> dict[str, int]:
    """The designs of every derivation, told apart by VF2 alone (never by the hash checked).

    Returns each design's canonical hash with its shortest derivation's length, after
    checking the hash against the isomorphism classes: every derivation of one class has the
    class's hash, and no two classes share one.
    """
    classes, hashes, shortest = IsoClasses(), {}, {}
    for steps, G in iter_derivations(grammar, n, mode=mode):
        if is_complete(G):
            c = classes.add(G)
            hashes.setdefault(c, set()).add(canonical_hash(G))
            shortest[c] = min(shortest.get(c, len(steps)), len(steps))
    assert all(len(h) == 1 for h in hashes.values()), "one design, several hashes"
    by_class = {c: next(iter(h)) for c, h in hashes.items()}
    assert len(set(by_class.values())) == len(classes), "two designs, one hash"
    return {by_class[c]: shortest[c] for c in by_class}


def agrees(result, reference: dict[str, int]) -> bool:
    by_steps = Counter(reference.values())
    return set(result.designs) == set(reference) and result.by_steps == dict(by_steps)


@pytest.mark.parametrize("n", range(0, 8))
def test_toy_count_equals_naive_enumeration(toy, n: int) -> None:
    assert agrees(count_designs(toy, n), naive(toy, n))


@pytest.mark.parametrize("n", range(0, 6))
def test_standard_count_equals_naive_enumeration(standard, n: int) -> None:
    assert agrees(count_designs(standard, n), naive(standard, n))


@pytest.mark.parametrize("n", [4, 5])
def test_first_match_count_equals_naive_first_match_enumeration(standard, n: int) -> None:
    assert agrees(count_designs(standard, n, mode="first"), naive(standard, n, "first"))


def test_standard_counts_match_the_step_accounting(standard) -> None:
    # 3n + 1 + 3K steps (original-semantics §1.9): 4 steps give the bare segment; 7 steps add
    # two segments with one of 4 body joints, or one segment with a 1-link leg pair
    # (2 link types x 6 joints).
    result = count_designs(standard, 7)
    assert result.by_steps == {4: 1, 7: 4 + 12}


def test_kept_derivations_replay_to_their_designs(standard) -> None:
    from rgdsl.derive import derive

    result = count_designs(standard, 7, keep_derivations=True)
    for h, steps in result.designs.items():
        assert canonical_hash(derive(standard, steps)) == h


def test_complete_designs_that_rules_still_change_are_counted(toy) -> None:
    # toy's `stretch` rewrites finished links; the stretched variants are designs too
    result = count_designs(toy, 7)
    assert result.count > len(count_designs(toy, 5).designs) >= 1


def test_state_limit_is_a_clear_error(standard) -> None:
    with pytest.raises(ConfigError, match="more than the limit of 10 distinct states"):
        count_designs(standard, 8, max_states=10)


def test_negative_budget_is_refused(standard) -> None:
    with pytest.raises(ConfigError):
        count_designs(standard, -1)


@pytest.mark.slow
def test_standard_ten_step_count_matches_the_step_accounting(standard) -> None:
    # 10 steps: three bare segments (4^2 body-joint pairs), two segments one of which has a
    # 1-link leg pair (2 x 4 x 12), or one segment with a 2-link leg pair (12^2).
    assert count_designs(standard, 10).by_steps == {4: 1, 7: 16, 10: 16 + 96 + 144}


@pytest.mark.slow
@pytest.mark.parametrize("n", [6])
def test_standard_count_equals_naive_enumeration_slow(standard, n: int) -> None:
    assert agrees(count_designs(standard, n), naive(standard, n))
