"""Multi-terrain objectives: combinations, the combined evaluator, per-terrain rows, re-scoring."""

from __future__ import annotations

import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
from kill_child import kill_once_stored
from toy_terrains import meta, multi

from rgdsl.diag import ConfigError, StoreError
from rgdsl.search import Outcome, TerrainOutcome, get_backend, run_search
from rgdsl.search.executors import SerialExecutor
from rgdsl.search.objectives import Combination, parse_terrains, rescore
from rgdsl.search.toy import ToySpace
from rgdsl.store import Store

SMALL = {"ghs": {"max_nodes": 16, "opt_iter": 1, "num_samples": 2}, "random": {}, "mcts": {}}


def _parts(*rewards: float | None) -> list[TerrainOutcome]:
    names = ("flat", "ridged", "wall")
    return [
        TerrainOutcome(names[i], f"k{i}", r, "" if r is not None else "self-collision")
        for i, r in enumerate(rewards)
    ]


# -- parsing ---------------------------------------------------------------------------------


def test_terrains_are_split_at_commas_and_trimmed() -> None:
    assert parse_terrains("flat, ridged,wall") == ("flat", "ridged", "wall")


@pytest.mark.parametrize("text", ["", "flat,", ",flat", "flat,,ridged"])
def test_an_empty_terrain_name_is_refused(text: str) -> None:
    with pytest.raises(ConfigError, match="terrain names separated by commas"):
        parse_terrains(text)


def test_a_terrain_listed_twice_is_refused() -> None:
    with pytest.raises(ConfigError, match="'flat' is listed twice"):
        parse_terrains("flat,ridged,flat")


def test_weights_must_number_the_terrains() -> None:
    with pytest.raises(ConfigError, match=r"3 weight\(s\) for 2 terrain\(s\) \(flat, ridged\)"):
        Combination.parse("weighted:0.5,0.3,0.2", ("flat", "ridged"))


def test_a_negative_weight_is_refused() -> None:
    with pytest.raises(ConfigError, match=r"weight -0\.3 must be a finite number >= 0"):
        Combination.parse("weighted:1.3,-0.3", ("flat", "ridged"))


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("median", "unknown combination 'median'"),
        ("weighted", "give one weight per terrain"),
        ("weighted:a,b", "weight 'a' is not a number"),
        ("weighted:0,0", "at least one weight must be above 0"),
        ("weighted:nan,1", "must be a finite number"),
        ("mean:1,2", "mean takes no weights"),
    ],
)
def test_a_bad_combination_says_what_is_wrong(text: str, message: str) -> None:
    with pytest.raises(ConfigError, match=message):
        Combination.parse(text, ("flat", "ridged"))


def test_a_combination_reads_back_its_own_text() -> None:
    for text in ("mean", "min", "weighted:0.7,0.3"):
        assert Combination.parse(text, ("a", "b")).spec == text


# -- combining -------------------------------------------------------------------------------


def test_mean_min_and_weighted_of_worked_numbers() -> None:
    parts = _parts(5.0, 4.0)
    assert Combination.parse("mean", ("flat", "ridged")).outcome(parts).reward == 4.5
    assert Combination.parse("min", ("flat", "ridged")).outcome(parts).reward == 4.0
    weighted = Combination.parse("weighted:0.7,0.3", ("flat", "ridged"))
    assert weighted.outcome(parts).reward == pytest.approx(0.7 * 5.0 + 0.3 * 4.0)


def test_invalid_on_one_terrain_is_invalid_with_that_terrain_named() -> None:
    out = Combination.parse("mean", ("flat", "ridged", "wall")).outcome(_parts(5.0, None, 4.0))
    assert out.reward is None
    assert out.reason == "invalid on ridged: self-collision"
    assert [p.terrain for p in out.parts] == ["flat", "ridged", "wall"]


def test_terrains_invalid_for_the_same_reason_share_it() -> None:
    out = Combination.parse("min", ("flat", "ridged", "wall")).outcome(_parts(None, None, 4.0))
    assert out.reason == "invalid on flat, ridged: self-collision"


def test_the_evaluator_runs_every_terrain_and_keeps_each_result() -> None:
    space = ToySpace()
    state = space.initial()
    for rule in (0, 0, 0, 0, 2, 3):  # "aaaabc": fine on flat, unstable on ridged
        state = space.step(state, rule)
    out = multi("mean")(state, 1)
    assert [(p.terrain, p.reward is None) for p in out.parts] == [
        ("flat", False),
        ("ridged", True),
    ]
    assert out.reason == "invalid on ridged: unstable (toy: 'aaaa')"


def test_each_terrain_is_stored_under_its_own_evaluator_key() -> None:
    evaluator = multi("mean")
    keys = [p.key for p in evaluator.parts]
    assert len(set(keys)) == 2
    assert evaluator.identity()["combine"] == "mean"


# -- in a search -----------------------------------------------------------------------------


def _search(tmp_path: Path, name: str, combine: str = "mean", iterations: int = 6):
    space = ToySpace()
    cls = get_backend(name)
    backend = cls(space, cls.config_from_dict(SMALL[name]), seed=0)
    evaluator = multi(combine)
    store, _ = Store.open_or_create(tmp_path / f"{name}.sqlite", meta(backend, evaluator))
    seen: list[Outcome] = []
    observe = backend.observe

    def spy(proposal, outcome):
        seen.append(outcome)
        return observe(proposal, outcome)

    backend.observe = spy  # type: ignore[method-assign]
    with store:
        run_search(
            backend,
            space,
            evaluator,
            store,
            iterations=iterations,
            seed=0,
            executor=SerialExecutor(),
        )
    return tmp_path / f"{name}.sqlite", seen


