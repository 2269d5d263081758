"""What a report says about a results store, read once: the search, its evaluations, its ranks.

A store is read completely into a frozen :class:`RunContents` before anything is drawn, so a
search still writing to it cannot make one part of the report disagree with another, and a
store that cannot tell its story (missing, corrupt, not a store, no evaluations yet) is
refused with one message before any simulation or rendering starts.
"""

from __future__ import annotations

import statistics
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from rgdsl.diag import StoreError
from rgdsl.store import EvaluationRecord, SearchMeta, Store, TerrainResult, TrainingRecord

__all__ = ["RunContents", "TerrainRow", "read_run", "terrain_rows", "top_designs"]


@dataclass(frozen=True)
class RunContents:
    """Everything a report shows that is stored (not simulated or rendered).

    ``evaluators`` are the store's ``(terrain label, key, identity)`` triples, the search's own
    terrains first, then any that ``rgc eval-store`` added; ``terrain_results`` hold one row
    per design, evaluator and seed.
    """

    path: Path
    meta: SearchMeta
    evaluations: tuple[EvaluationRecord, ...]
    training: tuple[TrainingRecord, ...]
    evaluators: tuple[tuple[str, str, dict[str, Any]], ...] = ()
    terrain_results: tuple[TerrainResult, ...] = ()
    #: designs × terrains (:class:`rgdsl.pareto.table.TerrainTable`) when there are several
    terrain_table: Any = None

    @property
    def terrains(self) -> tuple[str, ...]:
        """The terrain labels the store has results for (the search's terrain if none)."""
        return tuple(label for label, _, _ in self.evaluators) or (self.meta.terrain,)

    def best_on(self, design_hash: str, terrain: str) -> TerrainResult | None:
        """The design's best valid result on ``terrain`` (else its first result there)."""
        keys = {key for label, key, _ in self.evaluators if label == terrain}
        found = [r for r in self.terrain_results if r.design_hash == design_hash]
        found = [r for r in found if r.evaluator in keys]
        valid = [r for r in found if r.reward is not None]
        if valid:
            return max(valid, key=lambda r: r.reward or 0.0)
        return found[0] if found else None

    @property
    def valid(self) -> tuple[EvaluationRecord, ...]:
        return tuple(r for r in self.evaluations if r.valid)

    @property
    def reused(self) -> int:
        """Evaluations answered from an earlier stored result instead of simulated."""
        return sum(r.reused_from is not None for r in self.evaluations)

    @property
    def designs(self) -> int:
        return len({r.design_hash for r in self.evaluations})

    def invalid_reasons(self, limit: int = 8) -> list[tuple[str, int]]:
        """The most frequent kinds of reason designs were invalid, with their counts.

        A reason names its links or values after a colon ("collides with itself at its
        start pose: link 3 with link 7"); the part before it is the kind, so a thousand
        different self-collisions count as one line, not a thousand.
        """
        kinds = Counter(
            (r.reason or "invalid").split(": ", 1)[0].rstrip(".")
            for r in self.evaluations
            if not r.valid
        )
        return kinds.most_common(limit)


def read_run(path: str | Path) -> RunContents:
    """The contents of the store at ``path``; StoreError when it has nothing to report."""
    path = Path(path)
    with Store.open(path) as store:
        meta = store.meta
        evaluations = tuple(store.iter_evaluations())
        training = tuple(store.iter_training())
        evaluators = tuple(store.evaluators())
        terrain_results = tuple(store.iter_terrain_results())
    table = None
    if len(evaluators) > 1:
        from rgdsl.pareto.table import table_of

        table = table_of(path, evaluators, evaluations, terrain_results)
    if not evaluations:
        raise StoreError(
            f"{path}: the results store has no evaluations yet, so there is nothing to report. "
            f"Run the search first (`rgc search ... --store {path}`), or pass another store."
        )
    return RunContents(
        path=path,
        meta=meta,
        evaluations=evaluations,
        training=training,
        evaluators=evaluators,
        terrain_results=terrain_results,
        terrain_table=table,
    )


def top_designs(run: RunContents, count: int) -> list[EvaluationRecord]:
    """The ``count`` best designs, each once with its best valid evaluation, ranked as
    ``rgc best`` ranks them (:func:`rgdsl.app.ranking.rank`: a design's value is the best
    reward it got, the paper's V̂; ties go to the one found first)."""
    from rgdsl.app.ranking import rank

    return [ranked.record for ranked in rank(run.evaluations, count)]


@dataclass(frozen=True)
class TerrainRow:
    """One line of the per-terrain table: how the run's evaluations fared on one terrain."""

    terrain: str
    evaluations: int
    valid: int
    best: float | None
    mean: float | None
    median: float | None


def _row(terrain: str, rewards: list[float | None]) -> TerrainRow:
    good = [r for r in rewards if r is not None]
    return TerrainRow(
        terrain=terrain,
        evaluations=len(rewards),
        valid=len(good),
        best=max(good) if good else None,
        mean=statistics.fmean(good) if good else None,
        median=statistics.median(good) if good else None,
    )


def terrain_rows(run: RunContents) -> list[TerrainRow]:
    """One row per terrain the store has results for, then the search's combined score when
    it searched several terrains at once.

    Each terrain counts its stored results, each once (an evaluation answered from an earlier
    stored result adds none); a terrain added later by ``rgc eval-store`` has a row of its own.
    A store without per-terrain rows is one row, its search terrain.
    """
    rows = []
    for label, key, _ in run.evaluators:
        rewards = [r.reward for r in run.terrain_results if r.evaluator == key]
        rows.append(_row(label, rewards))
    if not rows:
        return [_row(run.meta.terrain, [r.reward for r in run.evaluations])]
    if run.meta.combine is not None:
        combined = f"combined ({run.meta.combine})"
        rows.append(_row(combined, [r.reward for r in run.evaluations]))
    return rows
