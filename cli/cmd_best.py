"""``rgc best``: the top designs of a results store, optionally written as design files.

Designs are ranked by their best valid reward (a design evaluated several times counts once,
with its maximum, as the paper's V̂ does). ``-o DIR`` writes each as a design file
(``rgc eval``/``rgc show`` read them), replaying its derivation in the grammar the store
recorded. File names take a sanitised part of the design hash (:func:`safe_name`), so a
crafted store cannot write outside DIR.
"""

from __future__ import annotations

from pathlib import Path

import click


def safe_name(design_hash: str, length: int = 12) -> str:
    """A file-name part from a stored design hash: a store can come from anyone, so every
    character outside ``[A-Za-z0-9_-]`` (path separators, dots, control characters) becomes
    ``_`` and a hash with nothing usable is ``design``. Shown on the terminal as well."""
    text = "".join(c if c.isascii() and (c.isalnum() or c in "-_") else "_" for c in design_hash)
    return text[:length].strip("_") or "design"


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
def best(store_path: Path, top: int, output: Path | None) -> None:
    """List the top designs of STORE (and write them with -o DIR)."""
    from rgdsl.store import EvaluationRecord, Store

    with Store.open(store_path) as store:
        meta = store.meta
        by_design: dict[str, EvaluationRecord] = {}
        for r in store.iter_evaluations():
            if r.valid:
                seen = by_design.get(r.design_hash)
                if seen is None or r.reward > seen.reward:
                    by_design[r.design_hash] = r
    ranked = sorted(by_design.values(), key=lambda r: (-r.reward, r.eval_index))[:top]
    if not ranked:
        click.echo(f"{store_path}: no valid design yet")
        return
    grammar = None
    if output is not None:
        from rgdsl.cli.paths import check_output_dir

        from rgdsl.store.grammar import grammar_of

        grammar = grammar_of(meta, where=str(store_path))
        check_output_dir(output, "-o")
    click.echo(f"{'rank':>4}  {'reward':>8}  {'iter':>5}  {'steps':>5}  design")
    for rank, r in enumerate(ranked, start=1):
        click.echo(
            f"{rank:>4}  {r.reward:>8.4f}  {r.iteration:>5}  {len(r.rule_indices):>5}  "
            f"{safe_name(r.design_hash)}  {','.join(map(str, r.rule_indices))}"
        )
        if grammar is not None:
            from rgdsl.derive import replay_indices
            from rgdsl.derive.designfile import save_design

            path = output / f"best-{rank:02d}-{safe_name(r.design_hash)}.json"
            from rgdsl.cli.paths import atomic_output

            from rgdsl.diag import DeriveError, StoreError

            try:
                derivation = replay_indices(grammar, r.rule_indices)
            except DeriveError as err:
                raise StoreError(
                    f"{store_path}: evaluation {r.eval_index} (rank {rank}) does not replay in "
                    f"the store's grammar {meta.grammar_name!r}: {err}. The store is damaged "
                    f"or was edited; `rgc best` without -o still lists its designs."
                ) from None
            with atomic_output(path, "-o") as temp:
                save_design(temp, grammar, derivation)
    if output is not None:
        click.echo(f"wrote {len(ranked)} design files to {output}")
