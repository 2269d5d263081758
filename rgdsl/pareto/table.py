"""A results store's designs against its terrains: one reward per design and terrain.

A design's reward on a terrain is its best valid result there (a design evaluated several
times counts once, with its maximum, as the paper's V̂ and ``rgc best`` do); a design with no
valid result on a terrain is invalid there, with the reason of its first result, or ``not
evaluated`` when it has none (a terrain added by ``rgc eval-store`` that has not reached it
yet). Fronts leave invalid entries out with the validity mask (:func:`~rgdsl.pareto.front.
pareto_front`): a pair's front holds the designs valid on both of its terrains.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from itertools import combinations
from pathlib import Path
from typing import Any

import numpy as np

from rgdsl.diag import StoreError
from rgdsl.pareto.front import pareto_front
from rgdsl.store import EvaluationRecord, Store, TerrainResult

__all__ = ["DesignRow", "TerrainTable", "front_numbers", "table_of", "terrain_table"]

NOT_EVALUATED = "not evaluated"


@dataclass(frozen=True)
class DesignRow:
    """A stored design: its hash, its derivation (rule names and indices) and the first
    evaluation that proposed it."""

    design_hash: str
    rule_names: tuple[str, ...]
    rule_indices: tuple[int, ...]
    eval_index: int


@dataclass(frozen=True, eq=False)
class TerrainTable:
    """``rewards[i, j]`` is design ``i``'s reward on ``terrains[j]``, meaningful where
    ``valid[i, j]``; ``reasons[i][j]`` says why not (empty where valid)."""

    terrains: tuple[str, ...]
    designs: tuple[DesignRow, ...]
    rewards: np.ndarray
    valid: np.ndarray
    reasons: tuple[tuple[str, ...], ...]

    def columns(self, terrains: Sequence[str]) -> list[int]:
        """The column of each terrain; StoreError naming one the table lacks."""
        missing = [t for t in terrains if t not in self.terrains]
        if missing:
            raise StoreError(
                f"no results for terrain(s) {', '.join(map(repr, missing))}; the store has "
                f"{', '.join(map(repr, self.terrains))}. Add them with `rgc eval-store STORE "
                f"--terrain {','.join(missing)}`."
            )
        return [self.terrains.index(t) for t in terrains]

    def front(self, terrains: Sequence[str]) -> np.ndarray:
        """Indices (ascending) of the designs on the Pareto front of ``terrains``' rewards,
        among the designs valid on every one of them."""
        cols = self.columns(terrains)
        return pareto_front(self.rewards[:, cols], self.valid[:, cols])

    def groups(self) -> list[tuple[str, ...]]:
        """Every pair of terrains, then all of them together (when there are more than two);
        one terrain alone is its own group."""
        if len(self.terrains) < 2:
            return [self.terrains] if self.terrains else []
        pairs = list(combinations(self.terrains, 2))
        return pairs + ([self.terrains] if len(self.terrains) > 2 else [])

    def fronts(self) -> dict[tuple[str, ...], np.ndarray]:
        """The front of every group of :meth:`groups`."""
        return {group: self.front(group) for group in self.groups()}

    def designs_of(self, indices: Iterable[int]) -> list[str]:
        """The design hashes of row ``indices`` (a front, say)."""
        return [self.designs[int(i)].design_hash for i in indices]

    def valid_on(self, terrains: Sequence[str]) -> np.ndarray:
        """Which designs are valid on all of ``terrains``."""
        return self.valid[:, self.columns(terrains)].all(axis=1)


def front_numbers(fronts: Iterable[np.ndarray]) -> dict[int, int]:
    """A number (1, 2, ...) for each design on any of ``fronts``, in order of first
    appearance: the label a design keeps in every panel, thumbnail strip and table."""
    numbers: dict[int, int] = {}
    for front in fronts:
        for i in front:
            numbers.setdefault(int(i), len(numbers) + 1)
    return numbers


def terrain_table(store: Store, terrains: Sequence[str] | None = None) -> TerrainTable:
    """The table of ``store``'s designs on ``terrains`` (default: every terrain the store has
    results for, the search's own first). StoreError for a terrain it lacks."""
    return table_of(
        store.path,
        store.evaluators(),
        store.iter_evaluations(),
        store.iter_terrain_results(),
        terrains,
    )


def table_of(
    path: Path | str,
    evaluators: Iterable[tuple[str, str, Any]],
    evaluations: Iterable[EvaluationRecord],
    terrain_results: Iterable[TerrainResult],
    terrains: Sequence[str] | None = None,
) -> TerrainTable:
    """:func:`terrain_table` from rows already read (a report reads them once for all it
    shows); ``path`` names the store in the error for a missing terrain."""
    known = [(label, key) for label, key, _ in evaluators]
    labels = [label for label, _ in known]
    chosen = list(labels if terrains is None else terrains)
    missing = [t for t in chosen if t not in labels]
    if missing:
        raise StoreError(
            f"{path}: no results for terrain(s) {', '.join(map(repr, missing))}; it has "
            f"{', '.join(map(repr, labels)) or 'none'}. Add them with `rgc eval-store "
            f"{path} --terrain {','.join(missing)}`."
        )
    column = {key: chosen.index(label) for label, key in known if label in chosen}
    designs: dict[str, DesignRow] = {}
    for rec in evaluations:
        if rec.design_hash not in designs:
            designs[rec.design_hash] = DesignRow(
                rec.design_hash, rec.rule_names, rec.rule_indices, rec.eval_index
            )
    row = {h: i for i, h in enumerate(designs)}
    n, k = len(designs), len(chosen)
    rewards = np.zeros((n, k))
    valid = np.zeros((n, k), dtype=bool)
    reasons = [[NOT_EVALUATED] * k for _ in range(n)]
    for r in terrain_results:
        i, j = row.get(r.design_hash), column.get(r.evaluator)
        if i is None or j is None:
            continue
        if r.reward is not None:
            if not valid[i, j] or r.reward > rewards[i, j]:
                rewards[i, j] = r.reward
            valid[i, j] = True
            reasons[i][j] = ""
        elif not valid[i, j] and reasons[i][j] == NOT_EVALUATED:
            reasons[i][j] = r.reason or "invalid"
    return TerrainTable(
        tuple(chosen), tuple(designs.values()), rewards, valid, tuple(map(tuple, reasons))
    )
