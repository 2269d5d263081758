"""CSV exchange with the original's search logs (``mcts_<timestamp>.csv``,
docs/compatibility.md §6.1).

The original writes one row per evaluation with the columns ``iteration, rule_seq, opt_seed,
result``; ``rule_seq`` is a Python list of rule indices (``"[0, 7, 1, 13]"``), applied each at
its first applicable match. :func:`export_csv` writes those four columns first, then ours
(``design_hash, valid, reason, wall_time, worker``), then what produced the result
(``fidelity, screen_reward, stopped_at``: a screening search's screened-out design has
``fidelity`` ``screen``, no ``result`` and its screening score, so a spreadsheet does not
mistake it for an invalid design), then, for a store with results on several terrains, one
``reward[TERRAIN]`` column per terrain (empty where that terrain has no result for the
evaluation's design and seed). An invalid result is written ``None``.
:func:`import_csv` replays each sequence through :func:`rgdsl.derive.replay_indices` to
recover the design hash and rule names, and reports every row that does not replay; it reads
the fidelity columns back where a log has them (the original's logs have none: every row
is a full evaluation).
"""

from __future__ import annotations

import ast
import csv
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

from rgdsl.diag import RgError, StoreError
from rgdsl.store.records import EvaluationRecord
from rgdsl.store.sqlite import Store

__all__ = ["CSV_COLUMNS", "ImportReport", "export_csv", "import_csv", "read_original_csv"]

ORIGINAL_COLUMNS = ("iteration", "rule_seq", "opt_seed", "result")
CSV_COLUMNS = (
    *ORIGINAL_COLUMNS,
    "design_hash",
    "valid",
    "reason",
    "wall_time",
    "worker",
    "fidelity",
    "screen_reward",
    "stopped_at",
)
FIDELITIES = ("full", "screen")


def export_csv(store: Store, out: TextIO) -> int:
    """Write every evaluation of ``store`` to ``out``; returns the number of rows."""
    writer = csv.writer(out, lineterminator="\n")
    terrains = _terrain_rewards(store)
    writer.writerow([*CSV_COLUMNS, *(f"reward[{label}]" for label in terrains)])
    n = 0
    for r in store.iter_evaluations():
        key = (r.design_hash, r.eval_seed)
        writer.writerow(
            [
                r.iteration,
                str(list(r.rule_indices)),
                r.eval_seed,
                _number(r.reward),
                r.design_hash,
                int(r.valid),
                r.reason,
                f"{r.wall_time:.6g}",
                r.worker,
                r.fidelity,
                "" if r.screen_reward is None else repr(r.screen_reward),
                "" if r.stopped_at is None else r.stopped_at,
                *(_cell(rewards, key) for rewards in terrains.values()),
            ]
        )
        n += 1
    return n


def _terrain_rewards(store: Store) -> dict[str, dict[tuple[str, int], float | None]]:
    """``{terrain label: {(design hash, seed): reward}}`` when the store holds results on more
    than one terrain (a multi-terrain search, or one ``rgc eval-store`` added terrains to);
    empty otherwise, where ``result`` already is the one terrain's reward."""
    labels = {key: label for label, key, _ in store.evaluators()}
    if len(labels) < 2:
        return {}
    out: dict[str, dict[tuple[str, int], float | None]] = {label: {} for label in labels.values()}
    for t in store.iter_terrain_results():
        out[labels[t.evaluator]].setdefault((t.design_hash, t.eval_seed), t.reward)
    return out


def _cell(rewards: dict[tuple[str, int], float | None], key: tuple[str, int]) -> str:
    return _number(rewards[key]) if key in rewards else ""


def _number(reward: float | None) -> str:
    """A reward as the original's logs write it (``None``: no result)."""
    return "None" if reward is None else repr(reward)


@dataclass(frozen=True)
class OriginalRow:
    """One parsed row of an original log: ``line`` is its 1-based line number in ``path``."""

    path: str
    line: int
    iteration: int
    rules: tuple[int, ...]
    opt_seed: int
    result: float | None
    extra: dict[str, str]


def _parse_result(text: str) -> float | None:
    text = text.strip()
    if text in ("", "None", "nan", "NaN"):
        return None
    return float(text)


