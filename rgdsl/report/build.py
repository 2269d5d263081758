"""Assemble the report of one results store: read it, draw it, replay its best gaits.

The order of the page is the order a researcher asks in: what was run (configuration and
grammar hash), how it went (reward curve, per-terrain table, why designs were invalid), what
it found (the top designs with a still, a time-lapse of the gait and the derivation as rule
names), and, where the store has them, the trade-offs between terrains (Pareto fronts) and
how GHS learned. A part the store cannot support (no training rows, one terrain) is left out;
a part that fails to draw (no OpenGL, a design that no longer replays) says why in its place.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from rgdsl.diag import ConfigError, RgError
from rgdsl.report.contents import RunContents, read_run, terrain_rows, top_designs
from rgdsl.report.figures import learning_curves_png, reward_curve_png
from rgdsl.report.gaits import (
    PictureSize,
    ReplaySetting,
    record_gait,
    render_design,
    replay_settings,
)
from rgdsl.report.html import Figure, Section, definition_table, esc, html_table, page

__all__ = ["ReportOptions", "build_report"]

Progress = Callable[[str], None]


@dataclass(frozen=True)
class ReportOptions:
    """What to draw: ``top`` designs with a still each, the first ``gaits`` of them also
    re-evaluated for a time-lapse (0: none, so nothing is simulated); ``render=False``
    leaves every MuJoCo picture out (a machine without OpenGL)."""

    top: int = 5
    gaits: int = 3
    pictures: PictureSize = field(default_factory=PictureSize)
    render: bool = True

    def __post_init__(self) -> None:
        if self.top < 0 or self.gaits < 0 or self.pictures.frames < 1:
            raise ConfigError(
                f"a report needs top >= 0, gaits >= 0 and frames >= 1, got top={self.top}, "
                f"gaits={self.gaits}, frames={self.pictures.frames}"
            )


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}" if n == 1 else f"{n} {noun}s"


def _number(value: float | None, digits: int = 4) -> str:
    return "—" if value is None else f"{value:.{digits}f}"


def _settings(run: RunContents, read: Callable[[dict[str, Any]], Any]) -> str:
    """One evaluator setting across the store's terrains: each distinct value once."""
    identities = [identity for _, _, identity in run.evaluators] or [run.meta.evaluator_config]
    values = sorted({str(v) for v in map(read, identities) if v is not None})
    return ", ".join(values) or "not recorded"


def _contact_name(identity: dict) -> str | None:
    """The contact model's name (``rgdsl.mjcf.CONTACT_MODELS``) or its settings; ``None`` for
    an identity without an evaluator (imported logs)."""
    from rgdsl.diag import ConfigError
    from rgdsl.mjcf.contact import ContactConfig

    if not isinstance(identity.get("profile"), str):
        return None
    record = identity.get("contact") or {}
    try:
        config = ContactConfig.of(record)
    except ConfigError:
        return json.dumps(record, sort_keys=True)
    return config.name or json.dumps(config.identity(), sort_keys=True)


def _configuration(run: RunContents) -> Section:
    meta = run.meta
    wall = sum(r.wall_time for r in run.evaluations)
    config = meta.evaluator_config
    pairs: list[tuple[str, object]] = [
        ("store", str(run.path)),
        ("grammar", meta.grammar_name),
        ("grammar hash", meta.grammar_hash),
        ("terrain", meta.terrain),
        ("backend", meta.backend),
        ("seed", meta.seed),
        ("batch (-j)", meta.batch),
        ("evaluator profile", _settings(run, lambda i: i.get("profile"))),
        ("actuator", _settings(run, lambda i: (i.get("actuator") or {}).get("model"))),
        ("contact", _settings(run, _contact_name)),
        ("combined score", meta.combine or "one terrain"),
        ("created", meta.created),
        ("rgdsl version", meta.rgdsl_version or "not recorded"),
        ("evaluations", f"{len(run.evaluations):,}"),
        ("valid", f"{len(run.valid):,}"),
        ("distinct designs", f"{run.designs:,}"),
        ("reused from earlier results", f"{run.reused:,}"),
        ("evaluation time (sum)", f"{wall:,.1f} s"),
        ("last evaluation finished", run.evaluations[-1].finished_at),
    ]
    body = definition_table(pairs)
    for name, value in (("search config", meta.search_config), ("evaluator identity", config)):
        body += (
            f"<details><summary>{esc(name)}</summary>"
            f"<pre>{esc(json.dumps(value, indent=2, sort_keys=True))}</pre></details>"
        )
    if meta.grammar_text:  # the grammar as searched, whatever became of its file since
        lines = meta.grammar_text.count("\n") + 1
        body += (
            f"<details><summary>grammar source ({lines:,} lines, as stored)</summary>"
            f"<pre>{esc(meta.grammar_text)}</pre></details>"
        )
    return Section("configuration", "Configuration", body)


