"""A design search as one job: what it searches, how it evaluates, where it stores, how it resumes.

:func:`prepare_search` turns a :class:`SearchRequest` (plain values, as a script or ``rgc
search`` gives them) into a :class:`SearchJob`: the compiled grammar and its design space, the
backend with its config, the :class:`~rgdsl.app.evaluator.SimEvaluator` and the
:class:`~rgdsl.store.SearchMeta` that a results store records as the search's identity.
:meth:`SearchJob.run` opens (or resumes) the store, starts the executor and runs
:func:`rgdsl.search.run_search`. Nothing is simulated before the store exists.

Two policies live here because they decide which stored results a run may reuse:

- GHS's ε schedule spans the run: its ``num_iterations`` (the paper's N, the total number of
  iterations) is the request's ``iterations`` unless the backend options set it, and a store
  being resumed keeps the length it started with, so a larger ``iterations`` continues the
  same search instead of being refused as another one (:func:`backend_settings`). A resumed
  store likewise keeps its network's numerics (GHS's ``dtype``) unless the options set them,
  so a store started when float64 was the default resumes in float64.
- MuJoCo threads per evaluation: ``jobs`` evaluations at once may never need more cores than
  this machine has; on Ray each task asks the scheduler for its threads' CPUs
  (:func:`threads_per_evaluation`). Threads do not change results, so they are no part of the
  identity.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, fields
from datetime import UTC, datetime
from pathlib import Path
from typing import TYPE_CHECKING, Any

from rgdsl.app.evaluator import SimEvaluator
from rgdsl.app.execution import cores, search_executor, threads_per_evaluation
from rgdsl.app.grammars import load_grammar_arg
from rgdsl.app.multi_terrain import as_recorded, search_evaluator
from rgdsl.app.screening import Screening

if TYPE_CHECKING:
    from rgdsl.derive.grammar import Grammar
    from rgdsl.search import GrammarSpace, Progress, SearchBackend, SearchSummary
    from rgdsl.search.objectives import MultiTerrainEvaluator
    from rgdsl.store import SearchMeta

__all__ = [
    "SearchJob",
    "SearchRequest",
    "SearchRun",
    "backend_settings",
    "cores",
    "default_store_path",
    "prepare_search",
    "search_executor",
    "threads_per_evaluation",
]


@dataclass(frozen=True)
class SearchRequest:
    """Everything that defines a search run, as plain values.

    ``options`` are typed backend settings (see :func:`rgdsl.app.assignments.typed_assignments`
    for text); ``overrides`` are MPPI fields as text or values, recorded as given.
    ``store_path`` ``None`` names a new store after the backend and the time.
    """

    grammar: str
    iterations: int
    #: one terrain, or several separated by commas (every design is evaluated on each and
    #: scored by ``combine``, see :mod:`rgdsl.app.multi_terrain`)
    terrain: str = "flat"
    #: ``mean``, ``min`` or ``weighted:W1,W2,...`` for several terrains (default ``mean``)
    combine: str | None = None
    backend: str = "ghs"
    seed: int = 0
    jobs: int = 1
    profile: str = "paper"
    overrides: Mapping[str, Any] = field(default_factory=dict)
    actuator: str = "bullet"
    #: contact model: a name in ``rgdsl.mjcf.CONTACT_MODELS`` (part of the store's identity)
    contact: str = "mujoco"
    options: Mapping[str, Any] = field(default_factory=dict)
    depth: int = 40
    store_path: Path | None = None
    checkpoint_every: int | None = None
    executor: str = "process"
    threads: int | None = None
    retries: int = 2
    eval_timeout: float | None = None
    asynchronous: bool = False
    #: screen every design cheaply and confirm promising ones at ``profile``
    #: (:mod:`rgdsl.app.screening`); part of the store's evaluator identity
    screening: Screening | None = None


@dataclass(frozen=True)
class SearchRun:
    """What one :meth:`SearchJob.run` did: the driver's summary and whether it resumed."""

    summary: SearchSummary
    resumed: bool
    store_path: Path


@dataclass(frozen=True)
class SearchJob:
    """A prepared search: built, checked, not started (see :func:`prepare_search`)."""

    request: SearchRequest
    grammar: Grammar
    space: GrammarSpace
    backend: SearchBackend
    #: a SimEvaluator, or a MultiTerrainEvaluator of one per terrain
    evaluator: SimEvaluator | MultiTerrainEvaluator
    meta: SearchMeta
    store_path: Path
    checkpoint_every: int
    #: MuJoCo threads per evaluation
    threads: int = 1

    @property
    def backend_name(self) -> str:
        return self.request.backend

    def run(
        self,
        progress: Callable[[Progress], None] | None = None,
        *,
        on_open: Callable[[bool], None] | None = None,
    ) -> SearchRun:
        """Open (or resume) the store and search until ``request.iterations`` are done.

        ``on_open(resumed)`` is called once the store is open, before the first evaluation.
        Every finished evaluation is committed as it arrives; on KeyboardInterrupt the
        pending ones are cancelled and the interrupt propagates (the same job resumes).
        """
        from rgdsl.search import FaultPolicy, run_search
        from rgdsl.store import Store

        r = self.request
        pool = search_executor(r.executor, r.jobs, self.threads, r.eval_timeout)
        try:
            store, resumed = Store.open_or_create(self.store_path, self.meta)
        except BaseException:
            pool.shutdown(wait=False, cancel_futures=True)
            raise
        try:
            with store:
                if on_open is not None:
                    on_open(resumed)
                summary = run_search(
                    self.backend,
                    self.space,
                    self.evaluator,
                    store,
                    iterations=r.iterations,
                    seed=r.seed,
                    progress=progress,
                    workers=r.jobs,
                    checkpoint_every=self.checkpoint_every,
                    executor=pool,
                    faults=FaultPolicy(retries=r.retries, eval_timeout=r.eval_timeout),
                    asynchronous=r.asynchronous,
                )
        finally:
            pool.shutdown(wait=False, cancel_futures=True)
        return SearchRun(summary, resumed, self.store_path)


