"""``rgc eval-store``: evaluate every design of a results store on more terrains.

The job is :func:`rgdsl.app.multi_terrain.extend_store`: each distinct design once per terrain,
at the seed of its first evaluation, with the store's own evaluator settings unless
``--profile``/``--set``/``--actuator`` say otherwise. Each result is committed as it arrives,
so after Ctrl-C (or a kill) the same command continues; what is already there is skipped.
``rgc pareto STORE`` and ``rgc best STORE --combine`` read the new rows.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import click
from rgdsl.cli.options import WORKERS, sets_option, threads_option

from rgdsl.mjcf.actuators import ACTUATOR_MODELS
from rgdsl.mjcf.contact import CONTACT_MODELS

__all__ = ["eval_store"]


def _profiles() -> list[str]:
    from rgdsl.control.profiles import PROFILES

    return list(PROFILES)


@click.command("eval-store")
@click.argument("store_path", metavar="STORE", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "--terrain",
    "terrains",
    required=True,
    help="Terrain(s) to add, names or files separated by commas (e.g. wall,frozen_lake).",
)
@click.option(
    "-j", "--jobs", type=WORKERS, default=1, show_default=True, help="Evaluations run in parallel."
)
@click.option(
    "--profile",
    type=click.Choice(_profiles()),
    default=None,
    help="MPPI profile (default: the one the store's results were made with).",
)
@sets_option
@click.option(
    "--actuator",
    type=click.Choice(list(ACTUATOR_MODELS)),
    default=None,
    help="Joint motors (default: the store's).",
)
@click.option(
    "--contact",
    type=click.Choice(list(CONTACT_MODELS)),
    default=None,
    help="Contact model (default: the store's).",
)
@click.option("--executor", default="process", show_default=True, help="process, ray, ...")
@threads_option(
    "MuJoCo threads per evaluation (default: cores // -j).", limit=click.IntRange(min=1)
)
@click.option(
    "--retries",
    type=click.IntRange(min=0),
    default=2,
    show_default=True,
    help="Run an evaluation whose worker died again up to this many times.",
)
def eval_store(
    store_path: Path,
    terrains: str,
    jobs: int,
    profile: str | None,
    sets: tuple[str, ...],
    actuator: str | None,
    contact: str | None,
    executor: str,
    threads: int | None,
    retries: int,
) -> None:
    """Evaluate every design in STORE on more --terrain(s), adding the results."""
    from rgdsl.app.assignments import parse_assignments
    from rgdsl.app.multi_terrain import extend_store
    from rgdsl.search.objectives import parse_terrains

    names = parse_terrains(terrains)
    display = _Display()

    try:
        with display:
            summary = extend_store(
                store_path,
                names,
                profile=profile,
                overrides=parse_assignments(sets, "--set") if sets else None,
                actuator=actuator,
                contact=contact,
                jobs=jobs,
                executor=executor,
                threads=threads,
                retries=retries,
                progress=display.update,
            )
    except KeyboardInterrupt:
        click.echo(
            f"\ninterrupted: every finished result is saved in {store_path}; run the same "
            f"command again to continue.",
            err=True,
        )
        sys.exit(130)
    click.echo(
        f"{summary.designs} designs on {', '.join(summary.terrains)}: {summary.evaluated} "
        f"evaluated now ({summary.invalid} invalid) in {summary.elapsed:.1f} s, "
        f"{summary.skipped} already in the store"
    )
    click.echo(f"next: rgc pareto {store_path}; rgc best {store_path} --combine mean")


class _Display:
    """A rich progress bar of the results added, shown once the first one arrives."""

    def __init__(self) -> None:
        self._progress: Any = None
        self._task: Any = None

    def __enter__(self) -> _Display:
        return self

    def __exit__(self, *exc: object) -> None:
        if self._progress is not None:
            self._progress.stop()

    def update(self, p: Any) -> None:
        if self._progress is None:
            from rich.console import Console
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                Progress,
                TextColumn,
                TimeElapsedColumn,
                TimeRemainingColumn,
            )

            self._progress = Progress(
                TextColumn("evaluated"),
                MofNCompleteColumn(),
                BarColumn(),
                TextColumn("{task.fields[terrain]}"),
                TimeElapsedColumn(),
                TimeRemainingColumn(),
                console=Console(stderr=True),
            )
            self._task = self._progress.add_task("eval-store", total=p.total, terrain="")
            self._progress.start()
        self._progress.update(self._task, completed=p.done, terrain=p.terrain)
