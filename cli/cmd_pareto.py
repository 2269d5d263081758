"""``rgc pareto``: designs that are good on several terrains at once (the paper's §9.2).

Forms::

    rgc pareto GRAMMAR --terrains flat,ridged,wall -n N [--algo random] --store run.sqlite
    rgc pareto run.sqlite [--terrains flat,wall] [-o pareto.png]

The first searches GRAMMAR (random search by default, so no terrain is favoured; the other
backends learn from the terrains' mean), evaluating every design on every terrain; it resumes
and scales out (``-j``, ``--executor ray``) like ``rgc search``, since it is that search. The
second reads a finished store: a multi-terrain search, or a single-terrain one extended with
``rgc eval-store STORE --terrain wall``. Both print the Pareto-optimal designs of every pair of
terrains and of all of them together (design, per-terrain rewards, rule names) and, with ``-o``,
draw one panel per pair with the front highlighted and its designs as thumbnails (numbered as
in the table).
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

from rgdsl.diag import ConfigError

__all__ = ["pareto"]


def _is_store(arg: str) -> bool:
    """A store is any existing file that is not a grammar source (``.rg``, ``.dot``), so a
    damaged store is reported as one rather than as a grammar that does not compile."""
    path = Path(arg)
    return path.is_file() and path.suffix.lower() not in (".rg", ".dot")


@click.command("pareto")
@click.argument("source", metavar="GRAMMAR|STORE")
@click.option(
    "--terrains",
    default=None,
    help="Terrains, separated by commas (a search needs two or more; for a store, default: "
    "every terrain it has results for).",
)
@click.option(
    "-n",
    "--iterations",
    type=click.IntRange(min=1),
    default=None,
    help="Search: designs to evaluate (valid ones, for random search).",
)
@click.option(
    "--algo",
    type=click.Choice(["random", "mcts", "ghs"]),
    default="random",
    show_default=True,
    help="Search backend (random favours no terrain; mcts and ghs learn from their mean).",
)
@seed_option("Search seed (each evaluation's seed derives from it).")
@click.option("-j", "--jobs", type=WORKERS, default=1, show_default=True)
@profile_option("MPPI profile of every evaluation.")
@sets_option
@actuator_option
@contact_option
@click.option("--depth", type=STEPS, default=40, show_default=True, help="At most this many rules.")
@click.option(
    "--store",
    "store_path",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Search: the results store; resumed when it exists.",
)
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Draw the fronts into this image (.png, .pdf or .svg).",
)
@click.option(
    "--thumbnails",
    type=click.IntRange(min=0),
    default=6,
    show_default=True,
    help="Rendered designs per panel of -o (0: none; renders need MUJOCO_GL=egl or osmesa).",
)
@execution_options
def pareto(
    source: str,
    terrains: str | None,
    iterations: int | None,
    algo: str,
    sets: tuple[str, ...],
    store_path: Path | None,
    output: Path | None,
    thumbnails: int,
    **values: Any,
) -> None:
    """Pareto-optimal designs over several terrains: search GRAMMAR, or read STORE."""
    from rgdsl.cli.paths import check_output

    from rgdsl.search.objectives import parse_terrains

    if output is not None:
        check_output(output, "-o", suffixes=(".png", ".pdf", ".svg"))
        if thumbnails:  # before a search imports MuJoCo: it reads MUJOCO_GL once
            from rgdsl.mjcf.render import select_gl_backend

            select_gl_backend()
    names = parse_terrains(terrains, option="--terrains") if terrains is not None else None
    if _is_store(source):
        if iterations is not None or store_path is not None:
            raise ConfigError(
                f"rgc pareto {source}: reading a store takes no -n or --store (they start a "
                f"search); to search more, run rgc pareto GRAMMAR --store {source} -n N."
            )
        path = Path(source)
    else:
        if names is None or len(names) < 2 or iterations is None:
            raise ConfigError(
                f"rgc pareto {source}: a search needs --terrains with two or more terrains and "
                f"-n N, e.g. rgc pareto {source} --terrains flat,ridged -n 200 --store "
                f"run.sqlite (or give an existing results store to read)."
            )
        path = _search(source, names, iterations, algo, sets, store_path, values)
    _report(path, names, output, thumbnails)


def _search(
    grammar: str,
    names: tuple[str, ...],
    iterations: int,
    algo: str,
    sets: tuple[str, ...],
    store_path: Path | None,
    values: dict[str, Any],
) -> Path:
    """Run (or resume) the multi-terrain search; the store's path."""
    from rgdsl.cli.paths import check_output
    from rgdsl.cli.search_display import SearchDisplay

    from rgdsl.app.assignments import parse_assignments
    from rgdsl.app.search_job import SearchRequest, prepare_search

    if store_path is not None:
        check_output(store_path, "--store")
    request = SearchRequest(
        grammar=grammar,
        iterations=iterations,
        terrain=",".join(names),
        combine="mean",
        backend=algo,
        overrides=parse_assignments(sets, "--set"),
        store_path=store_path,
        **values,
    )
    job = prepare_search(request)
    where = job.store_path
    display = SearchDisplay(iterations)

    def opened(resumed: bool) -> None:
        verb = "resuming" if resumed else "starting"
        click.echo(
            f"{verb} {algo} search of {job.grammar.name!r} on {', '.join(names)}; results in "
            f"{where}",
            err=True,
        )
        display.start()

    try:
        with display:
            run = job.run(display.update, on_open=opened)
    except KeyboardInterrupt:
        click.echo(
            f"\ninterrupted: every finished evaluation is saved in {where}. Resume with the "
            f"same command and --store {where}.",
            err=True,
        )
        sys.exit(130)
    s = run.summary
    click.echo(
        f"{s.iterations_done} iterations, {s.evaluations} evaluations ({s.simulated} simulated "
        f"now) on {len(names)} terrains"
    )
    return where


