"""Results stores for the report tests: real searches, and hand-made ones for what a small
search cannot produce on demand (training rows, hostile text, no evaluations)."""

from __future__ import annotations

from pathlib import Path

from click.testing import CliRunner

from rgdsl.store import EvaluationRecord, SearchMeta, Store, TrainingRecord


def searched(path: Path, *, algo: str = "random", iterations: int = 4, seed: int = 0) -> Path:
    """A real search of the standard grammar on flat with the tiny MPPI profile."""
    from rgdsl.cli.main import main

    args = [
        "search", "standard", "--algo", algo, "-n", str(iterations), "--profile", "tiny",
        "--depth", "16", "--seed", str(seed), "--store", str(path),
    ]  # fmt: skip
    result = CliRunner().invoke(main, args, catch_exceptions=False)
    assert result.exit_code == 0, result.output
    return path


def meta(**changes) -> SearchMeta:
    values = {
        "grammar_name": "standard",
        "grammar_hash": "0" * 64,
        "grammar_text": "",
        "terrain": "flat",
        "evaluator_config": {},
        "search_config": {},
        "backend": "random",
        "seed": 0,
    }
    return SearchMeta(**{**values, **changes})


def record(index: int, reward: float | None, *, design: str = "", rules=("make_robot",)):
    return EvaluationRecord(
        eval_index=index,
        iteration=index,
        design_hash=design or f"design{index}",
        rule_names=tuple(rules),
        rule_indices=tuple(range(len(rules))),
        reward=reward,
        reason="" if reward is not None else "the design collides with itself: link 1 with 2",
        eval_seed=index,
    )


def handmade(
    path: Path,
    records: list[EvaluationRecord],
    training: list[TrainingRecord] = (),
    **meta_changes,
) -> Path:
    with Store.create(path, meta(**meta_changes)) as store:
        for r in records:
            store.add_evaluation(r)
        for t in training:
            store.add_training(t)
    return path
