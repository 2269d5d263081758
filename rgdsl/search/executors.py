"""Where a search's evaluations run: executor plug-ins (entry-point group ``rgdsl.executors``).

:func:`~rgdsl.search.run_search` needs only two methods of an executor, those of
:class:`concurrent.futures.Executor`: ``submit(fn, *args)`` returning a
:class:`concurrent.futures.Future`, and ``shutdown(wait=..., cancel_futures=...)``. An executor
plug-in is a factory ``make(jobs, *, cpus_per_task=1) -> executor`` for ``jobs`` evaluations
at once, each using ``cpus_per_task`` cores (MuJoCo threads), registered under a name, so
``rgc search --executor NAME`` can send evaluations anywhere without the search knowing.
Results come back to the driver, the only writer of the store, which commits each as it
finishes, whatever the executor.

Faults are the executor's to *report* and the driver's to *handle*:

- a future that fails with :class:`WorkerDied` (or the standard library's
  ``BrokenProcessPool``) lost its worker process: the driver retries the evaluation a bounded
  number of times, then records it as failed (``worker died: ...``);
- an executor with ``abort(future)`` can stop one task for good (kill the worker running it
  and start another); the driver uses it for evaluations past their wall-time limit.

Built in:

``process``
    :class:`ProcessPool`, local worker processes (the default); ``jobs == 1`` runs in the
    calling process (:class:`SerialExecutor`).
``ray``
    :class:`RayExecutor`, Ray tasks asking for ``cpus_per_task`` CPUs each. With
    ``RAY_ADDRESS`` set (``ray start --head`` on a cluster), the tasks go to that cluster;
    otherwise a local Ray instance is started. Needs the ``ray`` extra.

Examples
--------
>>> with get_executor("process")(1) as pool:
...     pool.submit(pow, 2, 10).result()
1024
"""

from __future__ import annotations

import contextlib
import inspect
import multiprocessing
import os
import pickle
import signal
import sys
import threading
import time
from collections import deque
from collections.abc import Callable
from concurrent.futures import Executor, Future
from dataclasses import dataclass, field
from multiprocessing.connection import Connection, wait
from typing import Any, Protocol

from rgdsl.diag import ConfigError

__all__ = [
    "GROUP",
    "ExecutorFactory",
    "ProcessPool",
    "RayExecutor",
    "SerialExecutor",
    "WorkerDied",
    "available_executors",
    "get_executor",
    "make_executor",
    "process_executor",
    "ray_executor",
]

GROUP = "rgdsl.executors"


class ExecutorFactory(Protocol):
    """``make(jobs, *, cpus_per_task=1)``: an executor running ``jobs`` evaluations at once."""

    def __call__(self, jobs: int) -> Executor: ...


class WorkerDied(Exception):
    """The process running a task died before returning it (SIGKILL, out of memory, a
    segfault, a lost node); the task itself may well succeed if run again."""


class SerialExecutor(Executor):
    """Runs each task at submission, in this process, so nothing needs pickling (``-j 1``)."""

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future:
        fut: Future = Future()
        try:
            fut.set_result(fn(*args, **kwargs))
        except BaseException as err:
            fut.set_exception(err)
        return fut


# -- local worker processes ---------------------------------------------------------------


@dataclass
class _Task:
    future: Future
    payload: bytes


@dataclass
class _Worker:
    process: Any
    conn: Connection
    task: _Task | None = None


@dataclass
class _Control:
    """What the calling thread asks the pool's thread to do (under the pool's lock)."""

    queue: deque[_Task] = field(default_factory=deque)
    aborts: list[Future] = field(default_factory=list)
    stop: bool = False
    kill: bool = False


