"""``rgc search``: search a grammar's design space for the best robot on a terrain.

Every evaluation is committed to a results store (``--store``, SQLite) the moment it finishes,
and the backend is checkpointed there, so Ctrl-C (or a crash, or SIGKILL) loses nothing:
running the same command again resumes where it stopped, without repeating an evaluation.
The evaluator is :func:`rgdsl.exec.evaluate` with the chosen MPPI profile; ``-j N`` runs N
evaluations at once in worker processes (each with ``cores // N`` MuJoCo threads); a worker
that dies is replaced and its evaluation run again (``--retries``), a hung one is stopped by
``--eval-timeout``, and ``--async`` proposes as each evaluation finishes.

GHS's ε schedule spans the run: its ``num_iterations`` (the paper's N, the total number of
iterations) is ``-n`` unless ``--option num_iterations=N`` says otherwise, and a resumed store
keeps the length it started with, so a larger ``-n`` continues the same search.
"""

from __future__ import annotations

import hashlib
import os
import sys
import time
from dataclasses import dataclass, field, fields
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import click
from rgdsl.cli.options import SEED, STEPS, WORKERS, actuator_option

from rgdsl.diag import ConfigError

DEFAULT_ALGOS = ("ghs", "mcts", "random")


@dataclass(frozen=True)
class SimEvaluator:
    """``evaluate(state, seed) -> Outcome`` over :func:`rgdsl.exec.evaluate` (picklable)."""

    terrain: str
    profile: str
    overrides: dict[str, str] = field(default_factory=dict)
    nthread: int | None = None
    #: actuator model (``rgdsl.mjcf.ActuatorConfig.model``); part of the store's identity
    actuator: str = "bullet"

    def __call__(self, state: Any, seed: int) -> Any:
        from rgdsl.exec import evaluate
        from rgdsl.search import Outcome

        result = evaluate(
            state.graph,
            terrain=self.terrain,
            profile=self.profile,
            overrides=self.overrides,
            seed=seed,
            nthread=self.nthread,
            actuator=self.actuator,
        )
        if not result.valid or result.reward is None:
            return Outcome(None, result.reason or "invalid")
        return Outcome(float(result.reward), "")

    def identity(self) -> dict[str, Any]:
        """What must match for stored results to be reused (threads do not change results)."""
        from rgdsl.exec.evaluate import resolve_config
        from rgdsl.mjcf.actuators import ActuatorConfig
        from rgdsl.mjcf.constants import CONE, NOSLIP_ITERATIONS
        from rgdsl.terrain import load_terrain

        terrain = load_terrain(self.terrain)
        config = resolve_config(self.profile, self.overrides, terrain=terrain).to_dict()
        config.pop("seed", None)
        config.pop("nthread", None)
        return {
            "evaluator": "rgdsl.exec.evaluate",
            "profile": self.profile,
            "overrides": self.overrides,
            "terrain_hash": _terrain_hash(self.terrain),
            "mppi": config,
            "actuator": ActuatorConfig.of(self.actuator).to_dict(),
            "contact": {"cone": CONE, "noslip_iterations": NOSLIP_ITERATIONS},
        }


def _terrain_hash(terrain: str) -> str:
    from rgdsl.resources import resolve

    try:
        return hashlib.sha256(resolve("terrains", terrain).read_bytes()).hexdigest()
    except (ConfigError, OSError):
        return ""


def parse_options(values: tuple[str, ...], config_type: type) -> dict[str, Any]:
    """``--option KEY=VALUE`` pairs as typed values for the backend's Config dataclass.

    Text is read as ``--set`` reads it (:func:`rgdsl.settings.parse_value`); the ranges are
    the Config's own, checked when it is built.
    """
    import typing

    from rgdsl.settings import parse_value

    kinds = typing.get_type_hints(config_type)
    names = [f.name for f in fields(config_type)]
    out: dict[str, Any] = {}
    for item in values:
        key, sep, text = item.partition("=")
        key = key.strip()
        if not sep or key not in names:
            raise ConfigError(
                f"--option {item}: expected KEY=VALUE with KEY one of {', '.join(names)}."
            )
        out[key] = parse_value(text, kinds[key], name=key, what="--option")
    return out


def _grammar(spec: str) -> Any:
    if spec.endswith(".dot"):
        from rgdsl.lang.dot_import import load_dot

        return load_dot(spec)
    from rgdsl.lang import load_grammar

    return load_grammar(spec)


def _version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("rgdsl")
    except PackageNotFoundError:  # pragma: no cover - running from a bare checkout
        return ""


