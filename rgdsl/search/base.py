"""The search protocol and the driver that runs a backend against an evaluator and a store.

A backend (:class:`SearchBackend`) is seeded and deterministic: it *proposes* complete designs
(:class:`Proposal`), is told each one's :class:`Outcome`, and can save and restore its whole
state as a data-only checkpoint (:mod:`rgdsl.search.checkpoint`). :func:`run_search` drives it:

- evaluation ``i`` (0, 1, ... in proposal order) gets the seed :func:`eval_seed` ``(seed, i)``;
- each finished evaluation is committed to the store at once (in completion order);
- outcomes are given back to the backend in proposal order, a batch of ``batch`` proposals at
  a time, so the run is the same for any completion order;
- the backend is checkpointed after every ``checkpoint_every`` batches.

Resuming restores the last checkpoint and replays from there: the backend proposes again, and
every evaluation already in the store is served from it (its design hash is checked against
the proposal) instead of being simulated. So a SIGKILL at any moment loses no finished
evaluation and never repeats one. A design evaluated before with the same seed is reused too.

The evaluator is any callable ``evaluate(state, seed) -> Outcome``; search never imports the
simulator (the CLI supplies it), so backends are tested with a toy reward.
"""

from __future__ import annotations

import hashlib
import logging
import math
import os
import time
from abc import ABC, abstractmethod
from collections import deque
from collections.abc import Callable, Mapping
from concurrent.futures import (
    FIRST_COMPLETED,
    Executor,
    Future,
    ProcessPoolExecutor,
    wait,
)
from concurrent.futures.process import BrokenProcessPool
from dataclasses import asdict, dataclass, field, fields
from typing import Any, ClassVar

import numpy as np

from rgdsl.diag import ConfigError, StoreError
from rgdsl.search.checkpoint import CheckpointError
from rgdsl.search.executors import SerialExecutor, WorkerDied, process_executor
from rgdsl.search.space import DesignSpace, DesignState
from rgdsl.store import Checkpoint, EvaluationRecord, Store, TerrainResult, TrainingRecord
from rgdsl.store.records import FIDELITIES

__all__ = [
    "FIDELITIES",
    "Evaluator",
    "FaultPolicy",
    "Outcome",
    "Progress",
    "Proposal",
    "SearchBackend",
    "SearchSummary",
    "TerrainOutcome",
    "eval_seed",
    "run_search",
]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class TerrainOutcome:
    """One terrain's part of a multi-terrain evaluation (see :mod:`rgdsl.search.objectives`):
    the terrain's label, its evaluator key, and its own result."""

    terrain: str
    evaluator: str
    reward: float | None
    reason: str = ""
    wall_time: float = 0.0


@dataclass(frozen=True)
class Outcome:
    """An evaluation's result: ``reward`` (``None`` = invalid design) and why it is invalid.

    A multi-terrain evaluation's ``reward`` is the combination the backend learns from, and
    ``parts`` its per-terrain results, each stored under its own evaluator identity.

    A screening evaluator (``rgdsl.app.screening``) also says which fidelity ``reward`` is:
    ``"full"`` (a full evaluation: the design's score) or ``"screen"`` (only the cheap one,
    which found the design not worth a full one; the backend still learns from it, the store
    keeps it apart from scores). ``screen_reward`` is the screening score (``None`` without
    screening) and ``stopped_at`` the control step an early stop ended it at.
    """

    reward: float | None
    reason: str = ""
    parts: tuple[TerrainOutcome, ...] = ()
    fidelity: str = "full"
    screen_reward: float | None = None
    stopped_at: int | None = None

    @property
    def valid(self) -> bool:
        return self.reward is not None

    @property
    def score(self) -> float | None:
        """The design's score: ``reward`` at full fidelity, else ``None`` (screened out)."""
        return self.reward if self.fidelity == "full" else None

    @classmethod
    def of_record(cls, rec: EvaluationRecord) -> Outcome:
        """The outcome a stored evaluation was (what the backend learned from it): a screened
        out design's screening score, else its reward."""
        reward = rec.reward if rec.fidelity == "full" else rec.screen_reward
        return cls(reward, rec.reason, (), rec.fidelity, rec.screen_reward, rec.stopped_at)