class ProcessPool(Executor):
    """``jobs`` worker processes that survive their tasks' faults, unlike ProcessPoolExecutor.

    ProcessPoolExecutor breaks for good when one worker dies, failing every task in flight.
    Here each worker has a pipe of its own, so a dead worker fails only its own task (with
    :class:`WorkerDied`, saying how it died) and is replaced; :meth:`abort` kills the worker
    of one task. Workers are *spawned* (the driver has threads, which fork does not survive),
    ignore Ctrl-C (the driver stops them), and exit when the driver dies: Linux's
    ``PR_SET_PDEATHSIG`` kills them at once, and elsewhere they poll their parent.
    """

    def __init__(self, jobs: int) -> None:
        if jobs < 1:
            raise ConfigError("a process pool needs at least one worker")
        self._jobs = jobs
        self._ctx = multiprocessing.get_context("spawn")
        self._lock = threading.Lock()
        self._control = _Control()
        self._started: dict[Future, float] = {}
        self._wake_r, self._wake_w = self._ctx.Pipe(duplex=False)
        self._thread = threading.Thread(target=self._run, name="rgdsl-pool", daemon=True)
        self._thread.start()

    # -- the calling thread's side --------------------------------------------------------

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future:
        future: Future = Future()
        payload = pickle.dumps((fn, args, kwargs), protocol=pickle.HIGHEST_PROTOCOL)
        with self._lock:
            if self._control.stop:
                raise RuntimeError("cannot submit to a process pool after shutdown")
            self._control.queue.append(_Task(future, payload))
        self._wake()
        return future

    def abort(self, future: Future) -> None:
        """Stop ``future``'s task: kill the worker running it (a new one replaces it)."""
        with self._lock:
            self._control.aborts.append(future)
        self._wake()

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        with self._lock:
            self._control.stop = True
            self._control.kill = self._control.kill or cancel_futures or not wait
            if cancel_futures:
                for task in self._control.queue:
                    task.future.cancel()
                self._control.queue.clear()
        self._wake()
        if wait or cancel_futures:
            self._thread.join()

    def _wake(self) -> None:
        with contextlib.suppress(OSError):
            self._wake_w.send_bytes(b"!")

    # -- the pool's thread ----------------------------------------------------------------

    def _run(self) -> None:
        workers: list[_Worker] = []
        try:
            while True:
                with self._lock:
                    control, self._control = self._control, _Control(stop=self._control.stop)
                    self._control.kill = control.kill
                    queue = control.queue
                for fut in control.aborts:
                    self._abort(workers, queue, fut)
                if control.kill:
                    for task in queue:
                        task.future.cancel()
                    break
                if control.stop and not queue and all(w.task is None for w in workers):
                    break
                self._dispatch(workers, queue)
                with self._lock:  # what was not dispatched goes back, ahead of new tasks
                    self._control.queue.extendleft(reversed(queue))
                self._wait(workers)
        finally:
            _stop_workers(workers, kill=self._control.kill)

    def _dispatch(self, workers: list[_Worker], queue: deque[_Task]) -> None:
        while queue:
            idle = next((w for w in workers if w.task is None), None)
            if idle is None and len(workers) < self._jobs:
                idle = self._start_worker()
                workers.append(idle)
            if idle is None:
                return
            task = queue.popleft()
            if not task.future.set_running_or_notify_cancel():
                continue
            idle.task = task
            try:
                idle.conn.send_bytes(task.payload)
            except OSError:
                pass  # the worker is dead; its sentinel reports it

    def _start_worker(self) -> _Worker:
        ours, theirs = self._ctx.Pipe()
        process = self._ctx.Process(
            target=_worker_main, args=(theirs, os.getpid()), name="rgdsl-worker", daemon=True
        )
        process.start()
        theirs.close()
        return _Worker(process, ours)

    def _wait(self, workers: list[_Worker]) -> None:
        ready = wait(
            [self._wake_r, *(w.conn for w in workers), *(w.process.sentinel for w in workers)]
        )
        if self._wake_r in ready:
            while self._wake_r.poll():
                self._wake_r.recv_bytes()
        for w in list(workers):
            if w.conn in ready:
                self._read(w)
            if w.process.sentinel in ready or not w.process.is_alive():
                w.process.join()
                workers.remove(w)
                w.conn.close()
                if w.task is not None and not w.task.future.done():
                    w.task.future.set_exception(
                        WorkerDied(f"worker pid {w.process.pid} {_exit_text(w.process.exitcode)}")
                    )

    def _read(self, w: _Worker) -> None:
        """Take what worker ``w`` sent: that it started its task, or the task's result."""
        try:
            while w.conn.poll():
                data = w.conn.recv_bytes()
                if w.task is None:
                    continue  # an aborted task's late reply
                if data == _STARTED:
                    self._started[w.task.future] = time.monotonic()
                    continue
                ok, value = pickle.loads(data)
                task, w.task = w.task, None
                self._started.pop(task.future, None)
                if not task.future.done():
                    if ok:
                        task.future.set_result(value)
                    else:
                        task.future.set_exception(value)
        except (EOFError, OSError):
            pass  # it died while sending: its sentinel says so

    def started(self, future: Future) -> float | None:
        """When (``time.monotonic()``) a worker began ``future``'s task; None if not yet."""
        return self._started.get(future)

    def _abort(self, workers: list[_Worker], queue: deque[_Task], fut: Future) -> None:
        for task in list(queue):
            if task.future is fut:
                queue.remove(task)
                fut.cancel()
                return
        for w in workers:
            if w.task is not None and w.task.future is fut:
                self._started.pop(fut, None)
                w.task = None  # its future stays as the driver left it
                with contextlib.suppress(ProcessLookupError):
                    os.kill(w.process.pid, signal.SIGKILL)
                return


