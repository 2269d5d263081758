"""Several terrains in one job: the multi-terrain evaluator, and more terrains for a store.

:func:`search_evaluator` is what a search evaluates: one :class:`SimEvaluator` for a single
terrain (the identity every store before multi-terrain searches recorded, so they resume), or
a :class:`~rgdsl.search.objectives.MultiTerrainEvaluator` of one per terrain for
``flat,ridged``, scored by a combination (default ``mean``).

:func:`extend_store` (``rgc eval-store``) evaluates every design of a finished store on more
terrains, with the store's own evaluator settings (profile, ``--set`` overrides, actuator):
each distinct design once, at the seed of its first evaluation, each result committed as it
arrives under its terrain's single-terrain identity. A design that already has a result there
(an earlier run killed part-way, the search's own terrain) is skipped, so running it again
continues and adds nothing twice.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, wait
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from rgdsl.app.evaluator import SimEvaluator
from rgdsl.diag import ConfigError, StoreError

__all__ = [
    "ExtendProgress",
    "ExtendSummary",
    "Rescored",
    "as_recorded",
    "combined_records",
    "extend_store",
    "search_evaluator",
    "store_settings",
]


def search_evaluator(
    terrain: str,
    combine: str | None,
    profile: str,
    overrides: Mapping[str, Any],
    *,
    nthread: int | None,
    actuator: str,
    screening: Any = None,
    contact: str | dict[str, Any] = "mujoco",
) -> Any:
    """The evaluator of a search on ``terrain`` (``flat`` or ``flat,ridged,...``), screening
    its designs with ``screening`` (a :class:`~rgdsl.app.screening.Screening`, one terrain
    only) when given; ConfigError for settings that make no sense."""
    from rgdsl.search.objectives import (
        Combination,
        MultiTerrainEvaluator,
        TerrainEvaluator,
        parse_terrains,
    )

    terrains = parse_terrains(terrain)
    if len(terrains) == 1:
        if combine is not None:
            raise ConfigError(
                f"--combine {combine} needs several terrains to combine; give them as "
                f"--terrain {terrains[0]},ridged (or leave --combine out)."
            )
        sim = SimEvaluator(
            terrains[0],
            profile,
            dict(overrides),
            nthread=nthread,
            actuator=actuator,
            contact=contact,
            screening=screening,
        )
        sim.check()
        return sim
    if screening is not None:
        raise ConfigError(
            f"screening (--screen, --stop-after) works on one terrain; this search has "
            f"{len(terrains)} ({', '.join(terrains)}). Screen on one terrain, or search "
            f"without screening."
        )
    combination = Combination.parse(combine or "mean", terrains)
    parts = []
    for name in terrains:
        sim = SimEvaluator(
            name, profile, dict(overrides), nthread=nthread, actuator=actuator, contact=contact
        )
        parts.append(TerrainEvaluator(name, sim.identity(), sim))
    return MultiTerrainEvaluator(tuple(parts), combination)


def as_recorded(evaluator: Any, meta: Any) -> tuple[Any, dict[str, Any]]:
    """``evaluator`` and the identity a store with ``meta`` should see for it: its own, with
    each terrain's contact record in the store's spelling where both name one contact model
    (:func:`~rgdsl.mjcf.contact.same_contact`).

    Stores made while the contact record still listed MuJoCo's default softness describe the
    same physics as today's shorter record; without this a resume refused them as another
    evaluator. A multi-terrain evaluator's parts take their terrain's recorded identity too,
    since their results are stored under its key."""
    from rgdsl.search.objectives import MultiTerrainEvaluator

    try:
        recorded = dict(meta.terrain_evaluators())
    except ValueError:  # a damaged record: the store's own check reports it on open
        recorded = {}
    if isinstance(evaluator, MultiTerrainEvaluator):
        parts = tuple(
            replace(p, identity=_contact_as(p.identity, recorded.get(p.terrain)))
            for p in evaluator.parts
        )
        adopted = replace(evaluator, parts=parts)
        return adopted, adopted.identity()
    own = evaluator.identity()
    mine = recorded.get(meta.terrain) if len(recorded) == 1 else None
    return evaluator, _contact_as(own, mine)


def _contact_as(identity: dict[str, Any], recorded: Any) -> dict[str, Any]:
    from rgdsl.mjcf.contact import same_contact

    theirs = recorded.get("contact") if isinstance(recorded, dict) else None
    mine = identity.get("contact")
    if isinstance(theirs, dict) and isinstance(mine, dict) and same_contact(theirs, mine):
        return {**identity, "contact": theirs}
    return identity


@dataclass(frozen=True)
class StoreSettings:
    """The evaluator settings a store's results were made with (its first terrain's)."""

    profile: str
    overrides: dict[str, Any]
    actuator: str
    #: the recorded contact model (empty in stores made before it was recorded: the default)
    contact: dict[str, Any] = field(default_factory=dict)


def store_settings(meta: Any, where: str) -> StoreSettings:
    """Profile, overrides, actuator and contact models of ``meta``'s first terrain
    evaluator; ConfigError when the store does not record them (imported logs)."""
    _, identity = meta.terrain_evaluators()[0]
    profile = identity.get("profile")
    overrides = identity.get("overrides", {})
    actuator = identity.get("actuator", {})
    model = actuator.get("model") if isinstance(actuator, dict) else None
    if not isinstance(profile, str) or not isinstance(overrides, dict) or not model:
        raise ConfigError(
            f"{where}: the store does not record the evaluator settings its results were made "
            f"with (it holds imported logs?); give them: --profile P (and --set, --actuator)."
        )
    contact = identity.get("contact")
    return StoreSettings(profile, overrides, model, dict(contact or {}))


@dataclass(frozen=True)
class ExtendProgress:
    """After each result: how many of the run's evaluations are done, and of which terrain."""

    done: int
    total: int
    terrain: str
    elapsed: float