def _rewards(run: RunContents) -> Section:
    best = max((r.reward for r in run.valid), default=None)
    caption = (
        f"Reward of every evaluation and the best so far ({len(run.valid):,} valid of "
        f"{len(run.evaluations):,}; best {_number(best)}). A reward of 4.00 is standing still, "
        f"6.00 walking forward at about 1 m/s."
    )
    per_terrain = None
    if run.meta.combine is not None:  # a multi-terrain search: each terrain's own results too
        keys = {key: label for label, key, _ in run.evaluators}
        per_terrain = {label: [] for label in keys.values()}
        for r in run.terrain_results:
            if r.evaluator in keys and r.eval_index is not None:
                per_terrain[keys[r.evaluator]].append((r.eval_index, r.reward))
        caption += " Thin lines: the best reward so far on each terrain alone."
    png = reward_curve_png(run.evaluations, per_terrain)
    return Section("rewards", "Reward curve", Figure(png, caption).html())


def _terrains(run: RunContents) -> Section:
    rows = [
        (
            row.terrain,
            f"{row.evaluations:,}",
            f"{row.valid:,}",
            _number(row.best),
            _number(row.mean),
            _number(row.median),
        )
        for row in terrain_rows(run)
    ]
    header = ("terrain", "evaluations", "valid", "best", "mean", "median")
    body = html_table(header, rows, numeric=(1, 2, 3, 4, 5))
    reasons = run.invalid_reasons()
    if reasons:
        body += "<h3>Why designs were invalid</h3>" + html_table(
            ("reason", "evaluations"), [(r, f"{n:,}") for r, n in reasons], numeric=(1,)
        )
    return Section("terrains", "Per-terrain results", body)


def _design_graph(grammar: Any, record: Any) -> Any:
    from rgdsl.derive import replay, replay_indices

    return replay(grammar, replay_indices(grammar, record.rule_indices))


def _terrain_result(run: RunContents, record: Any, terrain: str) -> tuple[int, float | None]:
    """The seed and reward of the design's best result on ``terrain``: the record's own when
    the store has no per-terrain rows, its seed and no reward when ``terrain`` has not
    evaluated this design (a terrain ``rgc eval-store`` has not reached yet)."""
    if not run.evaluators:
        return record.eval_seed, record.reward
    best = run.best_on(record.design_hash, terrain)
    if best is None:
        return record.eval_seed, None
    return best.eval_seed, best.reward


def _gait_caption(gait: Any, frames: int) -> str:
    if gait.reproduced:
        same = "the same as stored"
    elif gait.stored_reward is None:
        same = "the store has no valid result of this design on this terrain to compare"
    else:
        same = (
            f"stored {_number(gait.stored_reward)}: not reproduced, so this is not exactly the "
            f"gait the search scored"
        )
    return (
        f"Gait on {gait.terrain}: {frames} instants of the optimised episode, faint (early) to "
        f"solid (late). Re-evaluated with seed {gait.seed}: reward "
        f"{_number(gait.replayed_reward)}, {same}."
    )