_STARTED = b"started"  # a worker's first reply to a task (a result is a pickle: never this)


def _exit_text(code: int | None) -> str:
    if code is not None and code < 0:
        try:
            return f"killed by {signal.Signals(-code).name}"
        except ValueError:
            return f"killed by signal {-code}"
    return f"exited with code {code}"


def _stop_workers(workers: list[_Worker], *, kill: bool) -> None:
    for w in workers:
        if kill:
            with contextlib.suppress(ProcessLookupError):
                os.kill(w.process.pid, signal.SIGKILL)
        else:
            with contextlib.suppress(OSError):
                w.conn.send_bytes(b"")  # an empty message: exit
    for w in workers:
        w.process.join(timeout=None if not kill else 10)
        w.conn.close()
        if w.task is not None and not w.task.future.done():
            w.task.future.set_exception(WorkerDied("the pool was shut down"))


def _worker_main(conn: Connection, parent: int) -> None:
    """A worker: run the tasks that arrive on ``conn`` until told to stop or the driver dies."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the driver's to handle
    _die_with(parent)
    while True:
        try:
            payload = conn.recv_bytes()
        except (EOFError, OSError):
            return
        if not payload:
            return
        conn.send_bytes(_STARTED)
        try:
            fn, args, kwargs = pickle.loads(payload)
            reply: tuple[bool, Any] = (True, fn(*args, **kwargs))
        except Exception as err:
            reply = (False, err)
        try:
            data = pickle.dumps(reply, protocol=pickle.HIGHEST_PROTOCOL)
        except Exception as err:  # an unpicklable result or exception
            data = pickle.dumps((False, RuntimeError(f"the task's result cannot be sent: {err}")))
        conn.send_bytes(data)


def _die_with(parent: int) -> None:
    """Exit when process ``parent`` does, so a killed driver leaves no workers behind."""
    if sys.platform.startswith("linux"):
        import ctypes

        with contextlib.suppress(OSError, AttributeError):
            pr_set_pdeathsig = 1
            ctypes.CDLL(None, use_errno=True).prctl(pr_set_pdeathsig, signal.SIGKILL)
    if os.getppid() != parent:  # the driver died before the line above took effect
        os._exit(1)

    def watch() -> None:  # elsewhere, and should the signal not come: poll the parent
        while os.getppid() == parent:
            threading.Event().wait(1.0)
        os._exit(1)

    threading.Thread(target=watch, name="rgdsl-parent-watch", daemon=True).start()


def process_executor(jobs: int, *, cpus_per_task: int = 1) -> Executor:
    """Worker processes; the calling process itself for one job. (``cpus_per_task`` is the
    caller's to keep within the machine's cores; a local pool does not schedule CPUs.)"""
    return SerialExecutor() if jobs == 1 else ProcessPool(jobs)


# -- Ray ------------------------------------------------------------------------------------


class RayExecutor(Executor):
    """Ray tasks asking for ``cpus_per_task`` CPUs each, as ``concurrent.futures`` futures.

    Ray pickles the evaluator and the design to its workers, which import rgdsl from their
    own environment: on a cluster, install the same rgdsl on every node. Tasks are submitted
    with ``max_retries=0``: a task whose worker or node dies fails with :class:`WorkerDied`,
    and the driver decides whether to run it again, so every executor retries the same way.
    """

    def __init__(self, jobs: int, *, cpus_per_task: int = 1) -> None:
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
                ray.init(
                    num_cpus=jobs * cpus_per_task, include_dashboard=False, logging_level="warning"
                )
            self._started = True
        self._died = _ray_death_errors(ray)
        self._remote = ray.remote(num_cpus=cpus_per_task, max_retries=0)(_call)
        self._refs: dict[Future, Any] = {}  # unfinished tasks, for abort and cancel_futures

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future:
        ref = self._remote.remote(fn, args, kwargs)
        outer: Future = Future()
        outer.set_running_or_notify_cancel()
        self._refs[outer] = ref
        ref.future().add_done_callback(lambda inner: self._settle(outer, inner))
        return outer

    def _settle(self, outer: Future, inner: Future) -> None:
        # drop the ref once done: a held ref pins its result in Ray's object store all search
        self._refs.pop(outer, None)
        if outer.done():
            return  # aborted
        err = inner.exception()
        if err is None:
            outer.set_result(inner.result())
        elif isinstance(err, self._died):
            outer.set_exception(WorkerDied(f"{type(err).__name__}: {_first_line(err)}"))
        else:
            outer.set_exception(err)

    def abort(self, future: Future) -> None:
        """Stop ``future``'s task: Ray kills the worker process running it."""
        ref = self._refs.pop(future, None)
        if ref is not None:
            self._ray.cancel(ref, force=True)

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        if cancel_futures:
            for ref in list(self._refs.values()):
                self._ray.cancel(ref, force=True)
        self._refs.clear()
        if self._started:
            self._ray.shutdown()
            self._started = False


