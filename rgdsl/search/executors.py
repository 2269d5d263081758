"""Where a search's evaluations run: executor plug-ins (entry-point group ``rgdsl.executors``).

:func:`~rgdsl.search.run_search` needs only two methods of an executor, those of
:class:`concurrent.futures.Executor`: ``submit(fn, *args)`` returning a
:class:`concurrent.futures.Future`, and ``shutdown(wait=..., cancel_futures=...)``. An executor
plug-in is a factory ``make(jobs) -> executor`` for ``jobs`` evaluations at once, registered
under a name, so ``rgc search --executor NAME`` can send evaluations anywhere (a cluster
scheduler, a remote queue) without the search knowing. Results come back to the driver, which
commits each to the store as it finishes, whatever the executor.

Built in:

``process``
    Local worker processes (the default); ``jobs == 1`` runs in the calling process.
``ray``
    Ray tasks, one CPU each. With ``RAY_ADDRESS`` set (``ray start --head`` on a cluster), the
    tasks go to that cluster; otherwise a local Ray instance with ``jobs`` CPUs is started.
    Needs the ``ray`` extra (``pip install 'rgdsl[ray]'``).

Examples
--------
>>> with get_executor("process")(1) as pool:
...     pool.submit(pow, 2, 10).result()
1024
"""

from __future__ import annotations

import os
from collections.abc import Callable
from concurrent.futures import Executor, Future, ProcessPoolExecutor
from typing import Any, Protocol

from rgdsl.diag import ConfigError

__all__ = [
    "GROUP",
    "ExecutorFactory",
    "RayExecutor",
    "SerialExecutor",
    "available_executors",
    "get_executor",
    "process_executor",
    "ray_executor",
]

GROUP = "rgdsl.executors"


class ExecutorFactory(Protocol):
    """``make(jobs)``: an executor that runs up to ``jobs`` evaluations at once."""

    def __call__(self, jobs: int) -> Executor: ...


class SerialExecutor(Executor):
    """Runs each task at submission, in this process, so nothing needs pickling (``-j 1``)."""

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future:
        fut: Future = Future()
        try:
            fut.set_result(fn(*args, **kwargs))
        except BaseException as err:
            fut.set_exception(err)
        return fut


def process_executor(jobs: int) -> Executor:
    """Worker processes; the calling process itself for one job."""
    return SerialExecutor() if jobs == 1 else ProcessPoolExecutor(max_workers=jobs)


class RayExecutor(Executor):
    """Ray tasks with one CPU each, as ``concurrent.futures`` futures (``ObjectRef.future()``).

    Ray pickles the evaluator and the design graph to its workers, which import rgdsl from
    their own environment: on a cluster, install the same rgdsl on every node.
    """

    def __init__(self, jobs: int) -> None:
        try:
            import ray
        except ImportError:
            raise ConfigError(
                "the ray executor needs Ray, which is not installed. Install it with "
                "`pip install 'rgdsl[ray]'`, or use the default --executor process."
            ) from None
        self._ray = ray
        self._started = False
        if not ray.is_initialized():
            if os.environ.get("RAY_ADDRESS"):
                ray.init(logging_level="warning")  # join the cluster named there
            else:
                ray.init(num_cpus=jobs, include_dashboard=False, logging_level="warning")
            self._started = True
        self._remote = ray.remote(num_cpus=1, max_retries=0)(_call)
        self._pending: set[Any] = set()  # refs of unfinished tasks, for cancel_futures

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future:
        ref = self._remote.remote(fn, args, kwargs)
        self._pending.add(ref)
        future = ref.future()
        # drop the ref once done: a held ref pins its result in Ray's object store all search
        future.add_done_callback(lambda _: self._pending.discard(ref))
        return future

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        if cancel_futures:
            for ref in list(self._pending):
                self._ray.cancel(ref, force=True)
        self._pending.clear()
        if self._started:
            self._ray.shutdown()
            self._started = False


def _call(fn: Callable[..., Any], args: tuple[Any, ...], kwargs: dict[str, Any]) -> Any:
    return fn(*args, **kwargs)


def ray_executor(jobs: int) -> Executor:
    """Ray tasks (see :class:`RayExecutor`)."""
    return RayExecutor(jobs)


def available_executors() -> list[str]:
    """Names of the installed executor plug-ins (nothing is imported)."""
    from rgdsl.plugins import available

    return sorted(available(GROUP))


def get_executor(name: str) -> ExecutorFactory:
    """The executor factory registered as ``name``; PluginError listing the installed ones."""
    from rgdsl.plugins import load

    return load(GROUP, name)