@dataclass(frozen=True)
class ExtendSummary:
    terrains: tuple[str, ...]
    designs: int
    evaluated: int  # simulated by this run
    skipped: int  # already in the store
    invalid: int  # of those simulated
    elapsed: float


def extend_store(
    store_path: str | Path,
    terrains: Sequence[str],
    *,
    profile: str | None = None,
    overrides: Mapping[str, Any] | None = None,
    actuator: str | None = None,
    contact: str | dict[str, Any] | None = None,
    jobs: int = 1,
    executor: str = "process",
    threads: int | None = None,
    retries: int = 2,
    progress: Callable[[ExtendProgress], None] | None = None,
) -> ExtendSummary:
    """Evaluate every design of the store at ``store_path`` on ``terrains`` (module
    docstring). Settings left ``None`` are the store's own. On KeyboardInterrupt the results
    so far are committed; running again continues."""
    from concurrent.futures.process import BrokenProcessPool

    from rgdsl.app.execution import search_executor, threads_per_evaluation
    from rgdsl.search import GrammarSpace, replay
    from rgdsl.search.executors import WorkerDied
    from rgdsl.store import Store, TerrainResult
    from rgdsl.store.grammar import grammar_of

    where = str(store_path)
    nthread = threads_per_evaluation(executor, jobs, threads)
    with Store.open(store_path, write=True) as store:
        meta = store.meta
        if profile is None or overrides is None or actuator is None or contact is None:
            own = store_settings(meta, where)
            profile = own.profile if profile is None else profile
            overrides = own.overrides if overrides is None else overrides
            actuator = own.actuator if actuator is None else actuator
            contact = own.contact if contact is None else contact
        evaluators = []
        known = {label: identity for label, _, identity in store.evaluators()}
        for name in terrains:
            sim = SimEvaluator(
                name,
                profile,
                dict(overrides),
                nthread=nthread,
                actuator=actuator,
                contact=contact,
            )
            key = store.register_evaluator(name, _contact_as(sim.identity(), known.get(name)))
            evaluators.append((name, key, sim))
        first: dict[str, Any] = {}
        for rec in store.iter_evaluations():
            first.setdefault(rec.design_hash, rec)
        tasks = [
            (rec, name, key, sim)
            for name, key, sim in evaluators
            for rec in first.values()
            if store.find_terrain_result(rec.design_hash, key, rec.eval_seed) is None
        ]
        skipped = len(first) * len(evaluators) - len(tasks)
        if not tasks:
            return ExtendSummary(tuple(terrains), len(first), 0, skipped, 0, 0.0)
        grammar = grammar_of(meta, where=where)
        depth = max(len(rec.rule_indices) for rec, *_ in tasks) + 1
        space = GrammarSpace(grammar, max_depth=depth)
        states: dict[str, Any] = {}
        for rec, *_ in tasks:
            if rec.design_hash not in states:
                states[rec.design_hash] = _state(space, rec, where, replay)
        pool = search_executor(executor, jobs, nthread, None)
        start = time.perf_counter()
        invalid = done = 0
        queue = list(reversed(tasks))
        running: dict[Any, tuple[Any, str, str, Any, int]] = {}
        try:
            while queue or running:
                while queue and len(running) < jobs:
                    rec, name, key, sim = queue.pop()
                    fut = pool.submit(_evaluate, sim, states[rec.design_hash], rec.eval_seed)
                    running[fut] = (rec, name, key, sim, 0)
                finished, _ = wait(list(running), return_when=FIRST_COMPLETED)
                for fut in finished:
                    rec, name, key, sim, attempts = running.pop(fut)
                    try:
                        reward, reason, wall, worker = fut.result()
                    except (WorkerDied, BrokenProcessPool) as err:  # run it again, then record
                        if isinstance(err, BrokenProcessPool):
                            raise StoreError(
                                f"{where}: the worker pool broke ({err}); the results so far "
                                f"are saved, run the same command again to continue."
                            ) from None
                        if attempts < retries:
                            again = pool.submit(
                                _evaluate, sim, states[rec.design_hash], rec.eval_seed
                            )
                            running[again] = (rec, name, key, sim, attempts + 1)
                            continue
                        reward, wall = None, 0.0
                        reason = (
                            f"worker died: {err or type(err).__name__} ({attempts + 1} attempts)"
                        )
                        worker = "lost"
                    store.add_terrain_result(
                        TerrainResult(
                            rec.design_hash,
                            name,
                            key,
                            rec.eval_seed,
                            reward,
                            reason,
                            None,
                            wall,
                            worker,
                        )
                    )
                    done += 1
                    invalid += reward is None
                    if progress is not None:
                        progress(
                            ExtendProgress(done, len(tasks), name, time.perf_counter() - start)
                        )
        finally:
            pool.shutdown(wait=False, cancel_futures=True)
        return ExtendSummary(
            tuple(terrains), len(first), done, skipped, invalid, time.perf_counter() - start
        )