def read_original_csv(path: str | Path) -> tuple[list[OriginalRow], list[str]]:
    """Rows of a CSV with the original's columns, and one problem message per bad row."""
    path = Path(path)
    try:
        handle = path.open(newline="", encoding="utf-8")
    except OSError as err:
        raise StoreError(f"{path}: cannot read the CSV file ({err.strerror})") from None
    rows, problems = [], []
    with handle:
        reader = csv.DictReader(handle)
        missing = [c for c in ORIGINAL_COLUMNS if c not in (reader.fieldnames or ())]
        if missing:
            raise StoreError(
                f"{path}: not an original search log: missing column(s) {', '.join(missing)} "
                f"(expected {', '.join(ORIGINAL_COLUMNS)})"
            )
        for record in reader:
            line = reader.line_num
            try:
                seq = ast.literal_eval(record["rule_seq"].strip())
                if not isinstance(seq, (list, tuple)) or not all(isinstance(i, int) for i in seq):
                    raise ValueError("rule_seq is not a list of integers")
                rows.append(
                    OriginalRow(
                        str(path),
                        line,
                        int(record["iteration"]),
                        tuple(seq),
                        int(record["opt_seed"]),
                        _parse_result(record["result"]),
                        {k: v for k, v in record.items() if k not in ORIGINAL_COLUMNS and k},
                    )
                )
            except (ValueError, SyntaxError, TypeError) as err:
                problems.append(f"{path}:{line}: cannot parse the row ({err})")
    return rows, problems


@dataclass(frozen=True)
class ImportReport:
    imported: int
    problems: tuple[str, ...]


def import_csv(paths: Iterable[str | Path], grammar: Any, store: Store) -> ImportReport:
    """Add the rows of original logs to ``store`` (eval indices continue after its last).

    Each row's rule sequence is replayed in ``grammar``; rows that do not replay (or do not
    parse) are skipped and reported as ``file:line: why``.
    """
    from rgdsl.derive import canonical_hash, replay, replay_indices

    problems: list[str] = []
    index = store.count_evaluations()
    imported = 0
    names = grammar.rule_names
    for path in paths:
        rows, bad = read_original_csv(path)
        problems.extend(bad)
        for row in rows:
            try:
                graph = replay(grammar, replay_indices(grammar, row.rules))
            except RgError as err:
                problems.append(f"{row.path}:{row.line}: rule_seq {list(row.rules)}: {err}")
                continue
            valid = row.result is not None and row.extra.get("valid", "1") != "0"
            try:
                fidelity = _fidelity_of(row)
            except ValueError as err:
                problems.append(f"{row.path}:{row.line}: {err}")
                continue
            store.add_evaluation(
                EvaluationRecord(
                    eval_index=index,
                    iteration=row.iteration,
                    design_hash=canonical_hash(graph),
                    rule_names=tuple(names[i] for i in row.rules),
                    rule_indices=row.rules,
                    reward=row.result if valid else None,
                    reason=row.extra.get("reason", "") or ("" if valid else "invalid"),
                    eval_seed=row.opt_seed,
                    wall_time=float(row.extra.get("wall_time") or 0.0),
                    worker=row.extra.get("worker", "") or "imported",
                    **fidelity,
                )
            )
            index += 1
            imported += 1
    return ImportReport(imported, tuple(problems))


def _fidelity_of(row: OriginalRow) -> dict[str, Any]:
    """The fidelity fields of an exported row (all defaults for an original log's row)."""
    fidelity = row.extra.get("fidelity", "") or "full"
    if fidelity not in FIDELITIES:
        raise ValueError(f"fidelity {fidelity!r} is not one of {', '.join(FIDELITIES)}")
    screen = row.extra.get("screen_reward", "") or ""
    stopped = row.extra.get("stopped_at", "") or ""
    try:
        screen_reward = _parse_result(screen) if screen else None
    except ValueError:
        raise ValueError(f"screen_reward {screen!r} is not a number") from None
    if stopped and not stopped.isdigit():
        raise ValueError(f"stopped_at {stopped!r} is not a control step (a whole number)")
    if fidelity == "screen" and row.result is not None:
        raise ValueError("a screened-out row (fidelity 'screen') has a result; it has none")
    return {
        "fidelity": fidelity,
        "screen_reward": screen_reward,
        "stopped_at": int(stopped) if stopped else None,
    }
