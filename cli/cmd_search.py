"""``rgc search``: search a grammar's design space for the best robot on a terrain.

Every evaluation is committed to a results store (``--store``, SQLite) the moment it finishes,
and the backend is checkpointed there, so Ctrl-C (or a crash, or SIGKILL) loses nothing:
running the same command again resumes where it stopped, without repeating an evaluation.
The job itself (evaluator, store identity, GHS's schedule length on resume, threads per
evaluation) is :mod:`rgdsl.app.search_job`; this module holds the options, the live display
and the messages.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import click
from rgdsl.cli.options import (
    STEPS,
    WORKERS,
    actuator_option,
    contact_option,
    execution_options,
    profile_option,
    seed_option,
    sets_option,
)

from rgdsl.control.profiles import PROFILES

__all__ = ["search"]

DEFAULT_ALGOS = ("ghs", "mcts", "random")


@click.command("search")
@click.argument("grammar")
@click.option(
    "--terrain",
    default="flat",
    show_default=True,
    help="Terrain name or file; several separated by commas (flat,ridged) evaluate every "
    "design on each and score it by --combine.",
)
@click.option(
    "--combine",
    default=None,
    metavar="mean|min|weighted:W1,W2,...",
    help="How several terrains' rewards become the one the search learns from: their mean "
    "(default), the worst one, or a weighted sum with one weight per terrain.",
)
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
@seed_option("Search seed (each evaluation's seed derives from it).")
@click.option(
    "-j",
    "--jobs",
    type=WORKERS,
    default=1,
    show_default=True,
    help="Evaluations run in parallel (worker processes).",
)
@profile_option("MPPI profile of every evaluation.")
@sets_option
@actuator_option
@contact_option
@click.option(
    "--option",
    "options",
    multiple=True,
    metavar="FIELD=VALUE",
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
    "--screen",
    "screen_profile",
    type=click.Choice(list(PROFILES)),
    default=None,
    help="Screen every design with this cheaper MPPI profile and evaluate only promising "
    "ones at --profile (see --screen-floor, --screen-margin).",
)
@click.option(
    "--stop-after",
    type=click.IntRange(min=1),
    default=None,
    metavar="K",
    help="Stop a screening episode early once, after K control steps, its running reward "
    "is below the bar (works with or without --screen).",
)
@click.option(
    "--screen-floor",
    type=float,
    default=None,
    help="The lowest bar a screen must reach: 'not moving' (default 4.01; standing still "
    "scores 4.0).",
)
@click.option(
    "--screen-margin",
    type=float,
    default=None,
    help="The bar is at most this far below the best screening score so far (default 0.2).",
)
@execution_options
def search(
    grammar: str,
    algo: str,
    backend_name: str | None,
    sets: tuple[str, ...],
    options: tuple[str, ...],
    store_path: Path | None,
    screen_profile: str | None,
    stop_after: int | None,
    screen_floor: float | None,
    screen_margin: float | None,
    **values: Any,
) -> None:
    """Search GRAMMAR's designs for the best robot on --terrain.

    Every evaluation is saved in --store the moment it finishes; run the same command again
    to resume after Ctrl-C or a crash. With several terrains, each one's result is stored
    too: `rgc best --combine` and `rgc pareto` re-score them without simulating. With
    --screen and/or --stop-after a design that does not reach the bar is screened out: the
    store keeps its screening score apart, and only full-profile rewards are scores.
    """
    from rgdsl.cli.paths import check_output
    from rgdsl.cli.search_display import SearchDisplay

    from rgdsl.app.assignments import parse_assignments, typed_assignments
    from rgdsl.app.screening import screening_from_options
    from rgdsl.app.search_job import SearchRequest, prepare_search
    from rgdsl.search import get_backend

    if store_path is not None:  # before anything is built or simulated
        check_output(store_path, "--store")
    name = backend_name or algo
    request = SearchRequest(
        grammar=grammar,
        backend=name,
        overrides=parse_assignments(sets, "--set"),
        options=typed_assignments(options, get_backend(name).Config, "--option"),
        store_path=store_path,
        screening=screening_from_options(screen_profile, stop_after, screen_floor, screen_margin),
        **values,
    )
    job = prepare_search(request)
    g, where = job.grammar, job.store_path
    display = SearchDisplay(request.iterations)

    def opened(resumed: bool) -> None:
        verb = "resuming" if resumed else "starting"
        click.echo(
            f"{verb} {name} search of {g.name!r} on {request.terrain!r}; results in {where}",
            err=True,
        )
        display.start()  # once the store is open: a refused store shows no progress bar

    try:
        with display:
            summary = job.run(display.update, on_open=opened).summary
    except KeyboardInterrupt:
        click.echo(
            f"\ninterrupted: every finished evaluation is saved in {where}. Resume with the "
            f"same command and --store {where}.",
            err=True,
        )
        sys.exit(130)
    best = "none valid" if summary.best_reward is None else f"{summary.best_reward:.4f}"
    if request.screening is not None and summary.best_reward is None:
        best = "none confirmed at full fidelity"
    click.echo(
        f"{summary.iterations_done} iterations, {summary.evaluations} evaluations "
        f"({summary.simulated} simulated now); best reward {best}",
    )
    if summary.best_rules is not None:
        click.echo("best design: " + ", ".join(g.rule_names[i] for i in summary.best_rules))
    if summary.exhausted:
        click.echo("the design space is exhausted (no valid design left to propose)", err=True)
    click.echo(f"results: {where}  (rgc best {where}; rgc plot {where})")
    if request.combine is not None or "," in request.terrain:
        click.echo(f"per-terrain results: rgc best {where} --combine min; rgc pareto {where}")