Evaluator = Callable[[DesignState, int], Outcome]
"""An evaluator may also have ``against(best_screen) -> Evaluator``: the driver then submits
each evaluation to ``evaluate.against(b)``, ``b`` the best screening score the backend has
been told of so far (``None`` before any), so a screening evaluator can judge a design by the
search's best (see :mod:`rgdsl.app.screening`)."""


@dataclass(frozen=True)
class Proposal:
    """A complete design a backend wants evaluated.

    ``iteration`` is the backend iteration it belongs to; ``info`` is backend data kept with
    the result (GHS: ε and the predicted value) and private bookkeeping under ``_`` keys.
    """

    state: DesignState
    iteration: int
    info: dict[str, Any] = field(default_factory=dict)


class SearchBackend(ABC):
    """Base class of search backends (registered in the ``rgdsl.search_backends`` group).

    Subclasses set ``name`` and ``Config`` (a frozen dataclass with the paper's defaults) and
    implement :meth:`propose`, :meth:`observe`, :meth:`get_state` and :meth:`set_state`.
    """

    name: ClassVar[str]
    Config: ClassVar[type]
    #: checkpoint interval (batches) the CLI uses unless told otherwise
    default_checkpoint_every: ClassVar[int] = 1

    def __init__(self, space: DesignSpace, config: Any = None, *, seed: int = 0) -> None:
        self.space = space
        self.config = config if config is not None else self.Config()
        self.seed = seed
        self.rng = np.random.default_rng(seed)
        self.iterations_done = 0

    @classmethod
    def config_from_dict(cls, values: Mapping[str, Any]) -> Any:
        """Build a ``Config`` from a dict, with a ConfigError naming unknown keys."""
        known = {f.name for f in fields(cls.Config)}
        unknown = sorted(set(values) - known)
        if unknown:
            raise ConfigError(
                f"unknown {cls.name} setting(s) {', '.join(map(repr, unknown))}. "
                f"Available: {', '.join(sorted(known))}"
            )
        return cls.Config(**values)

    def config_dict(self) -> dict[str, Any]:
        return asdict(self.config)

    @abstractmethod
    def propose(self) -> Proposal | None:
        """The next design to evaluate, or ``None`` when the space is exhausted."""

    @abstractmethod
    def observe(self, proposal: Proposal, outcome: Outcome) -> TrainingRecord | None:
        """Learn from one outcome; GHS returns its learning-phase record."""

    @abstractmethod
    def get_state(self) -> dict[str, Any]:
        """Everything needed to continue exactly, as JSON data (dicts, lists, strings,
        numbers, booleans, None; arrays via :func:`rgdsl.search.checkpoint.encode_array`):
        a store may come from anyone, so restoring it must never run code."""

    @abstractmethod
    def set_state(self, state: dict[str, Any]) -> None:
        """Restore what :meth:`get_state` returned, checking every type, shape and range (the
        ``as_*`` helpers of :mod:`rgdsl.search.checkpoint` raise a CheckpointError saying
        where the problem is)."""

    def checkpoint(self) -> bytes:
        """The backend's whole state as a versioned JSON checkpoint (no pickle)."""
        from rgdsl.search import checkpoint

        return checkpoint.dump(self.name, self.iterations_done, self.rng, self.get_state())

    def restore(self, blob: bytes) -> None:
        """Continue from :meth:`checkpoint`'s blob; CheckpointError if it is not a valid one."""
        from rgdsl.search import checkpoint

        data = checkpoint.load(blob, self.name)
        checkpoint.restore_rng(self.rng, data["rng"])
        self.set_state(data["state"])
        self.iterations_done = data["iterations_done"]

    def metrics(self) -> dict[str, float]:
        """Live figures for the progress display (GHS: the current ε)."""
        return {}

    def plan(self, workers: int) -> None:
        """Told by the driver before it starts: ``workers`` evaluations are kept in flight
        (``-j``). A backend that designs several proposals more cheaply together than one at a
        time (GHS) can size its design and learning phases by it; by default it changes
        nothing."""
        return None

    def can_propose(self, iterations: int, in_flight: int) -> bool:
        """Whether another proposal may go out while ``in_flight`` are unanswered, in a run
        of ``iterations`` iterations. By default each proposal may end an iteration, so no
        more go out than there are iterations left; a backend whose iterations take several
        evaluations can say more."""
        return self.iterations_done + in_flight < iterations


