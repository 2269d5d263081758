"""``rgc plot``: cumulative maximum reward against iteration for one or more searches.

Each store is one line, labelled by its algorithm and seed (the paper's Fig. 10). When any of
them is a GHS run, a second panel shows its training loss and the prediction error of the
evaluated design per iteration (the paper's Fig. 11).
"""

from __future__ import annotations

from pathlib import Path

import click


@click.command("plot")
@click.argument("stores", nargs=-1, required=True, type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    default=Path("curve.png"),
    show_default=True,
)
def plot(stores: tuple[Path, ...], output: Path) -> None:
    """Plot the cumulative best reward of each STORE (and GHS training curves)."""
    from rgdsl.cli.paths import atomic_output, check_output

    check_output(output, "-o")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.backend_bases import FigureCanvasBase

    kinds = FigureCanvasBase.get_supported_filetypes()
    if output.suffix.lstrip(".").lower() not in kinds:
        from rgdsl.diag import ConfigError

        raise ConfigError(
            f"-o {output}: matplotlib cannot write {output.suffix or 'files without a suffix'!r}; "
            f"use one of {', '.join('.' + k for k in sorted(kinds))}."
        )

    from rgdsl.store import Store
    from rgdsl.store.curves import running_best

    runs = []
    for path in stores:
        with Store.open(path) as store:
            meta = store.meta
            rewards = [(r.iteration, r.reward) for r in store.iter_evaluations()]
            training = list(store.iter_training())
        label = f"{meta.backend} (seed {meta.seed}, {path.stem})"
        runs.append((label.replace("$", r"\$"), rewards, training))  # stored text, not mathtext
    with_training = [r for r in runs if r[2]]
    ncols = 2 if with_training else 1
    fig, axes = plt.subplots(1, ncols, figsize=(6.5 * ncols, 4.5), squeeze=False)
    ax = axes[0, 0]
    for label, rewards, _ in runs:
        xs, ys = running_best(rewards)
        ax.step(xs, ys, where="post", label=label)
    ax.set_xlabel("iteration")
    ax.set_ylabel("cumulative max reward")
    ax.set_title("best reward so far")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small")
    if with_training:
        ax2 = axes[0, 1]
        for label, _, training in with_training:
            it = [t.iteration for t in training]
            ax2.plot(it, [t.loss for t in training], label=f"loss: {label}", marker=".")
            ax2.plot(
                it,
                [t.prediction_error for t in training],
                linestyle="--",
                marker=".",
                label=f"prediction error: {label}",
            )
        ax2.set_xlabel("iteration")
        ax2.set_yscale("log")
        ax2.set_title("GHS learning")
        ax2.grid(alpha=0.3)
        ax2.legend(fontsize="small")
    fig.tight_layout()
    try:
        with atomic_output(output, "-o") as temp:
            fig.savefig(temp, dpi=120, format=output.suffix.lstrip(".").lower())
    finally:
        plt.close(fig)
    click.echo(f"wrote {output}")
