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
import os
import time
from abc import ABC, abstractmethod
from collections.abc import Callable, Mapping
from concurrent.futures import Executor, Future, as_completed
from dataclasses import asdict, dataclass, field, fields
from typing import Any, ClassVar

import numpy as np

from rgdsl.diag import ConfigError, StoreError
from rgdsl.search.checkpoint import CheckpointError
from rgdsl.search.executors import process_executor
from rgdsl.search.space import DesignSpace, DesignState
from rgdsl.store import Checkpoint, EvaluationRecord, Store, TrainingRecord

__all__ = [
    "Evaluator",
    "Outcome",
    "Progress",
    "Proposal",
    "SearchBackend",
    "SearchSummary",
    "eval_seed",
    "run_search",
]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Outcome:
    """An evaluation's result: ``reward`` (``None`` = invalid design) and why it is invalid."""

    reward: float | None
    reason: str = ""

    @property
    def valid(self) -> bool:
        return self.reward is not None


Evaluator = Callable[[DesignState, int], Outcome]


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
) -> SearchSummary:
    """Run ``backend`` until it has done ``iterations`` iterations (see the module docstring).

    ``store`` must be opened for writing and describe this search (see
    :meth:`Store.open_or_create`); its batch size must equal ``workers``. On
    ``KeyboardInterrupt`` the finished evaluations are already committed; pending ones are
    cancelled and the interrupt propagates, and running again with the same store resumes.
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
    driver = _Driver(backend, space, evaluate, store, seed=seed, batch=workers)
    own_executor = executor is None
    if executor is None:
        executor = process_executor(workers)
    start = time.perf_counter()
    batches = 0
    try:
        while backend.iterations_done < iterations:
            proposals = driver.propose_batch(
                max(1, min(workers, iterations - backend.iterations_done))
            )
            if not proposals:
                driver.exhausted = True
                break
            driver.evaluate_batch(proposals, executor)
            batches += 1
            if batches % checkpoint_every == 0:
                driver.checkpoint()
            if progress is not None:
                progress(driver.progress(iterations, time.perf_counter() - start))
        if batches % checkpoint_every != 0:
            driver.checkpoint()
    except BaseException:
        if own_executor:
            executor.shutdown(wait=False, cancel_futures=True)
        raise
    if own_executor:
        executor.shutdown()
    return driver.summary()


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
    ) -> None:
        self.backend, self.space, self.evaluate, self.store = backend, space, evaluate, store
        self.seed, self.batch = seed, batch
        self.next_index = 0
        self.simulated = 0
        self.exhausted = False
        self.best: tuple[float, tuple[int, ...]] | None = None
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
                self._note_best(rec.reward, rec.rule_indices)
        self.recorded = {r.eval_index: r for r in store.iter_evaluations(start=self.next_index)}

    def _note_best(self, reward: float | None, rules: tuple[int, ...]) -> None:
        if reward is not None and (self.best is None or reward > self.best[0]):
            self.best = (reward, tuple(rules))

    def propose_batch(self, n: int) -> list[Proposal]:
        out = []
        for _ in range(n):
            p = self.backend.propose()
            if p is None:
                break
            out.append(p)
        return out

    def evaluate_batch(self, proposals: list[Proposal], executor: Executor) -> None:
        outcomes: dict[int, Outcome] = {}
        futures: dict[Future, tuple[int, Proposal, int]] = {}
        for k, prop in enumerate(proposals):
            index = self.next_index + k
            seed = eval_seed(self.seed, index)
            outcome = self._from_store(index, prop, seed)
            if outcome is not None:
                outcomes[index] = outcome
                continue
            fut = executor.submit(_run_one, self.evaluate, prop.state, seed)
            futures[fut] = (index, prop, seed)
        for fut in as_completed(futures):  # commit each the moment it finishes
            index, prop, seed = futures[fut]
            outcome, wall, worker = fut.result()
            self.simulated += 1
            self._record(index, prop, seed, outcome, wall=wall, worker=worker)
            outcomes[index] = outcome
        for k, prop in enumerate(proposals):
            index = self.next_index + k
            self._note_best(outcomes[index].reward, prop.state.rules)
            training = self.backend.observe(prop, outcomes[index])
            if training is not None:
                self.store.add_training(training)
        self.next_index += len(proposals)

    def _from_store(self, index: int, prop: Proposal, seed: int) -> Outcome | None:
        """The stored outcome for evaluation ``index`` (replay) or an identical earlier one."""
        rec = self.recorded.pop(index, None)
        if rec is not None:
            if rec.design_hash != prop.state.key:
                raise StoreError(
                    f"{self.store.path}: replay diverged at evaluation {index}: the store has "
                    f"design {list(rec.rule_indices)}, the backend proposed "
                    f"{list(prop.state.rules)}. The store was written by a different version "
                    f"or configuration; start a new --store."
                )
            return Outcome(rec.reward, rec.reason)
        cached = self.store.find_cached(prop.state.key, seed)
        if cached is None:
            return None
        outcome = Outcome(cached.reward, cached.reason)
        self._record(
            index, prop, seed, outcome, wall=0.0, worker="store", reused_from=cached.eval_index
        )
        return outcome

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
    ) -> None:
        names = self.space.rule_names
        self.store.add_evaluation(
            EvaluationRecord(
                eval_index=index,
                iteration=prop.iteration,
                design_hash=prop.state.key,
                rule_names=tuple(names[i] for i in prop.state.rules),
                rule_indices=prop.state.rules,
                reward=outcome.reward,
                reason=outcome.reason,
                eval_seed=seed,
                wall_time=wall,
                worker=worker,
                reused_from=reused_from,
                info={k: v for k, v in prop.info.items() if not k.startswith("_")},
            )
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