def _unusable_checkpoint(path: object, next_index: int, err: CheckpointError) -> str:
    return (
        f"{path}: its checkpoint (before evaluation {next_index}) cannot be restored: {err}. "
        f"The store's evaluations are intact (rgc results, rgc best and rgc plot read them). "
        f"To continue, start a new search with a different --store, or delete the store's "
        f"checkpoints (sqlite3 {path} 'DELETE FROM checkpoints') and resume: the search then "
        f"replays from its first evaluation, reusing every stored result."
    )


def eval_seed(seed: int, index: int) -> int:
    """The evaluator seed of evaluation ``index`` of a search seeded ``seed`` (31 bits).

    A fresh seed per evaluation, like the original's opt_seed, but derived, so a resumed search
    uses the same seeds.
    """
    digest = hashlib.sha256(f"rgdsl-eval:{seed}:{index}".encode()).digest()
    return int.from_bytes(digest[:4], "little") & 0x7FFFFFFF


@dataclass(frozen=True)
class Progress:
    """What the progress display shows after each batch."""

    iterations_done: int
    iterations: int
    evaluations: int
    simulated: int
    best_reward: float | None
    elapsed: float
    metrics: dict[str, float]


@dataclass(frozen=True)
class SearchSummary:
    iterations_done: int
    evaluations: int
    simulated: int
    best_reward: float | None
    best_rules: tuple[int, ...] | None
    exhausted: bool


def _run_one(evaluate: Evaluator, state: DesignState, seed: int) -> tuple[Outcome, float, str]:
    start = time.perf_counter()
    outcome = evaluate(state, seed)
    return outcome, time.perf_counter() - start, f"pid{os.getpid()}"


@dataclass(frozen=True)
class FaultPolicy:
    """What the driver does when an evaluation's worker fails it.

    ``retries``: how many more times an evaluation whose worker died (SIGKILL, out of
    memory, a segfault, a lost node) is run before it is recorded as failed, ``worker died:
    ...``. ``eval_timeout``: seconds an evaluation may take, counted from its submission
    (the driver never has more evaluations out than ``-j``), after which it is recorded as
    failed, ``timed out: ...``, and its worker is killed and replaced; ``None`` for no limit.
    A timed-out evaluation is not retried: it would most likely hang again. An invalid result
    (self-collision, an unstable simulation) is a result, never a fault.
    """

    retries: int = 2
    eval_timeout: float | None = None

    def __post_init__(self) -> None:
        if self.retries < 0:
            raise ConfigError(f"retries must be >= 0, not {self.retries}")
        if self.eval_timeout is not None and not self.eval_timeout > 0:
            raise ConfigError(f"the evaluation time limit must be > 0 s, not {self.eval_timeout}")