def _ray_death_errors(ray: Any) -> tuple[type[BaseException], ...]:
    """Ray's exceptions for a task that lost its worker, node or object (not the task's own
    exceptions, which come as RayTaskError)."""
    exc = ray.exceptions
    names = (
        "WorkerCrashedError",
        "NodeDiedError",
        "LocalRayletDiedError",
        "ObjectLostError",
        "OwnerDiedError",
        "ObjectReconstructionFailedError",
        "OutOfMemoryError",
        "TaskCancelledError",
    )
    return tuple(getattr(exc, n) for n in names if hasattr(exc, n))


def _first_line(err: BaseException) -> str:
    text = str(err).strip().splitlines()
    return text[0] if text else ""


def _call(fn: Callable[..., Any], args: tuple[Any, ...], kwargs: dict[str, Any]) -> Any:
    return fn(*args, **kwargs)


def ray_executor(jobs: int, *, cpus_per_task: int = 1) -> Executor:
    """Ray tasks (see :class:`RayExecutor`)."""
    return RayExecutor(jobs, cpus_per_task=cpus_per_task)


# -- plug-ins -------------------------------------------------------------------------------


def available_executors() -> list[str]:
    """Names of the installed executor plug-ins (nothing is imported)."""
    from rgdsl.plugins import available

    return sorted(available(GROUP))


def get_executor(name: str) -> ExecutorFactory:
    """The executor factory registered as ``name``; PluginError listing the installed ones."""
    from rgdsl.plugins import load

    return load(GROUP, name)


def make_executor(name: str, jobs: int, *, cpus_per_task: int = 1) -> Executor:
    """Plug-in ``name`` for ``jobs`` evaluations of ``cpus_per_task`` cores each (a factory
    that predates ``cpus_per_task`` is called with ``jobs`` alone)."""
    factory = get_executor(name)
    try:
        takes_cpus = "cpus_per_task" in inspect.signature(factory).parameters
    except (TypeError, ValueError):
        takes_cpus = False
    return factory(jobs, cpus_per_task=cpus_per_task) if takes_cpus else factory(jobs)