def prepare_search(request: SearchRequest) -> SearchJob:
    """The job ``request`` describes; ConfigError (or the stage's own error) for bad input.

    Builds everything a store's identity needs, and checks the thread budget, before any
    design is simulated.
    """
    from rgdsl.search import GrammarSpace, get_backend
    from rgdsl.search.objectives import parse_terrains
    from rgdsl.store import SearchMeta

    r = request
    cls = get_backend(r.backend)
    stored = _stored_meta(r.store_path)  # read once: the backend settings and the identity
    started = {} if stored is None else dict(stored.search_config)
    values = _with_kept(cls.Config, dict(r.options), r.iterations, started)
    config = cls.config_from_dict(values)
    grammar = load_grammar_arg(r.grammar)
    space = GrammarSpace(grammar, max_depth=r.depth)
    nthread = threads_per_evaluation(r.executor, r.jobs, r.threads)
    evaluator = search_evaluator(
        r.terrain,
        r.combine,
        r.profile,
        r.overrides,
        nthread=nthread,
        actuator=r.actuator,
        screening=r.screening,
        contact=r.contact,
    )
    evaluator, identity = (
        (evaluator, evaluator.identity()) if stored is None else as_recorded(evaluator, stored)
    )
    backend = cls(space, config, seed=r.seed)
    meta = SearchMeta(
        grammar_name=grammar.name,
        grammar_hash=grammar.content_hash,
        grammar_text=grammar.source_text or "",
        terrain=",".join(parse_terrains(r.terrain)),
        evaluator_config=identity,
        search_config={
            **backend.config_dict(),
            "max_depth": r.depth,
            **({"schedule": "async"} if r.asynchronous else {}),
        },
        backend=r.backend,
        seed=r.seed,
        batch=r.jobs,
        rgdsl_version=_version(),
    )
    return SearchJob(
        request=r,
        grammar=grammar,
        space=space,
        backend=backend,
        evaluator=evaluator,
        meta=meta,
        store_path=r.store_path or default_store_path(r.backend),
        checkpoint_every=r.checkpoint_every or cls.default_checkpoint_every,
        threads=nthread,
    )


def default_store_path(backend: str) -> Path:
    """``search-BACKEND-YYYYmmdd-HHMMSS.sqlite`` in the working directory (UTC)."""
    stamp = datetime.now(UTC).strftime("%Y%m%d-%H%M%S")
    return Path(f"search-{backend}-{stamp}.sqlite")


#: backend settings a resumed store keeps when the request leaves them unset, with the type
#: each must have in the store: the ε schedule's length (it spans the run) and the network's
#: numerics (a new search's default may change; a running search's may not)
KEPT_ON_RESUME: dict[str, type] = {"num_iterations": int, "dtype": str}


def backend_settings(
    config_type: type, values: dict[str, Any], iterations: int, store_path: Path | None
) -> dict[str, Any]:
    """The backend settings a run uses: ``values``, plus each :data:`KEPT_ON_RESUME` setting
    the config has and ``values`` leaves unset, taken from the store at ``store_path`` when
    there is one. Without a store, ``num_iterations`` (GHS's ε schedule, the paper's N) is
    the run's ``iterations`` and the rest keep their config defaults. So a larger
    ``iterations`` continues the same search, and a store keeps the numerics it was started
    with; a backend without these fields is left alone.

    Examples
    --------
    >>> from rgdsl.search.ghs import GHSConfig
    >>> backend_settings(GHSConfig, {"lr": 0.001}, 150, None)
    {'lr': 0.001, 'num_iterations': 150}
    """
    meta = _stored_meta(store_path)
    started = {} if meta is None else dict(meta.search_config)
    return _with_kept(config_type, values, iterations, started)


def _with_kept(
    config_type: type, values: dict[str, Any], iterations: int, started: Mapping[str, Any]
) -> dict[str, Any]:
    """:func:`backend_settings` given the store's recorded backend settings ``started``."""
    names = {f.name for f in fields(config_type)}
    unset = [k for k in KEPT_ON_RESUME if k in names and k not in values]
    if not unset:
        return values
    out = dict(values)
    for key in unset:
        value = started.get(key)
        if isinstance(value, KEPT_ON_RESUME[key]) and not isinstance(value, bool):
            out[key] = value
        elif key == "num_iterations":
            out[key] = iterations
    return out


def _stored_meta(store_path: Path | None) -> SearchMeta | None:
    """The identity of the store at ``store_path`` (``None``: no store, or one that cannot be
    read, which Store.open_or_create then reports)."""
    if store_path is None or not Path(store_path).exists():
        return None
    from rgdsl.diag import StoreError
    from rgdsl.store import Store

    try:
        with Store.open(store_path) as old:
            return old.meta
    except StoreError:
        return None


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("rgdsl")
    except PackageNotFoundError:  # pragma: no cover - running from a bare checkout
        return ""