def run_search(
    backend: SearchBackend,
    space: DesignSpace,
    evaluate: Evaluator,
    store: Store,
    *,
    iterations: int,
    seed: int,
    progress: Callable[[Progress], None] | None = None,
    workers: int = 1,
    checkpoint_every: int = 1,
    executor: Executor | None = None,
    faults: FaultPolicy | None = None,
    asynchronous: bool = False,
) -> SearchSummary:
    """Run ``backend`` until it has done ``iterations`` iterations (see the module docstring).

    ``store`` must be opened for writing and describe this search (see
    :meth:`Store.open_or_create`); its batch size must equal ``workers``. ``workers``
    evaluations are kept in flight. In batch mode (the default) outcomes reach the backend
    in proposal order once the whole batch is back; with ``asynchronous`` each outcome
    reaches it as it arrives and a new proposal goes out at once, the arrival order being
    recorded so that a resume replays it. ``faults`` says what a worker's death or a hung
    evaluation does (:class:`FaultPolicy`). On ``KeyboardInterrupt`` the finished
    evaluations are already committed; pending ones are cancelled and the interrupt
    propagates, and running again with the same store resumes.
    """
    if iterations < 0 or workers < 1 or checkpoint_every < 1:
        raise ConfigError("iterations must be >= 0, workers and checkpoint_every >= 1")
    if store.meta.batch != workers:
        raise StoreError(
            f"{store.path}: the search was run with -j {store.meta.batch}; resume it with the "
            f"same -j (the batch size changes the proposal order)"
        )
    if store.meta.seed != seed or store.meta.backend != backend.name:
        raise StoreError(
            f"{store.path}: the store holds a {store.meta.backend!r} search with seed "
            f"{store.meta.seed}, not {backend.name!r} with seed {seed}"
        )
    driver = _Driver(
        backend,
        space,
        evaluate,
        store,
        seed=seed,
        batch=workers,
        faults=faults or FaultPolicy(),
        asynchronous=asynchronous,
    )
    driver.executor = executor if executor is not None else process_executor(workers)
    driver.own_executor = executor is None
    start = time.perf_counter()

    def report() -> None:
        if progress is not None:
            progress(driver.progress(iterations, time.perf_counter() - start))

    try:
        driver.run(iterations, checkpoint_every, report)
    except BaseException:
        if driver.own_executor:
            driver.executor.shutdown(wait=False, cancel_futures=True)
        raise
    if driver.own_executor:
        driver.executor.shutdown()
    return driver.summary()


#: asynchronous checkpoints come at least this many batches' worth of outcomes apart
ASYNC_MIN_CHECKPOINT = 10


@dataclass
class _Pending:
    """A proposal the backend has not been told the outcome of yet."""

    index: int
    prop: Proposal
    seed: int
    outcome: Outcome | None = None
    future: Future | None = None
    executor: Executor | None = None
    deadline: float = math.inf
    attempts: int = 0
    record: bool = True  # whether the outcome still has to be stored
    wall: float = 0.0
    worker: str = ""
    reused_from: int | None = None


