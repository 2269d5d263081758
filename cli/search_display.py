"""The live one-line display of ``rgc search`` on stderr (rich): iteration, evaluations per
hour, best reward, GHS's ε and the time left. Started only once the store is open, so a refused
store prints its message without an empty progress bar."""

from __future__ import annotations

import time
from typing import Any

__all__ = ["SearchDisplay"]


class SearchDisplay:
    """A live one-line rich display: iteration, evaluations/hour, best reward, ε, ETA."""

    def __init__(self, iterations: int) -> None:
        from rich.console import Console
        from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

        self._progress = Progress(
            TextColumn("iter {task.completed}/{task.total}"),
            BarColumn(),
            TextColumn("{task.fields[rate]}  best {task.fields[best]}  {task.fields[extra]}"),
            TextColumn("ETA {task.fields[eta]}"),
            TimeElapsedColumn(),
            console=Console(stderr=True),
            transient=False,
        )
        self._task = self._progress.add_task(
            "search", total=iterations, rate="", best="-", extra="", eta="-"
        )
        self._first: tuple[int, float] | None = None
        self._started = False

    def start(self) -> None:
        self._progress.start()
        self._started = True

    def __enter__(self) -> SearchDisplay:
        return self

    def __exit__(self, *exc: object) -> None:
        if self._started:
            self._progress.stop()

    def update(self, p: Any) -> None:
        if self._first is None:
            self._first = (p.iterations_done, p.elapsed)
        hours = max(p.elapsed, 1e-9) / 3600
        rate = p.simulated / hours if p.simulated else 0.0
        done_here = p.iterations_done - self._first[0]
        remaining = max(p.iterations - p.iterations_done, 0)
        per_iter = (p.elapsed - self._first[1]) / done_here if done_here > 0 else 0.0
        eta = time.strftime("%H:%M:%S", time.gmtime(per_iter * remaining)) if per_iter else "-"
        extra = f"ε {p.metrics['epsilon']:.3f}" if "epsilon" in p.metrics else ""
        best = "-" if p.best_reward is None else f"{p.best_reward:.3f}"
        self._progress.update(
            self._task,
            completed=p.iterations_done,
            rate=f"{rate:,.0f} evals/h",
            best=best,
            extra=extra,
            eta=eta,
        )