def _state(space: Any, rec: Any, where: str, replay: Callable[..., Any]) -> Any:
    """The design state of a stored evaluation, replayed and checked against its hash."""
    from rgdsl.diag import DeriveError

    try:
        state = replay(space, rec.rule_indices)
    except DeriveError as err:
        raise StoreError(
            f"{where}: evaluation {rec.eval_index} does not replay in the store's grammar: "
            f"{err}. The store is damaged or was edited."
        ) from None
    if state.key != rec.design_hash:
        raise StoreError(
            f"{where}: evaluation {rec.eval_index}'s rules derive another design than the one "
            f"stored ({state.key[:12]} against {rec.design_hash[:12]}); the store is damaged "
            f"or was written with another grammar version."
        )
    return state


def _evaluate(sim: SimEvaluator, state: Any, seed: int) -> tuple[float | None, str, float, str]:
    """One terrain evaluation in a worker: reward, reason, seconds, worker name."""
    import os

    start = time.perf_counter()
    out = sim(state, seed)
    return out.reward, out.reason, time.perf_counter() - start, f"pid{os.getpid()}"


@dataclass(frozen=True)
class Rescored:
    """A store's evaluations under another combination: ``records`` carry the combined
    ``reward`` and ``reason``; ``parts[(eval_index, terrain)]`` is each terrain's reward."""

    terrains: tuple[str, ...]
    combine: str
    records: list[Any]
    parts: dict[tuple[int, str], float | None]


def combined_records(store: Any, combine: str, terrains: Sequence[str] | None = None) -> Rescored:
    """``store``'s evaluations re-scored by ``combine`` over ``terrains`` (default: every
    terrain the store has results for, the search's own first), from the stored per-terrain
    results, without simulating (see :func:`rgdsl.search.objectives.rescore`); the ranking of
    :mod:`rgdsl.app.ranking` applies to the records unchanged."""
    from dataclasses import replace

    from rgdsl.search.objectives import Combination, rescore

    names = tuple(terrains) if terrains is not None else tuple(t for t, _, _ in store.evaluators())
    if not names:
        raise StoreError(
            f"{store.path}: the store lists no terrain results (its evaluators table is empty), "
            f"so there is nothing to combine. Restore the file from a copy."
        )
    combination = Combination.parse(combine, names)
    records, parts = [], {}
    for rec, outcome in rescore(store, combination):
        records.append(replace(rec, reward=outcome.reward, reason=outcome.reason))
        for part in outcome.parts:
            parts[(rec.eval_index, part.terrain)] = part.reward
    return Rescored(names, combination.spec, records, parts)