@pytest.mark.parametrize("name", ["random", "mcts", "ghs"])
def test_every_backend_learns_the_combined_number(tmp_path: Path, name: str) -> None:
    path, seen = _search(tmp_path, name)
    with Store.open(path) as store:
        rows = list(store.iter_evaluations())
        parts = {(r.eval_index, r.terrain): r for r in store.iter_terrain_results()}
    assert len(seen) == len(rows) > 0
    for rec, outcome in zip(rows, seen, strict=True):
        flat, ridged = parts[(rec.eval_index, "flat")], parts[(rec.eval_index, "ridged")]
        assert flat.eval_seed == ridged.eval_seed == rec.eval_seed
        if flat.valid and ridged.valid:
            assert outcome.reward == rec.reward == pytest.approx((flat.reward + ridged.reward) / 2)
        else:
            assert outcome.reward is None and rec.reward is None
            assert rec.reason.startswith("invalid on ")


def test_a_finished_search_is_rescored_without_simulating(tmp_path: Path) -> None:
    path, _ = _search(tmp_path, "random", "mean", iterations=10)
    with Store.open(path) as store:
        by_index = {}
        for r in store.iter_terrain_results():
            by_index.setdefault(r.eval_index, {})[r.terrain] = r.reward
        scored = rescore(store, Combination.parse("min", ("flat", "ridged")))
    assert len(scored) >= 10
    for rec, outcome in scored:
        rewards = by_index[rec.eval_index]
        if None in rewards.values():
            assert outcome.reward is None
        else:
            assert outcome.reward == min(rewards.values())


def test_rescoring_a_single_terrain_of_a_two_terrain_search(tmp_path: Path) -> None:
    path, _ = _search(tmp_path, "random", "mean")
    with Store.open(path) as store:
        ridged = {
            r.eval_index: r.reward for r in store.iter_terrain_results() if r.terrain == "ridged"
        }
        scored = rescore(store, Combination.parse("mean", ("ridged",)))
    assert {rec.eval_index: o.reward for rec, o in scored} == ridged


def test_rescoring_with_a_terrain_the_store_lacks_names_eval_store(tmp_path: Path) -> None:
    path, _ = _search(tmp_path, "random")
    with Store.open(path) as store, pytest.raises(StoreError, match="rgc eval-store"):
        rescore(store, Combination.parse("mean", ("flat", "wall")))


def test_resuming_with_another_combination_is_refused(tmp_path: Path) -> None:
    path, _ = _search(tmp_path, "random", "mean")
    space = ToySpace()
    backend = get_backend("random")(space, seed=0)
    with pytest.raises(StoreError, match=r"evaluator_config\.combine"):
        Store.open_or_create(path, meta(backend, multi("min")))


SCRIPT = textwrap.dedent(
    """
    import sys, time
    sys.path.insert(0, sys.argv[2])
    import toy_terrains
    from rgdsl.search import get_backend, run_search
    from rgdsl.search.objectives import TerrainEvaluator, MultiTerrainEvaluator
    from rgdsl.search.toy import ToySpace
    from rgdsl.store import Store

    def slow(state, seed):
        time.sleep(0.01)  # only so the parent can kill us mid-search
        return toy_terrains.ridged(state, seed)

    evaluator = toy_terrains.multi("mean")
    evaluator = MultiTerrainEvaluator(
        (evaluator.parts[0], TerrainEvaluator("ridged", evaluator.parts[1].identity, slow)),
        evaluator.combination,
    )
    space = ToySpace()
    backend = get_backend("random")(space, seed=0)
    store, _ = Store.open_or_create(sys.argv[1], toy_terrains.meta(backend, evaluator))
    run_search(backend, space, evaluator, store, iterations=int(sys.argv[3]), seed=0)
    """
)


@pytest.mark.skipif(not hasattr(signal, "SIGKILL"), reason="needs SIGKILL")
def test_a_multi_terrain_search_killed_mid_run_resumes_with_every_part(tmp_path: Path) -> None:
    path = tmp_path / "run.sqlite"
    script = tmp_path / "search.py"
    script.write_text(SCRIPT)
    here = str(Path(__file__).parent)
    proc = subprocess.Popen([sys.executable, str(script), str(path), here, "60"])
    kill_once_stored(proc, path, 15)
    with Store.open(path) as reader:
        survived = reader.count_evaluations()
        parts = list(reader.iter_terrain_results())
    assert len(parts) == 2 * survived  # an evaluation and its parts commit together

    space = ToySpace()
    backend = get_backend("random")(space, seed=0)
    evaluator = multi("mean")
    store, resumed = Store.open_or_create(path, meta(backend, evaluator))
    assert resumed
    with store:
        run_search(backend, space, evaluator, store, iterations=60, seed=0)
        rows = [(r.eval_index, r.design_hash, r.reward) for r in store.iter_evaluations()]
        parts = list(store.iter_terrain_results())
    assert [r[0] for r in rows] == list(range(len(rows)))
    assert len(parts) == 2 * len(rows)

    ref_backend = get_backend("random")(space, seed=0)
    with Store.create(tmp_path / "ref.sqlite", meta(ref_backend, evaluator)) as ref:
        run_search(ref_backend, space, evaluator, ref, iterations=60, seed=0)
        assert rows == [(r.eval_index, r.design_hash, r.reward) for r in ref.iter_evaluations()]