def _report(path: Path, names: tuple[str, ...] | None, output: Path | None, thumbs: int) -> None:
    from rgdsl.cli.paths import atomic_output

    from rgdsl.app.ranking import safe_name
    from rgdsl.pareto.table import front_numbers, terrain_table
    from rgdsl.store import Store

    with Store.open(path) as store:
        table = terrain_table(store, names)
        meta = store.meta
    if len(table.terrains) < 2:
        raise ConfigError(
            f"{path}: it has results for {', '.join(table.terrains) or 'no terrain'} only; a "
            f"Pareto front needs two or more. Add terrains with rgc eval-store {path} "
            f"--terrain ridged."
        )
    fronts = table.fronts()
    numbers = front_numbers(fronts.values())
    click.echo(
        f"{len(table.designs)} designs; valid on "
        + ", ".join(f"{t} {int(table.valid[:, j].sum())}" for j, t in enumerate(table.terrains))
        + f", on all {int(table.valid.all(axis=1).sum())}"
    )
    width = max(8, *(len(t) for t in table.terrains))
    for group, front in fronts.items():
        ok = int(table.valid_on(group).sum())
        click.echo("")
        click.echo(f"Pareto front on {' + '.join(group)}: {len(front)} of {ok} designs valid there")
        head = "  ".join(f"{t:>{width}}" for t in table.terrains)
        click.echo(f"{'#':>3}  {'design':<12}  {head}  rules")
        first = table.columns(group)[0]
        for i in sorted(front, key=lambda i: -table.rewards[i, first]):
            row = table.designs[i]
            cells = "  ".join(
                f"{table.rewards[i, j]:>{width}.4f}" if table.valid[i, j] else f"{'-':>{width}}"
                for j in range(len(table.terrains))
            )
            click.echo(
                f"{numbers[int(i)]:>3}  {safe_name(row.design_hash):<12}  {cells}  "
                f"{', '.join(row.rule_names)}"
            )
    if output is None:
        return
    from rgdsl.pareto.plot import plot_fronts

    grammar = None
    if thumbs:
        from rgdsl.store.grammar import grammar_of

        grammar = grammar_of(meta, where=str(path))
    with atomic_output(output, "-o") as temp:
        plot_fronts(
            table,
            temp,
            grammar=grammar,
            thumbnails=thumbs > 0,
            max_thumbnails=thumbs,
            title=f"{meta.grammar_name}: {len(table.designs)} designs ({path.name})",
        )
    click.echo(f"wrote {output}", err=True)
