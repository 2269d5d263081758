"""Stopping a search at a target score or a CPU budget, with a CPU timestamp per evaluation.

What a researcher pays for is the CPU time until a search first finds a good enough design, so
a time-to-target measurement needs, for every evaluation, the CPU time the search had spent
when that evaluation's result was in: :class:`CpuWatch` is a :func:`run_search` progress
callback that reads each new row of the results store as it is committed, timestamps it with
the process's CPU time (driver and evaluations: ``getrusage`` of this process, whose threads
MuJoCo's are, and of its reaped children) and stops the search (:class:`StopSearch`) at the
first row whose score reaches the target, or once the budget is spent.

A stopped search resumes from its store like any other, so a budget can be raised later
without redoing work: the ticks already taken are kept, the replay of stored evaluations
(which an uninterrupted run would not have paid) is not counted, and the clock continues from
the last tick. A row committed just before a kill but never ticked is given the previous tick
plus its own wall time (``estimated``), which counts it at least as dear as it was on a busy
machine.
"""

from __future__ import annotations

import math
import resource
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from rgdsl.diag import StoreError
from rgdsl.search.base import Progress
from rgdsl.store import EvaluationRecord, Store

__all__ = [
    "CensoredSummary",
    "CpuWatch",
    "StopSearch",
    "Tick",
    "process_cpu",
    "summarise",
    "time_to_target",
]


def process_cpu() -> float:
    """CPU seconds (user + system) of this process and of its children that have ended."""
    own = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


@dataclass(frozen=True)
class Tick:
    """One stored evaluation: its index, the search's CPU seconds when it was in, its stored
    reward and its score for the target (``None``: none, e.g. a screened-out design)."""

    index: int
    cpu_s: float
    reward: float | None
    score: float | None
    estimated: bool = False

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Tick:
        return cls(**data)


class StopSearch(Exception):
    """Raised from the progress callback to end the search: ``reason`` is ``"target"`` or
    ``"budget"``. The store holds everything finished; the same job resumes."""

    def __init__(self, reason: str) -> None:
        super().__init__(reason)
        self.reason = reason


class CpuWatch:
    """A progress callback that ticks every new store row and stops at a target or budget.

    ``score(record)`` is what the target is judged on (the stored reward, or a full-fidelity
    reward where the search screens); ``ticks`` are those of earlier sittings of the same
    store; ``save`` is called with all ticks after each new one, so that a kill loses nothing.
    Call :meth:`open` with the store's path once it exists (``SearchJob.run``'s ``on_open``).
    """

    def __init__(
        self,
        *,
        score: Callable[[EvaluationRecord], float | None],
        threshold: float,
        budget_s: float,
        ticks: Sequence[Tick] = (),
        save: Callable[[list[Tick]], None] | None = None,
        clock: Callable[[], float] = process_cpu,
    ) -> None:
        self.score, self.threshold, self.budget_s = score, threshold, budget_s
        self.ticks = list(ticks)
        self.save = save
        self.clock = clock
        self.started = clock()  # a new search counts from here (its set-up included)
        self.reader: Store | None = None
        self.stored_at_open = 0
        self.offset = self.ticks[-1].cpu_s if self.ticks else 0.0

    @property
    def cpu_s(self) -> float:
        """The search's CPU seconds so far, over every sitting."""
        return self.offset + self.clock() - self.started

    def open(self, path: Path) -> None:
        """Start reading ``path`` (read-only: the search holds the write lock)."""
        self.reader = Store.open(path)
        stored = self.reader.count_evaluations()
        if stored < len(self.ticks):
            self.close()
            raise StoreError(
                f"{path}: the store holds {stored} evaluations but {len(self.ticks)} were "
                f"ticked: these ticks belong to another copy of the search. Use that store, "
                f"or start the ticks over"
            )
        rows = list(self.reader.iter_evaluations(start=len(self.ticks)))
        for row in rows:  # committed before a kill, never ticked
            cpu = self.offset + row.wall_time
            self.ticks.append(Tick(row.eval_index, cpu, row.reward, self.score(row), True))
            self.offset = cpu
        self.stored_at_open = len(self.ticks)
        if self.stored_at_open:
            self.started = self.clock()
        if rows and self.save is not None:
            self.save(self.ticks)

    def close(self) -> None:
        if self.reader is not None:
            self.reader.close()
            self.reader = None

    def found(self) -> Tick | None:
        """The first tick whose score reaches the threshold."""
        return time_to_target(self.ticks, self.threshold)

    def __call__(self, progress: Progress) -> None:
        if self.reader is None:
            raise RuntimeError("CpuWatch.open(store path) must be called before the search runs")
        if progress.evaluations <= self.stored_at_open:
            self.started = self.clock()  # replaying stored results: not counted
            return
        now = self.cpu_s
        new = list(self.reader.iter_evaluations(start=len(self.ticks)))
        for row in new:
            self.ticks.append(Tick(row.eval_index, now, row.reward, self.score(row)))
        if new and self.save is not None:
            self.save(self.ticks)
        if any(t.score is not None and t.score >= self.threshold for t in self.ticks):
            raise StopSearch("target")
        if now >= self.budget_s:
            raise StopSearch("budget")


def time_to_target(ticks: Sequence[Tick], threshold: float) -> Tick | None:
    """The first tick whose score is at least ``threshold``, or ``None``."""
    return next((t for t in ticks if t.score is not None and t.score >= threshold), None)


@dataclass(frozen=True)
class CensoredSummary:
    """Times to target over runs, some censored (no target within the cap).

    ``median`` is ``None`` when it falls on a censored run; ``median_above`` is then what it is
    known to exceed (each censored run's time exceeds the cap).
    """

    runs: int
    found: int
    median: float | None
    median_above: float | None
    low: float | None
    high: float | None
    cap: float

    @property
    def censored(self) -> int:
        return self.runs - self.found


def summarise(times: Sequence[float | None], cap: float) -> CensoredSummary:
    """Median and range of ``times`` (``None``, or a time over ``cap``, is censored at ``cap``).

    >>> s = summarise([3.0, None, 5.0], cap=10.0)
    >>> s.median, s.low, s.high, s.censored
    (5.0, 3.0, None, 1)
    >>> summarise([3.0, None], cap=10.0).median_above
    6.5
    """
    values = sorted(math.inf if t is None or t > cap else t for t in times)
    found = [v for v in values if v != math.inf]
    n = len(values)
    median = median_above = None
    if n:
        lo, hi = values[(n - 1) // 2], values[n // 2]
        if hi != math.inf:
            median = (lo + hi) / 2
        else:
            median_above = (lo + cap) / 2 if lo != math.inf else cap
    return CensoredSummary(
        runs=n,
        found=len(found),
        median=median,
        median_above=median_above,
        low=found[0] if found else None,
        high=found[-1] if found and len(found) == n else None,
        cap=cap,
    )