def _design_article(
    run: RunContents,
    rank: int,
    record: Any,
    graph: Any,
    settings: list[ReplaySetting],
    options: ReportOptions,
    say: Progress,
) -> str:
    figures: list[str] = []
    problems: list[str] = []
    size = options.pictures
    if graph is not None:
        still = settings[0] if settings else ReplaySetting(terrain=run.terrains[0], profile="")
        say(f"rendering design {rank}")
        try:
            png = render_design(graph, still, size.still)
            figures.append(Figure(png, f"Start pose on {still.terrain}.").html())
        except RgError as err:
            problems.append(f"no still: {err}")
        if rank <= options.gaits:
            for setting in settings:
                seed, stored = _terrain_result(run, record, setting.terrain)
                say(
                    f"re-evaluating design {rank} on {setting.terrain} ({setting.profile} "
                    f"profile, seed {seed}) for its time-lapse"
                )
                gait = record_gait(graph, record, setting, size, seed=seed, stored_reward=stored)
                if gait.timelapse is not None:
                    figures.append(Figure(gait.timelapse, _gait_caption(gait, size.frames)).html())
                else:
                    problems.append(f"no time-lapse on {setting.terrain}: {gait.note}")
    score = f"reward {_number(record.reward)}"
    if len(run.terrains) > 1:
        per = ", ".join(f"{t} {_number(_terrain_result(run, record, t)[1])}" for t in run.terrains)
        score = f"score {_number(record.reward)} ({per})"
    header = (
        f"#{rank} · {score} · iteration {record.iteration} · "
        f"{_count(len(record.rule_names), 'rule')} · design {record.design_hash[:12]}"
    )
    rules = "".join(f"<li>{esc(name)}</li>" for name in record.rule_names)
    notes = "".join(f'<p class="note">{esc(p)}</p>' for p in problems)
    return (
        f'<article class="design"><h3>{esc(header)}</h3>{"".join(figures)}{notes}'
        f"<details open><summary>Derivation ({_count(len(record.rule_names), 'rule')}, in order)"
        f'</summary><ol class="rules">{rules}</ol></details></article>'
    )


def _designs(run: RunContents, options: ReportOptions, say: Progress) -> Section:
    ranked = top_designs(run, options.top)
    if not ranked:
        return Section("designs", "Top designs", "<p>No valid design in this store.</p>")
    settings = replay_settings(run.evaluators)
    intro: list[str] = []
    grammar = None
    if options.render:
        from rgdsl.store.grammar import grammar_of

        try:
            grammar = grammar_of(run.meta, where=str(run.path))
        except RgError as err:
            intro.append(f"No pictures: {err}")
    else:
        intro.append("Pictures were not drawn (no offscreen OpenGL, or --no-render).")
    if options.render and not settings and options.gaits:
        intro.append(
            "No time-lapses: the store does not record how its designs were evaluated (an "
            "import of the original's CSV logs), so their gaits cannot be replayed."
        )
    articles = []
    for rank, record in enumerate(ranked, start=1):
        graph = None
        if grammar is not None:
            try:
                graph = _design_graph(grammar, record)
            except RgError as err:
                intro.append(f"Design #{rank} does not replay in the store's grammar: {err}")
        articles.append(_design_article(run, rank, record, graph, settings, options, say))
    lead = (
        f"<p>The {len(ranked)} best designs by their best valid reward (as <code>rgc best"
        f"</code> ranks them). The store keeps rewards, not controls, so each time-lapse comes "
        f"from re-evaluating the design with the store's evaluator settings and its seed.</p>"
    )
    notes = "".join(f'<p class="note">{esc(n)}</p>' for n in intro)
    return Section("designs", "Top designs", lead + notes + "".join(articles))


def _learning(run: RunContents) -> Section | None:
    if not run.training:
        return None
    caption = (
        f"GHS's value network: mean training loss and the prediction error of each evaluated "
        f"design ({len(run.training):,} learning phases), with the exploration rate ε."
    )
    return Section(
        "learning", "GHS learning curves", Figure(learning_curves_png(run.training), caption).html()
    )


