"""``rgc best``: the top designs of a results store, optionally written as design files.

Designs are ranked by their best valid reward (:mod:`rgdsl.app.ranking`: a design evaluated
several times counts once, with its maximum, as the paper's V̂ does). ``-o DIR`` writes each as
a design file (``rgc eval``/``rgc show`` read them), replaying its derivation in the grammar the
store recorded; file names take a sanitised part of the design hash, so a crafted store cannot
write outside DIR.
"""

from __future__ import annotations

from pathlib import Path

import click

from rgdsl.app.ranking import safe_name  # re-exported: cli/cmd_pareto.py imports it from here

__all__ = ["best", "safe_name"]


@click.command("best")
@click.argument("store_path", metavar="STORE", type=click.Path(dir_okay=False, path_type=Path))
@click.option("-k", "--top", type=click.IntRange(min=1), default=10, show_default=True)
@click.option(
    "-o",
    "--output",
    type=click.Path(file_okay=False, path_type=Path),
    default=None,
    help="Write the designs as design files into this folder.",
)
@click.option(
    "--combine",
    default=None,
    metavar="mean|min|weighted:W1,W2,...",
    help="Rank by this combination of each design's stored per-terrain results instead "
    "(nothing is simulated).",
)
@click.option(
    "--terrains",
    default=None,
    help="With --combine: the terrains to combine (default: all the store has results for).",
)
def best(
    store_path: Path, top: int, output: Path | None, combine: str | None, terrains: str | None
) -> None:
    """List the top designs of STORE (and write them with -o DIR)."""
    from rgdsl.app.ranking import best_designs, design_file_name, rank, write_design
    from rgdsl.store import Store

    if combine is None and terrains is not None:
        from rgdsl.diag import ConfigError

        raise ConfigError("--terrains chooses what --combine combines; give --combine too.")
    scored = None
    with Store.open(store_path) as store:
        meta = store.meta
        screened = 0
        if "screening" in meta.evaluator_config:
            screened = sum(r.screened_out for r in store.iter_evaluations())
        if combine is None:
            ranked = best_designs(store, top)
        else:
            from rgdsl.app.multi_terrain import combined_records
            from rgdsl.search.objectives import parse_terrains

            names = parse_terrains(terrains, option="--terrains") if terrains else None
            scored = combined_records(store, combine, names)
            ranked = rank(scored.records, top)
    if screened:
        note = f"{screened} designs screened out: they have no full-fidelity reward and do not rank"
    if not ranked:
        click.echo(f"{store_path}: no valid design yet" + (f" ({note})" if screened else ""))
        return
    if screened:
        click.echo(f"full-fidelity rewards only; {note}")
    grammar = None
    if output is not None:
        from rgdsl.cli.paths import check_output_dir

        from rgdsl.store.grammar import grammar_of

        grammar = grammar_of(meta, where=str(store_path))
        check_output_dir(output, "-o")
    terrain_cols = scored.terrains if scored is not None else ()
    if scored is not None:
        click.echo(f"ranked by {scored.combine} of {', '.join(terrain_cols)}")
    heads = "".join(f"  {t[:10]:>10}" for t in terrain_cols)
    click.echo(f"{'rank':>4}  {'reward':>8}{heads}  {'iter':>5}  {'steps':>5}  design")
    for place in ranked:
        r = place.record
        cells = "".join(
            f"  {scored.parts[(r.eval_index, t)]:>10.4f}"  # type: ignore[union-attr]
            for t in terrain_cols
        )
        click.echo(
            f"{place.rank:>4}  {r.reward:>8.4f}{cells}  {r.iteration:>5}  "
            f"{len(r.rule_indices):>5}  {safe_name(r.design_hash)}  "
            f"{','.join(map(str, r.rule_indices))}"
        )
        if grammar is not None:
            from rgdsl.cli.paths import atomic_output

            with atomic_output(output / design_file_name(place), "-o") as temp:  # type: ignore[operator]
                write_design(temp, grammar, place, where=str(store_path))
    if output is not None:
        click.echo(f"wrote {len(ranked)} design files to {output}")