class _Driver:
    """The state of one :func:`run_search` call (resume position, best so far, counters)."""

    def __init__(
        self,
        backend: SearchBackend,
        space: DesignSpace,
        evaluate: Evaluator,
        store: Store,
        *,
        seed: int,
        batch: int,
        faults: FaultPolicy | None = None,
        asynchronous: bool = False,
    ) -> None:
        self.backend, self.space, self.evaluate, self.store = backend, space, evaluate, store
        self.seed, self.batch = seed, batch
        self.faults = faults or FaultPolicy()
        self.asynchronous = asynchronous
        self.executor: Executor = SerialExecutor()
        self.own_executor = False
        self.pending: dict[int, _Pending] = {}  # proposed, outcome not yet observed
        self.running: dict[Future, _Pending] = {}  # out on the executor
        self.next_index = 0
        self.simulated = 0
        self.exhausted = False
        self.best: tuple[float, tuple[int, ...]] | None = None  # full-fidelity scores only
        self.best_screen: float | None = None  # the best screening score observed
        backend.plan(batch)
        ckpt = store.last_checkpoint()
        if ckpt is not None:
            if ckpt.backend != backend.name:
                raise StoreError(
                    f"{store.path}: its checkpoint is from backend {ckpt.backend!r}, "
                    f"not {backend.name!r}"
                )
            try:
                backend.restore(ckpt.state)
            except CheckpointError as err:
                raise StoreError(_unusable_checkpoint(store.path, ckpt.next_index, err)) from None
            self.next_index = ckpt.next_index
        for rec in store.iter_evaluations():
            if rec.eval_index < self.next_index:
                self._note_best(Outcome.of_record(rec), rec.rule_indices)
        self.recorded = {r.eval_index: r for r in store.iter_evaluations(start=self.next_index)}
        self.observed = self.next_index  # outcomes given to the backend (none is in flight
        # at a checkpoint, so that is every evaluation before it)
        self.replay = self._replay_order(asynchronous)

    def _replay_order(self, asynchronous: bool) -> deque[int]:
        """Asynchronously, the stored outcomes after the checkpoint in the order the backend
        saw them; a resume gives them back in that order, so it continues the same search."""
        ordered = [r for r in self.recorded.values() if "order" in r.info]
        if (asynchronous and len(ordered) != len(self.recorded)) or (ordered and not asynchronous):
            mode = "asynchronous" if not asynchronous else "batch"
            other = "batch" if not asynchronous else "asynchronous"
            raise StoreError(
                f"{self.store.path}: the search was run in {mode} mode; resume it in {mode} "
                f"mode, not {other} (the mode changes the order the backend learns in)"
            )
        return deque(r.eval_index for r in sorted(ordered, key=lambda r: r.info["order"]))

    def _note_best(self, outcome: Outcome, rules: tuple[int, ...]) -> None:
        reward, screen = outcome.score, outcome.screen_reward
        if reward is not None and (self.best is None or reward > self.best[0]):
            self.best = (reward, tuple(rules))
        if screen is not None and (self.best_screen is None or screen > self.best_screen):
            self.best_screen = screen

    # -- the event loop --------------------------------------------------------------------

    def run(self, iterations: int, checkpoint_every: int, report: Callable[[], None]) -> None:
        """Keep ``batch`` evaluations out until ``iterations`` are done (module docstring).

        A checkpoint is only taken with nothing in flight (it is the state *before*
        evaluation ``next_index``): after every ``checkpoint_every`` batches, or, in
        asynchronous mode, once ``max(checkpoint_every, ASYNC_MIN_CHECKPOINT) * batch``
        outcomes have arrived, when the driver stops proposing until the evaluations out have
        come back. Such a drain idles about half an evaluation per worker, so it costs about
        ``batch / (2 C + batch)`` of the workers' time for checkpoints every ``C`` outcomes
        (5 % at the floor of 10 batches); a resume replays at most ``C`` outcomes.
        """
        since = 0  # batches (or outcomes, asynchronously) since the last checkpoint
        draining = False
        due = (
            max(checkpoint_every, ASYNC_MIN_CHECKPOINT) * self.batch
            if self.asynchronous
            else checkpoint_every
        )
        while True:
            may_propose = not draining and (self.asynchronous or not self.pending)
            while may_propose and not self.exhausted and len(self.pending) < self.batch:
                if not self.backend.can_propose(iterations, len(self.pending)):
                    break
                prop = self.backend.propose()
                if prop is None:
                    self.exhausted = True
                    break
                self._start(prop)
            if not self.pending:
                if since:
                    self.checkpoint()
                    since = 0
                if draining:
                    draining = False
                    continue
                return
            if self.asynchronous:
                self._observe(self._next_outcome())
                since += 1
            else:
                self._finish_batch()
                since += 1
            if since >= due:
                if self.pending:
                    draining = True
                else:
                    self.checkpoint()
                    since = 0
            report()

    def _start(self, prop: Proposal) -> None:
        index = self.next_index
        self.next_index += 1
        p = _Pending(index, prop, eval_seed(self.seed, index))
        self.pending[index] = p
        rec = self.recorded.pop(index, None)
        if rec is not None:  # replay: this evaluation finished before
            if rec.design_hash != prop.state.key:
                raise StoreError(
                    f"{self.store.path}: replay diverged at evaluation {index}: the store has "
                    f"design {list(rec.rule_indices)}, the backend proposed "
                    f"{list(prop.state.rules)}. The store was written by a different version "
                    f"or configuration; start a new --store."
                )
            p.outcome, p.record = Outcome.of_record(rec), False
        elif not self.replay:
            self._launch(p)
        # else: it never finished; it is launched once the recorded outcomes are replayed

    def _launch(self, p: _Pending) -> None:
        cached = self.store.find_cached(p.prop.state.key, p.seed)
        if cached is not None:  # the same design with the same seed: reuse its result
            p.outcome = Outcome.of_record(cached)
            p.worker, p.reused_from = "store", cached.eval_index
            if not self.asynchronous:
                self._store(p)
            return
        self._submit(p)

    def _submit(self, p: _Pending) -> None:
        p.executor = self.executor
        against = getattr(self.evaluate, "against", None)
        evaluate = self.evaluate if against is None else against(self.best_screen)
        p.future = self.executor.submit(_run_one, evaluate, p.prop.state, p.seed)
        timeout = self.faults.eval_timeout
        # counted from the task's start where the executor says when that is (a new worker's
        # start-up is not the evaluation's time), else from now
        clocked = timeout is not None and not hasattr(self.executor, "started")
        p.deadline = time.monotonic() + timeout if clocked else math.inf
        self.running[p.future] = p

    def _finish_batch(self) -> None:
        """Wait for the whole batch, then give the backend its outcomes in proposal order."""
        while self.running:
            self._settle_some()
        for index in sorted(self.pending):
            self._observe(self.pending[index])

    def _next_outcome(self) -> _Pending:
        """The next outcome for the backend: the recorded order while replaying, then
        whichever evaluation finishes first (its position is recorded)."""
        if self.replay:
            index = self.replay.popleft()
            p = self.pending.get(index)
            if p is None or p.outcome is None:
                raise StoreError(
                    f"{self.store.path}: replay diverged: evaluation {index} came back "
                    f"{self.observed - self.next_index + len(self.pending)}th after the "
                    f"checkpoint, but the backend has not proposed it. The store was written by "
                    f"a different version or configuration; start a new --store."
                )
            if not self.replay:  # replayed: what never finished runs now
                for q in sorted(self.pending.values(), key=lambda q: q.index):
                    if q.outcome is None and q.future is None:
                        self._launch(q)
            return p
        while True:
            ready = [q for q in self.pending.values() if q.outcome is not None]
            if ready:
                return min(ready, key=lambda q: q.index)
            self._settle_some()

    def _settle_some(self) -> None:
        """Wait for at least one running evaluation to finish, fail or run out of time."""
        limit = self.faults.eval_timeout
        unstarted = False
        if limit is not None:
            for fut, p in self.running.items():
                started = getattr(p.executor, "started", None)
                if p.deadline == math.inf and started is not None:
                    at = started(fut)
                    if at is None:
                        unstarted = True
                    else:
                        p.deadline = at + limit
        deadline = min(p.deadline for p in self.running.values())
        timeout = None if deadline == math.inf else max(0.0, deadline - time.monotonic())
        if unstarted:  # look again soon for the moment it starts
            timeout = 0.2 if timeout is None else min(timeout, 0.2)
        done, _ = wait(list(self.running), timeout=timeout, return_when=FIRST_COMPLETED)
        for fut in sorted(done, key=lambda f: self.running[f].index):
            self._settle(self.running.pop(fut), fut)
        now = time.monotonic()
        for fut, p in list(self.running.items()):
            if p.deadline <= now:
                del self.running[fut]
                abort = getattr(p.executor, "abort", None)
                if abort is not None:
                    abort(fut)  # kills the worker; a new one takes its place
                else:
                    fut.cancel()
                log.warning("evaluation %d timed out after %g s", p.index, limit)
                self._finished(
                    p, Outcome(None, f"timed out: no result within {limit:g} s"), worker="timeout"
                )

    def _settle(self, p: _Pending, fut: Future) -> None:
        try:
            outcome, wall, worker = fut.result()
        except (WorkerDied, BrokenProcessPool) as err:
            if isinstance(err, BrokenProcessPool) and p.executor is self.executor:
                self._rebuild_pool()
            p.attempts += 1
            text = str(err) or type(err).__name__
            if p.attempts <= self.faults.retries:
                log.warning(
                    "evaluation %d: worker died (%s); running it again (%d of %d)",
                    p.index,
                    text,
                    p.attempts,
                    self.faults.retries,
                )
                self._submit(p)
                return
            reason = f"worker died: {text} ({p.attempts} attempts)"
            self._finished(p, Outcome(None, reason), worker="lost")
            return
        self.simulated += 1
        self._finished(p, outcome, wall=wall, worker=worker)

    def _rebuild_pool(self) -> None:
        """A ProcessPoolExecutor breaks for good when one of its workers dies: replace it
        (every evaluation it had out comes back BrokenProcessPool and runs again)."""
        old = self.executor
        workers = getattr(old, "_max_workers", self.batch)
        old.shutdown(wait=False, cancel_futures=True)
        self.executor = ProcessPoolExecutor(max_workers=workers)
        self.own_executor = True
        log.warning("the process pool broke (a worker died); started a new one")

    def _finished(self, p: _Pending, outcome: Outcome, *, wall: float = 0.0, worker: str) -> None:
        p.outcome, p.wall, p.worker = outcome, wall, worker
        if not self.asynchronous:
            self._store(p)  # committed the moment it finishes

    def _store(self, p: _Pending) -> None:
        assert p.outcome is not None
        order = {"order": self.observed} if self.asynchronous else {}
        self._record(
            p.index,
            p.prop,
            p.seed,
            p.outcome,
            wall=p.wall,
            worker=p.worker,
            reused_from=p.reused_from,
            extra=order,
            parts=p.outcome.parts,
        )
        p.record = False

    def _observe(self, p: _Pending) -> None:
        """Give the backend ``p``'s outcome (asynchronously: store it first, with its place
        in the order the backend saw outcomes, which a resume replays)."""
        assert p.outcome is not None
        if p.record:
            self._store(p)
        del self.pending[p.index]
        self.observed += 1
        self._note_best(p.outcome, p.prop.state.rules)
        training = self.backend.observe(p.prop, p.outcome)
        if training is not None:
            self.store.add_training(training)

    def _record(
        self,
        index: int,
        prop: Proposal,
        seed: int,
        outcome: Outcome,
        *,
        wall: float,
        worker: str,
        reused_from: int | None = None,
        extra: dict[str, Any] | None = None,
        parts: tuple[TerrainOutcome, ...] = (),
    ) -> None:
        names = self.space.rule_names
        terrains = tuple(
            TerrainResult(
                design_hash=prop.state.key,
                terrain=part.terrain,
                evaluator=part.evaluator,
                eval_seed=seed,
                reward=part.reward,
                reason=part.reason,
                eval_index=index,
                wall_time=part.wall_time,
                worker=worker,
            )
            for part in parts
        )
        self.store.add_evaluation(
            EvaluationRecord(
                eval_index=index,
                iteration=prop.iteration,
                design_hash=prop.state.key,
                rule_names=tuple(names[i] for i in prop.state.rules),
                rule_indices=prop.state.rules,
                reward=outcome.score,
                reason=outcome.reason,
                eval_seed=seed,
                wall_time=wall,
                worker=worker,
                reused_from=reused_from,
                info={
                    **{k: v for k, v in prop.info.items() if not k.startswith("_")},
                    **(extra or {}),
                },
                fidelity=outcome.fidelity,
                screen_reward=outcome.screen_reward,
                stopped_at=outcome.stopped_at,
            ),
            terrains,
        )

    def checkpoint(self) -> None:
        self.store.save_checkpoint(
            Checkpoint(
                self.next_index,
                self.backend.iterations_done,
                self.backend.name,
                self.backend.checkpoint(),
            )
        )

    def progress(self, iterations: int, elapsed: float) -> Progress:
        return Progress(
            iterations_done=self.backend.iterations_done,
            iterations=iterations,
            evaluations=self.next_index,
            simulated=self.simulated,
            best_reward=None if self.best is None else self.best[0],
            elapsed=elapsed,
            metrics=self.backend.metrics(),
        )

    def summary(self) -> SearchSummary:
        return SearchSummary(
            iterations_done=self.backend.iterations_done,
            evaluations=self.next_index,
            simulated=self.simulated,
            best_reward=None if self.best is None else self.best[0],
            best_rules=None if self.best is None else self.best[1],
            exhausted=self.exhausted,
        )
