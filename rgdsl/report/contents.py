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

from rgdsl.diag import StoreError
from rgdsl.store import EvaluationRecord, SearchMeta, Store, TrainingRecord

__all__ = ["RunContents", "TerrainRow", "read_run", "terrain_rows", "top_designs"]


@dataclass(frozen=True)
class RunContents:
    """Everything a report shows that is stored (not simulated or rendered)."""

    path: Path
    meta: SearchMeta
    evaluations: tuple[EvaluationRecord, ...]
    training: tuple[TrainingRecord, ...]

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
    if not evaluations:
        raise StoreError(
            f"{path}: the results store has no evaluations yet, so there is nothing to report. "
            f"Run the search first (`rgc search ... --store {path}`), or pass another store."
        )
    return RunContents(path=path, meta=meta, evaluations=evaluations, training=training)


def top_designs(run: RunContents, count: int) -> list[EvaluationRecord]:
    """The ``count`` best designs, each once with its best valid evaluation.

    As ``rgc best`` ranks them (the paper's V̂: a design's value is the best reward it got),
    ties broken by which was found first.
    """
    best: dict[str, EvaluationRecord] = {}
    for r in run.valid:
        seen = best.get(r.design_hash)
        if seen is None or (r.reward or 0.0) > (seen.reward or 0.0):
            best[r.design_hash] = r
    ranked = sorted(best.values(), key=lambda r: (-(r.reward or 0.0), r.eval_index))
    return ranked[:count]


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
    """One row per terrain the run evaluated on, then the combined score when there are several.

    A multi-terrain store (one row per design and terrain) gives each terrain its own row; a
    single-terrain store is one row, its search terrain.
    """
    per_terrain: dict[str, list[float | None]] = {}
    for r in run.evaluations:
        for terrain, reward in _terrain_rewards(r):
            per_terrain.setdefault(terrain, []).append(reward)
    if not per_terrain:
        return [_row(run.meta.terrain, [r.reward for r in run.evaluations])]
    rows = [_row(name, rewards) for name, rewards in per_terrain.items()]
    if len(rows) > 1:
        combine = run.meta.evaluator_config.get("combine", "combined")
        rows.append(_row(f"combined ({combine})", [r.reward for r in run.evaluations]))
    return rows


def _terrain_rewards(record: EvaluationRecord) -> list[tuple[str, float | None]]:
    """``(terrain, reward)`` of each per-terrain result kept with ``record`` (none: [])."""
    parts = getattr(record, "terrains", None) or ()
    out = []
    for part in parts:
        terrain = getattr(part, "terrain", None)
        if terrain is None and isinstance(part, dict):
            terrain = part.get("terrain")
        reward = part.get("reward") if isinstance(part, dict) else getattr(part, "reward", None)
        if terrain is not None:
            out.append((str(terrain), reward))
    return out
