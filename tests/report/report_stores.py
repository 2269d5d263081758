"""Results stores for the report tests: real searches, and hand-made ones for what a small
search cannot produce on demand (training rows, hostile text, no evaluations)."""

from __future__ import annotations

from pathlib import Path

from click.testing import CliRunner

from rgdsl.store import EvaluationRecord, SearchMeta, Store, TrainingRecord


def searched(
    path: Path, *, algo: str = "random", iterations: int = 4, seed: int = 0, terrain="flat"
) -> Path:
    """A real search of the standard grammar with the tiny MPPI profile (``terrain`` may
    name several, ``flat,ridged``: a multi-terrain search scored by their mean)."""
    from rgdsl.cli.main import main

    args = [
        "search", "standard", "--algo", algo, "-n", str(iterations), "--profile", "tiny",
        "--depth", "16", "--seed", str(seed), "--store", str(path), "--terrain", terrain,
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


def identity(profile: str = "tiny") -> dict:
    return {"evaluator": "rgdsl.exec.evaluate", "profile": profile, "overrides": {}}


def multi_terrain(path: Path, rows: list[tuple[str, dict[str, float | None]]]) -> Path:
    """A flat+ridged store scored by the mean: ``rows`` are (design, {terrain: reward})."""
    from rgdsl.store import TerrainResult, evaluator_key

    terrains = [
        {"terrain": t, "identity": {**identity(), "terrain": t}} for t in ("flat", "ridged")
    ]
    keys = {t["terrain"]: evaluator_key(t["identity"]) for t in terrains}
    config = {"combine": "mean", "terrains": terrains}
    with Store.create(path, meta(terrain="flat,ridged", evaluator_config=config)) as store:
        for index, (design, rewards) in enumerate(rows):
            parts = tuple(
                TerrainResult(design, t, keys[t], index, r, "" if r is not None else "diverged")
                for t, r in rewards.items()
            )
            good = [r for r in rewards.values() if r is not None]
            mean = sum(good) / len(good) if len(good) == len(rewards) else None
            store.add_evaluation(record(index, mean, design=design), parts)
    return path
