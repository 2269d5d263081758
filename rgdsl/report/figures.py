"""The report's plots as PNG bytes: rewards over the search, and GHS's learning.

Drawn with matplotlib's Agg canvas on figures owned here (never pyplot's global figure
manager), so building a report in a program that also plots leaves its figures alone.
"""

from __future__ import annotations

import io
from collections.abc import Mapping, Sequence

from rgdsl.store import EvaluationRecord, TrainingRecord
from rgdsl.store.curves import running_best

__all__ = ["cumulative_best", "learning_curves_png", "reward_curve_png"]


def cumulative_best(records: Sequence[EvaluationRecord]) -> tuple[list[int], list[float]]:
    """``(evaluation index, best valid reward so far)``, one point per valid evaluation."""
    ordered = sorted(records, key=lambda r: r.eval_index)
    return running_best((r.eval_index, r.reward) for r in ordered)


def _figure(width: float, height: float):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=100)
    FigureCanvasAgg(fig)
    return fig


def _png(fig) -> bytes:
    buffer = io.BytesIO()
    fig.tight_layout()
    fig.savefig(buffer, format="png")
    return buffer.getvalue()


def reward_curve_png(
    records: Sequence[EvaluationRecord],
    per_terrain: Mapping[str, Sequence[tuple[int, float | None]]] | None = None,
) -> bytes:
    """Every valid reward by evaluation (dots), the best so far (a step line) and where
    invalid designs fell (ticks along the bottom), as the paper's Figure 10 reads.

    ``per_terrain`` (a multi-terrain search: terrain → ``(eval_index, reward)`` of its own
    results) adds each terrain's best so far as a thin line beside the combined score's.
    """
    fig = _figure(7.0, 3.6)
    ax = fig.add_subplot()
    for terrain, points in (per_terrain or {}).items():
        xs, ys, best = [], [], None
        for index, reward in sorted(p for p in points if p[1] is not None):
            best = reward if best is None else max(best, reward)
            xs.append(index)
            ys.append(best)
        if xs:
            ax.step(xs, ys, where="post", linewidth=1.0, alpha=0.8, label=f"best on {terrain}")
    valid = [r for r in records if r.reward is not None]
    ax.scatter(
        [r.eval_index for r in valid],
        [r.reward for r in valid],
        s=9,
        alpha=0.45,
        color="tab:blue",
        label="evaluation",
    )
    xs, ys = cumulative_best(records)
    if xs:
        label = "best combined score so far" if per_terrain else "best so far"
        ax.step(xs, ys, where="post", color="tab:red", linewidth=1.8, label=label)
    invalid = [r.eval_index for r in records if r.reward is None]
    if invalid:
        ax.plot(
            invalid,
            [0.0] * len(invalid),
            "|",
            color="0.5",
            transform=ax.get_xaxis_transform(),
            markersize=8,
            label=f"invalid ({len(invalid)})",
        )
    ax.set_xlabel("evaluation")
    ax.set_ylabel("reward")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small", loc="lower right")
    return _png(fig)


def learning_curves_png(training: Sequence[TrainingRecord]) -> bytes:
    """GHS's training loss and the evaluated design's prediction error per iteration (log
    scale, the paper's Figure 11), with ε on a second axis when it was recorded."""
    fig = _figure(7.0, 3.6)
    ax = fig.add_subplot()
    it = [t.iteration for t in training]
    ax.plot(it, [max(t.loss, 1e-12) for t in training], marker=".", label="training loss")
    ax.plot(
        it,
        [max(t.prediction_error, 1e-12) for t in training],
        marker=".",
        linestyle="--",
        label="prediction error",
    )
    ax.set_yscale("log")
    ax.set_xlabel("iteration")
    ax.grid(alpha=0.3)
    lines, labels = ax.get_legend_handles_labels()
    eps = [(t.iteration, t.epsilon) for t in training if t.epsilon is not None]
    if eps:
        ax2 = ax.twinx()
        ax2.plot([e[0] for e in eps], [e[1] for e in eps], color="0.4", linewidth=1, label="ε")
        ax2.set_ylabel("ε")
        ax2.set_ylim(0.0, 1.05)
        more, names = ax2.get_legend_handles_labels()
        lines, labels = lines + more, labels + names
    ax.legend(lines, labels, fontsize="small", loc="upper right")
    return _png(fig)
