"""Where a search's evaluations run, and on how many cores.

``jobs`` evaluations at once may never need more cores than this machine has; on Ray each task
asks the scheduler for its threads' CPUs instead. Threads do not change results, so they are no
part of a store's identity. Used by every search job (:mod:`rgdsl.app.search_job`,
:mod:`rgdsl.app.multi_terrain`), so it sits in a module of its own below both.
"""

from __future__ import annotations

import os
from typing import Any

from rgdsl.diag import ConfigError

__all__ = ["cores", "search_executor", "threads_per_evaluation"]


def cores() -> int:
    """Cores this process may run on (its affinity: a container's or a batch job's share)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def threads_per_evaluation(executor: str, jobs: int, threads: int | None) -> int:
    """MuJoCo threads per evaluation, such that ``jobs`` evaluations at once never need more
    cores than the node has: locally all ``jobs`` share this machine (default ``cores //
    jobs``); on Ray each task asks the scheduler for its threads' CPUs (default 1)."""
    if executor != "process":
        return threads or 1
    have = cores()
    if threads is None:
        threads = max(1, have // jobs)
    if jobs * threads > have:
        raise ConfigError(
            f"-j {jobs} evaluations of {threads} MuJoCo thread(s) each need {jobs * threads} "
            f"cores; this machine has {have}. Use -j {max(1, have // threads)} (or fewer "
            f"--threads), or --executor ray to spread the evaluations over a cluster."
        )
    return threads


def search_executor(kind: str, jobs: int, threads: int, eval_timeout: float | None) -> Any:
    """The executor plug-in ``kind`` for ``jobs`` evaluations of ``threads`` cores at once.
    With a time limit, even one job runs in a worker process: only another process can stop
    an evaluation that hangs."""
    from rgdsl.search.executors import ProcessPool, make_executor

    if kind == "process" and jobs == 1 and eval_timeout is not None:
        return ProcessPool(1)
    return make_executor(kind, jobs, cpus_per_task=threads)