@click.command("search")
@click.argument("grammar")
@click.option("--terrain", default="flat", show_default=True, help="Terrain name or file.")
@click.option(
    "--algo",
    type=click.Choice(DEFAULT_ALGOS),
    default="ghs",
    show_default=True,
    help="Search backend (any installed rgdsl.search_backends name also works via --backend).",
)
@click.option("--backend", "backend_name", default=None, help="A plug-in backend by name.")
@click.option(
    "-n",
    "--iterations",
    type=click.IntRange(min=1),
    required=True,
    help="Iterations to run (random/MCTS: valid results; GHS: evaluations).",
)
@click.option("--seed", type=SEED, default=0, show_default=True)
@click.option(
    "-j",
    "--jobs",
    type=WORKERS,
    default=1,
    show_default=True,
    help="Evaluations run in parallel (worker processes).",
)
@click.option(
    "--profile",
    type=click.Choice(["paper", "quick", "tiny"]),
    default="paper",
    show_default=True,
    help="MPPI profile of every evaluation.",
)
@click.option(
    "--set",
    "sets",
    multiple=True,
    metavar="FIELD=VALUE",
    help="Override an MPPI field (as rgc eval).",
)
@actuator_option
@click.option(
    "--option",
    "options",
    multiple=True,
    metavar="KEY=VALUE",
    help="Set a backend hyperparameter (e.g. max_tries=100).",
)
@click.option(
    "--depth",
    type=STEPS,
    default=40,
    show_default=True,
    help="At most this many rules per design (the original's -d).",
)
@click.option(
    "--store",
    "store_path",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Results store; resumed when it exists.",
)
@click.option(
    "--checkpoint-every",
    type=click.IntRange(min=1),
    default=None,
    help="Checkpoint the backend every K batches (default: per backend).",
)
@click.option(
    "--executor",
    default="process",
    show_default=True,
    help="Where evaluations run: an rgdsl.executors plug-in (process, ray, ...). "
    "With ray and RAY_ADDRESS set, evaluations go to that Ray cluster.",
)
@click.option(
    "--threads",
    type=click.IntRange(min=1),
    default=None,
    help="MuJoCo threads per evaluation (default: cores // -j locally, 1 on Ray); "
    "-j × --threads may not exceed this machine's cores with --executor process.",
)
@click.option(
    "--retries",
    type=click.IntRange(min=0),
    default=2,
    show_default=True,
    help="Run an evaluation whose worker died (killed, out of memory, segfault, lost node) "
    "again up to this many times before recording it as failed.",
)
@click.option(
    "--eval-timeout",
    type=click.FloatRange(min=0, min_open=True),
    default=None,
    metavar="SECONDS",
    help="Record an evaluation taking longer as failed (timed out) and replace its worker "
    "(default: no limit).",
)
@click.option(
    "--async",
    "asynchronous",
    is_flag=True,
    help="Propose a new design as soon as any evaluation finishes instead of waiting for "
    "the whole batch (keeps every worker busy; see docs/search.md on reproducibility).",
)
def search(
    grammar: str,
    terrain: str,
    algo: str,
    backend_name: str | None,
    iterations: int,
    seed: int,
    jobs: int,
    profile: str,
    sets: tuple[str, ...],
    actuator: str,
    options: tuple[str, ...],
    depth: int,
    store_path: Path | None,
    checkpoint_every: int | None,
    executor: str,
    threads: int | None,
    retries: int,
    eval_timeout: float | None,
    asynchronous: bool,
) -> None:
    """Search GRAMMAR's designs for the best robot on --terrain.

    Every evaluation is saved in --store the moment it finishes; run the same command again
    to resume after Ctrl-C or a crash.
    """
    from rgdsl.cli.paths import check_output

    from rgdsl.search import FaultPolicy, GrammarSpace, get_backend, run_search
    from rgdsl.store import SearchMeta, Store

    if store_path is not None:  # before anything is built or simulated
        check_output(store_path, "--store")
    name = backend_name or algo
    cls = get_backend(name)
    values = _run_length(cls, parse_options(options, cls.Config), iterations, store_path)
    config = cls.config_from_dict(values)
    g = _grammar(grammar)
    space = GrammarSpace(g, max_depth=depth)
    overrides = _parse_sets(sets)
    nthread = _threads_per_evaluation(executor, jobs, threads)
    evaluator = SimEvaluator(terrain, profile, overrides, nthread=nthread, actuator=actuator)
    backend = cls(space, config, seed=seed)
    meta = SearchMeta(
        grammar_name=g.name,
        grammar_hash=g.content_hash,
        grammar_text=g.source_text or "",
        terrain=terrain,
        evaluator_config=evaluator.identity(),
        search_config={
            **backend.config_dict(),
            "max_depth": depth,
            **({"schedule": "async"} if asynchronous else {}),
        },
        backend=name,
        seed=seed,
        batch=jobs,
        rgdsl_version=_version(),
    )
    if store_path is None:
        stamp = datetime.now(UTC).strftime("%Y%m%d-%H%M%S")
        store_path = Path(f"search-{name}-{stamp}.sqlite")
    pool = _executor(executor, jobs, nthread, eval_timeout)
    try:
        store, resumed = Store.open_or_create(store_path, meta)
    except BaseException:
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    verb = "resuming" if resumed else "starting"
    click.echo(
        f"{verb} {name} search of {g.name!r} on {terrain!r}; results in {store_path}", err=True
    )
    try:
        with store, _Display(iterations) as display:
            summary = run_search(
                backend,
                space,
                evaluator,
                store,
                iterations=iterations,
                seed=seed,
                progress=display.update,
                workers=jobs,
                checkpoint_every=checkpoint_every or cls.default_checkpoint_every,
                executor=pool,
                faults=FaultPolicy(retries=retries, eval_timeout=eval_timeout),
                asynchronous=asynchronous,
            )
    except KeyboardInterrupt:
        click.echo(
            f"\ninterrupted: every finished evaluation is saved in {store_path}. Resume with the "
            f"same command and --store {store_path}.",
            err=True,
        )
        sys.exit(130)
    finally:
        pool.shutdown(wait=False, cancel_futures=True)
    best = "none valid" if summary.best_reward is None else f"{summary.best_reward:.4f}"
    click.echo(
        f"{summary.iterations_done} iterations, {summary.evaluations} evaluations "
        f"({summary.simulated} simulated now); best reward {best}",
    )
    if summary.best_rules is not None:
        click.echo("best design: " + ", ".join(g.rule_names[i] for i in summary.best_rules))
    if summary.exhausted:
        click.echo("the design space is exhausted (no valid design left to propose)", err=True)
    click.echo(f"results: {store_path}  (rgc best {store_path}; rgc plot {store_path})")


