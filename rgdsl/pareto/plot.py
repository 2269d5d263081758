"""Pareto plots (the paper's Figure 8): one panel per pair of terrains, the front highlighted.

Each panel scatters the designs valid on both terrains, draws the front as a red staircase and
numbers its designs; under the panel, a strip shows those designs as rendered thumbnails with
the same numbers (a design on several fronts keeps its number everywhere). A long front shows
``max_thumbnails`` designs spread along it and says how many more it has.

Thumbnails need an offscreen OpenGL backend (``MUJOCO_GL=egl`` or ``osmesa``, see
:func:`rgdsl.mjcf.render.select_gl_backend`); ``thumbnails=False`` draws the panels alone.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import IO, Any

import numpy as np

from rgdsl.pareto.table import TerrainTable, front_numbers

__all__ = ["design_thumbnail", "plot_fronts", "thumbnail_picks"]

#: thumbnail size in pixels (4:3, like rgc render's stills)
THUMBNAIL_SIZE = (240, 180)


def design_thumbnail(grammar: Any, rule_indices: Sequence[int]) -> np.ndarray:
    """An (H, W, 3) render of the design ``rule_indices`` derives in ``grammar``, at its
    start pose on flat ground (self-colliding designs are drawn as they are)."""
    from rgdsl.derive import replay_indices
    from rgdsl.derive.derivation import replay
    from rgdsl.mjcf.actuators import ActuatorConfig
    from rgdsl.mjcf.compile import compile_model
    from rgdsl.mjcf.render import RenderConfig, render_still, select_gl_backend
    from rgdsl.robot.build import build_robot

    select_gl_backend()
    graph = replay(grammar, replay_indices(grammar, rule_indices))
    from rgdsl.terrain import load_terrain

    model = compile_model(
        build_robot(graph), load_terrain("flat"), config=ActuatorConfig(), validate=False
    )
    width, height = THUMBNAIL_SIZE
    return render_still(model, RenderConfig(width=width, height=height))


def thumbnail_picks(front: np.ndarray, xs: np.ndarray, limit: int) -> list[int]:
    """At most ``limit`` front designs, spread evenly along the front (ordered by the first
    terrain's reward), the two ends always included."""
    ordered = [int(i) for i in front[np.argsort(xs[front], kind="stable")]]
    if len(ordered) <= limit:
        return ordered
    if limit == 1:
        return [ordered[-1]]
    spots = np.linspace(0, len(ordered) - 1, limit)
    return [ordered[round(s)] for s in spots]


def plot_fronts(
    table: TerrainTable,
    out: str | Path | IO[bytes],
    *,
    grammar: Any = None,
    thumbnails: bool = True,
    max_thumbnails: int = 6,
    title: str | None = None,
    image_format: str | None = None,
    thumbnail: Callable[[Any, Sequence[int]], np.ndarray] | None = None,
) -> dict[tuple[str, str], list[int]]:
    """Draw one panel per pair of ``table``'s terrains into ``out`` (a path, or a binary file
    with ``image_format``, e.g. ``"png"`` into a BytesIO for an HTML report).

    Returns ``{(terrain_a, terrain_b): front design indices}`` as drawn; each front design is
    labelled with its :func:`~rgdsl.pareto.table.front_numbers` number over these pairs.
    ``grammar`` (the store's, :func:`rgdsl.store.grammar.grammar_of`) is needed for
    thumbnails; ``thumbnail`` replaces :func:`design_thumbnail` (tests, or a cache).
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    pairs = [g for g in table.groups() if len(g) == 2]
    if not pairs:
        raise ValueError(
            f"a Pareto plot needs at least two terrains; the table has "
            f"{', '.join(table.terrains) or 'none'}"
        )
    if thumbnails and grammar is None:
        raise ValueError("thumbnails need the grammar the designs were derived in")
    render = thumbnail or design_thumbnail
    fronts = {pair: table.front(pair) for pair in pairs}
    numbers = front_numbers(fronts.values())  # design index -> its label on every panel

    ncols = min(3, len(pairs))
    nrows = math.ceil(len(pairs) / ncols)
    strip = thumbnails and max_thumbnails > 0
    ratios = [4, 1.2] * nrows if strip else [4] * nrows
    fig = plt.figure(figsize=(5.2 * ncols, (5.5 if strip else 4.3) * nrows), layout="constrained")
    grid = fig.add_gridspec(len(ratios), ncols, height_ratios=ratios)
    images: dict[int, np.ndarray] = {}
    drawn: dict[tuple[str, str], list[int]] = {}
    for n, pair in enumerate(pairs):
        r, c = divmod(n, ncols)
        ax = fig.add_subplot(grid[(2 if strip else 1) * r, c])
        cols = table.columns(pair)
        xs, ys = table.rewards[:, cols[0]], table.rewards[:, cols[1]]
        ok = table.valid_on(pair)
        front = fronts[pair]
        ax.scatter(xs[ok], ys[ok], s=9, c="0.6", alpha=0.6, linewidths=0, label="designs")
        order = front[np.argsort(-xs[front], kind="stable")]
        ax.step(xs[order], ys[order], where="post", c="tab:red", lw=1, alpha=0.7)
        ax.scatter(xs[front], ys[front], s=28, c="tab:red", zorder=3, label="Pareto front")
        for i in front:
            ax.annotate(
                str(numbers[int(i)]),
                (xs[i], ys[i]),
                textcoords="offset points",
                xytext=(4, 4),
                fontsize=8,
                color="tab:red",
            )
        ax.set_xlabel(f"reward on {pair[0]}")
        ax.set_ylabel(f"reward on {pair[1]}")
        ax.set_title(f"{pair[0]} vs {pair[1]}: {int(ok.sum())} designs, front {len(front)}")
        ax.grid(alpha=0.3)
        if n == 0:
            ax.legend(fontsize="small", loc="best")
        drawn[pair] = [int(i) for i in front]
        if not strip:
            continue
        picks = thumbnail_picks(front, xs, max_thumbnails)
        sub = grid[2 * r + 1, c].subgridspec(1, max(len(picks), 1))
        for m, i in enumerate(picks):
            if i not in images:
                images[i] = render(grammar, table.designs[i].rule_indices)
            tax = fig.add_subplot(sub[0, m])
            tax.imshow(images[i])
            tax.set_xticks([])
            tax.set_yticks([])
            tax.set_title(str(numbers[i]), fontsize=8, color="tab:red", pad=2)
        if len(front) > len(picks):
            ax.text(
                0.99,
                0.01,
                f"thumbnails: {len(picks)} of {len(front)} front designs",
                transform=ax.transAxes,
                ha="right",
                va="bottom",
                fontsize=7,
                color="0.3",
            )
    if title:
        fig.suptitle(title)
    fig.savefig(out, dpi=110, format=image_format)
    plt.close(fig)
    return drawn