def build_report(
    path: str | Path, options: ReportOptions | None = None, progress: Progress | None = None
) -> str:
    """The HTML text of the report of the store at ``path``.

    ``progress`` is told what is being simulated or drawn (a report with time-lapses runs one
    evaluation per pictured gait). MuJoCo pictures need an offscreen OpenGL backend chosen
    before MuJoCo is imported (:func:`rgdsl.mjcf.render.select_gl_backend`).
    """
    options = options or ReportOptions()
    say = progress or (lambda _message: None)
    run = read_run(path)
    sections = [_configuration(run), _rewards(run), _terrains(run)]
    if options.top > 0:
        sections.append(_designs(run, options, say))
    pareto = _pareto(run, options)
    if pareto is not None:
        sections.append(pareto)
    learning = _learning(run)
    if learning is not None:
        sections.append(learning)
    when = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")
    subtitle = (
        f"{run.meta.backend} search of grammar {run.meta.grammar_name!r} on {run.meta.terrain}; "
        f"report written {when}"
    )
    return page(f"rgdsl report: {Path(path).name}", subtitle, sections)


#: Rows of a front's table shown in the page (a 20,000-design run can have long fronts).
FRONT_ROWS = 25


def _front_table(run: RunContents, group: tuple[str, ...], front: Any) -> str:
    table = run.terrain_table
    cols = table.columns(group)
    order = sorted(front, key=lambda i: -float(table.rewards[i, cols[0]]))
    rows = []
    for i in order[:FRONT_ROWS]:
        design = table.designs[i]
        rewards = [f"{table.rewards[i, c]:.4f}" for c in cols]
        rows.append((design.design_hash[:12], *rewards, ", ".join(design.rule_names)))
    body = html_table(
        ("design", *group, "derivation (rule names)"), rows, numeric=tuple(range(1, 1 + len(group)))
    )
    if len(order) > FRONT_ROWS:
        body += f"<p>… and {len(order) - FRONT_ROWS} more designs on this front.</p>"
    return body


def _pareto(run: RunContents, options: ReportOptions) -> Section | None:
    """Fronts of every pair of terrains and of all of them (a store with several terrains)."""
    table = run.terrain_table
    if table is None or len(table.terrains) < 2:
        return None
    import io

    from rgdsl.pareto.plot import plot_fronts

    parts = []
    grammar = None
    if options.render:
        from rgdsl.store.grammar import grammar_of

        try:
            grammar = grammar_of(run.meta, where=str(run.path))
        except RgError as err:
            parts.append(f'<p class="note">No thumbnails: {esc(err)}</p>')
    buffer = io.BytesIO()
    try:
        plot_fronts(
            table, buffer, grammar=grammar, thumbnails=grammar is not None, image_format="png"
        )
        caption = (
            "Each pair of terrains: every design valid on both (grey), the Pareto-optimal ones "
            "highlighted and numbered" + (", drawn below each panel." if grammar else ".")
        )
        parts.append(Figure(buffer.getvalue(), caption).html())
    except RgError as err:
        parts.append(f'<p class="note">No Pareto plot: {esc(err)}</p>')
    for group, front in table.fronts().items():
        valid = int(table.valid_on(group).sum())
        title = " and ".join(group)
        parts.append(
            f"<h3>Front on {esc(title)}: {len(front)} of {valid} designs valid on "
            f"{'both' if len(group) == 2 else 'all'}</h3>" + _front_table(run, group, front)
        )
    lead = (
        f"<p>A design is Pareto-optimal when no other design is at least as good on every "
        f"terrain and better on one. {len(table.designs):,} designs on "
        f"{', '.join(table.terrains)}; each design's reward on a terrain is its best valid "
        f"result there.</p>"
    )
    return Section("pareto", "Pareto fronts", lead + "".join(parts))