def _run_length(
    cls: Any, values: dict[str, Any], iterations: int, store_path: Path | None
) -> dict[str, Any]:
    """Give a backend's ``num_iterations`` (GHS's ε schedule, the paper's N: the run's total
    iterations) the value ``-n`` unless ``--option`` sets it. A resumed store keeps the length
    it was started with, so a larger ``-n`` continues the same search."""
    if "num_iterations" in values or "num_iterations" not in {f.name for f in fields(cls.Config)}:
        return values
    if store_path is not None and store_path.exists():
        from rgdsl.diag import StoreError
        from rgdsl.store import Store

        try:
            with Store.open(store_path) as old:
                started = old.meta.search_config.get("num_iterations")
        except StoreError:
            started = None  # Store.open_or_create reports what is wrong with the file
        if isinstance(started, int):
            return {**values, "num_iterations": started}
    return {**values, "num_iterations": iterations}


def _parse_sets(values: tuple[str, ...]) -> dict[str, str]:
    out: dict[str, str] = {}
    for item in values:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise ConfigError(f"--set {item!r} is not of the form FIELD=VALUE.")
        out[key.strip()] = value.strip()
    return out


def _cores() -> int:
    """Cores this process may run on (its affinity: a container's or a batch job's share)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def _threads_per_evaluation(executor: str, jobs: int, threads: int | None) -> int:
    """MuJoCo threads per evaluation, such that ``jobs`` evaluations at once never need more
    cores than the node has: locally all ``jobs`` share this machine; on Ray each task asks
    the scheduler for its threads' CPUs, so the node it lands on has them."""
    if executor != "process":
        return threads or 1
    cores = _cores()
    if threads is None:
        threads = max(1, cores // jobs)
    if jobs * threads > cores:
        raise ConfigError(
            f"-j {jobs} evaluations of {threads} MuJoCo thread(s) each need {jobs * threads} "
            f"cores; this machine has {cores}. Use -j {max(1, cores // threads)} (or fewer "
            f"--threads), or --executor ray to spread the evaluations over a cluster."
        )
    return threads


def _executor(kind: str, jobs: int, threads: int, eval_timeout: float | None) -> Any:
    """The executor plug-in ``kind`` for ``jobs`` evaluations of ``threads`` cores at once.
    With a time limit, even one job runs in a worker process: only another process can stop
    an evaluation that hangs."""
    from rgdsl.search.executors import ProcessPool, make_executor

    if kind == "process" and jobs == 1 and eval_timeout is not None:
        return ProcessPool(1)
    return make_executor(kind, jobs, cpus_per_task=threads)


class _Display:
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

    def __enter__(self) -> _Display:
        self._progress.start()
        return self

    def __exit__(self, *exc: object) -> None:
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
