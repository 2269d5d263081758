"""``rgc results``: summarise a results store, export it as CSV, or import original logs.

Forms::

    rgc results run.sqlite                 # summary: counts, best rewards, timings
    rgc results run.sqlite --combine min   # ... and the best under another combination
    rgc results run.sqlite --csv [-o F]    # the original's columns, then ours
    rgc results import mcts_*.csv --grammar standard -o run.sqlite

An import replays every row's rule indices (each at its first applicable match) and reports
the rows that do not replay with their file and line; the others are imported.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

from rgdsl.diag import ConfigError

if TYPE_CHECKING:
    from rgdsl.store import Store


@click.command("results")
@click.argument("args", nargs=-1, required=True)
@click.option("--csv", "as_csv", is_flag=True, help="Write every evaluation as CSV.")
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Output file (CSV export) or the new store (import).",
)
@click.option("--grammar", default=None, help="Import: the grammar the logs were searched in.")
@click.option("--terrain", default="flat", show_default=True, help="Import: their terrain.")
@click.option("--algo", default="mcts", show_default=True, help="Import: their algorithm.")
@click.option(
    "--combine",
    default=None,
    metavar="mean|min|weighted:W1,W2,...",
    help="Summary: also score every evaluation by this combination of its terrains' stored "
    "results (nothing is simulated).",
)
@click.option(
    "--terrains",
    default=None,
    help="With --combine: the terrains to combine (default: all the store has results for).",
)
def results(
    args: tuple[str, ...],
    as_csv: bool,
    output: Path | None,
    grammar: str | None,
    terrain: str,
    algo: str,
    combine: str | None,
    terrains: str | None,
) -> None:
    """Summarise or export a results store, or `import` original CSV logs into a new one."""
    if args[0] == "import":
        _import(args[1:], grammar, output, terrain, algo)
        return
    if len(args) != 1:
        raise ConfigError("give one results store (or `rgc results import CSV... -o STORE`).")
    from rgdsl.cli.paths import atomic_output, check_output

    from rgdsl.store import Store

    if as_csv and output is not None:
        check_output(output, "-o")
    with Store.open(args[0]) as store:
        if as_csv:
            from rgdsl.store.csv_io import export_csv

            if output is None:
                export_csv(store, sys.stdout)
            else:
                with (
                    atomic_output(output, "-o") as temp,
                    temp.open("w", newline="", encoding="utf-8") as handle,
                ):
                    n = export_csv(store, handle)
                click.echo(f"wrote {n} evaluations to {output}", err=True)
            return
        if combine is None and terrains is not None:
            raise ConfigError("--terrains chooses what --combine combines; give --combine too.")
        scored = _rescored(store, combine, terrains) if combine is not None else None
        _summary(store)
        if scored is not None:
            _combined(scored)


def _rescored(store: Store, combine: str, terrains: str | None) -> Any:
    """The store's evaluations under ``combine`` (checked before anything is printed)."""
    from rgdsl.app.multi_terrain import combined_records
    from rgdsl.search.objectives import parse_terrains

    names = parse_terrains(terrains, option="--terrains") if terrains is not None else None
    return combined_records(store, combine, names)


def _combined(scored: Any) -> None:
    from rgdsl.app.ranking import rank

    valid = sum(r.reward is not None for r in scored.records)
    top = rank(scored.records, 1)
    label = f"{scored.combine} of {', '.join(scored.terrains)}"
    click.echo(f"combined    {label}: {valid} of {len(scored.records)} evaluations valid")
    if top:
        r = top[0].record
        parts = ", ".join(f"{t} {scored.parts[(r.eval_index, t)]:.4f}" for t in scored.terrains)
        click.echo(f"best        {r.reward:.4f} at iteration {r.iteration} ({parts})")


def _terrain_lines(store: Store) -> None:
    """One line per terrain the store has results for, when it has several."""
    evaluators = store.evaluators()
    if len(evaluators) < 2:
        return
    counts: dict[str, list[float | None]] = {t: [] for t, _, _ in evaluators}
    for r in store.iter_terrain_results():
        counts[r.terrain].append(r.reward)
    for terrain, rewards in counts.items():
        good = [x for x in rewards if x is not None]
        best = f", best {max(good):.4f}" if good else ""
        click.echo(f"terrain     {terrain}: {len(rewards)} results ({len(good)} valid){best}")


def _screening_lines(rows: list[Any], screening: dict[str, Any], profile: Any) -> None:
    """How a screening search spent its evaluations: screened out, confirmed, stopped early."""
    out = [r for r in rows if r.screened_out]
    confirmed = [r for r in rows if r.fidelity == "full" and r.screen_reward is not None]
    stopped = sum(r.stopped_at is not None for r in rows)
    cheap = screening.get("profile") or profile
    stop = screening.get("stop_after")
    how = f"{cheap} profile" + (f", early stop after {stop} control steps" if stop else "")
    click.echo(
        f"screening   {how}: {len(out)} screened out ({stopped} stopped early), "
        f"{len(confirmed)} passed the screen; only full-fidelity ({profile}) rewards are scores"
    )


def _summary(store: Store) -> None:
    meta = store.meta
    rows = list(store.iter_evaluations())
    valid = [r for r in rows if r.valid]
    iterations = 1 + max((r.iteration for r in rows), default=-1)
    click.echo(f"store       {store.path}")
    click.echo(
        f"search      {meta.backend} seed {meta.seed} on {meta.terrain!r}, "
        f"grammar {meta.grammar_name!r} ({meta.grammar_hash[:12]})"
    )
    click.echo(f"evaluations {len(rows)} ({len(valid)} valid) over {iterations} iterations")
    screening = meta.evaluator_config.get("screening")
    if isinstance(screening, dict):
        _screening_lines(rows, screening, meta.evaluator_config.get("profile"))
    if meta.combine is not None:
        click.echo(
            f"scored by   {meta.combine} of {', '.join(t for t, _ in meta.terrain_evaluators())}"
        )
    _terrain_lines(store)
    if valid:
        best = max(valid, key=lambda r: r.reward)
        click.echo(
            f"best        {best.reward:.4f} at iteration {best.iteration} "
            f"({len(best.rule_indices)} steps)"
        )
        wall = sum(r.wall_time for r in rows)
        click.echo(f"sim time    {wall:.1f} s in total, {wall / len(rows):.2f} s per evaluation")
        mean_steps = sum(len(r.rule_indices) for r in rows) / len(rows)
        click.echo(f"steps       {mean_steps:.1f} rules per evaluated design on average")
    ckpt = store.last_checkpoint()
    if ckpt is not None:
        click.echo(
            f"checkpoint  before evaluation {ckpt.next_index} "
            f"({ckpt.iterations_done} iterations done)"
        )


def _import(
    paths: tuple[str, ...], grammar: str | None, output: Path | None, terrain: str, algo: str
) -> None:
    if not paths:
        raise ConfigError("rgc results import: give one or more CSV logs.")
    if grammar is None or output is None:
        raise ConfigError("rgc results import needs --grammar G and -o NEW_STORE.sqlite.")
    from rgdsl.cli.paths import check_output

    check_output(output, "-o")
    from rgdsl.app.log_import import import_logs

    report = import_logs(paths, grammar, output, terrain=terrain, algo=algo)
    for problem in report.problems:
        click.echo(f"skipped {problem}", err=True)
    click.echo(
        f"imported {report.imported} evaluations into {output}"
        + (f"; {len(report.problems)} rows skipped" if report.problems else "")
    )
