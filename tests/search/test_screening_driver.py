"""run_search with a screening evaluator: what it is told, what it stores, what counts as best."""

from __future__ import annotations

import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
from kill_child import kill_once_stored
from toy_screening import ToyScreen

from rgdsl.search import Outcome, get_backend, run_search
from rgdsl.search.executors import SerialExecutor
from rgdsl.search.toy import ToySpace
from rgdsl.store import SearchMeta, Store


def _meta(backend) -> SearchMeta:
    return SearchMeta("toy", "toy-v1", "", "toy", {"kind": "toy-screen"}, {}, backend.name, 0)


def _search(path: Path, evaluate=None, iterations: int = 30, name: str = "random"):
    space = ToySpace()
    backend = get_backend(name)(space, seed=0)
    store, _ = Store.open_or_create(path, _meta(backend))
    with store:
        summary = run_search(
            backend,
            space,
            evaluate or ToyScreen(),
            store,
            iterations=iterations,
            seed=0,
            executor=SerialExecutor(),
        )
        rows = list(store.iter_evaluations())
        terrain_rows = list(store.iter_terrain_results())
    return summary, rows, terrain_rows


def test_each_evaluation_is_told_the_best_screening_score_observed_before_it(tmp_path) -> None:
    _, rows, _ = _search(tmp_path / "run.sqlite")
    best = None
    for r in rows:
        assert r.reason.endswith(f"told {best!r}")
        if r.screen_reward is not None:
            best = r.screen_reward if best is None else max(best, r.screen_reward)


def test_a_screened_out_design_is_stored_without_a_reward(tmp_path) -> None:
    _, rows, _ = _search(tmp_path / "run.sqlite")
    out = [r for r in rows if r.fidelity == "screen"]
    assert out, "the toy search screened nothing out, so this test proves nothing"
    assert all(r.reward is None and r.screen_reward is not None for r in out)
    assert all(r.screened_out and not r.valid for r in out)
    assert all(r.reason.startswith("screened out") for r in out)


def test_a_confirmed_design_keeps_its_full_reward_and_its_screening_score(tmp_path) -> None:
    _, rows, _ = _search(tmp_path / "run.sqlite")
    confirmed = [r for r in rows if r.fidelity == "full" and r.reward is not None]
    assert confirmed
    assert all(r.screen_reward == pytest.approx(r.reward + 5.0) for r in confirmed)


def test_the_best_reward_is_a_full_fidelity_one_never_a_screening_score(tmp_path) -> None:
    summary, rows, _ = _search(tmp_path / "run.sqlite")
    full = [r.reward for r in rows if r.fidelity == "full" and r.reward is not None]
    assert summary.best_reward == max(full)
    assert summary.best_reward < min(r.screen_reward for r in rows if r.screened_out)


def test_only_full_fidelity_results_become_terrain_rows(tmp_path) -> None:
    _, rows, terrain_rows = _search(tmp_path / "run.sqlite")
    full = {r.eval_index for r in rows if r.fidelity == "full" and r.reused_from is None}
    assert {t.eval_index for t in terrain_rows} == full


def test_the_backend_learns_the_screening_score_of_a_screened_out_design(tmp_path) -> None:
    seen: list[Outcome] = []

    space = ToySpace()
    backend = get_backend("random")(space, seed=0)
    observe = backend.observe
    backend.observe = lambda p, o: (seen.append(o), observe(p, o))[1]  # type: ignore[method-assign]
    with Store.create(tmp_path / "run.sqlite", _meta(backend)) as store:
        run_search(backend, space, ToyScreen(), store, iterations=20, seed=0)
    out = [o for o in seen if o.fidelity == "screen"]
    assert out and all(o.reward == o.screen_reward for o in out)


SCRIPT = textwrap.dedent(
    """
    import sys, time
    sys.path.insert(0, sys.argv[2])
    from dataclasses import dataclass
    from toy_screening import ToyScreen
    from rgdsl.search import get_backend, run_search
    from rgdsl.search.toy import ToySpace
    from rgdsl.store import SearchMeta, Store

    @dataclass(frozen=True)
    class Slow(ToyScreen):
        def against(self, best):
            return Slow(self.floor, self.margin, self.offset, best)

        def __call__(self, state, seed):
            time.sleep(0.01)  # only so the parent can kill us mid-search
            return super().__call__(state, seed)

    space = ToySpace()
    backend = get_backend(sys.argv[4])(space, seed=0)
    meta = SearchMeta("toy", "toy-v1", "", "toy", {"kind": "toy-screen"}, {}, backend.name, 0)
    store, _ = Store.open_or_create(sys.argv[1], meta)
    run_search(backend, space, Slow(), store, iterations=int(sys.argv[3]), seed=0)
    """
)


@pytest.mark.skipif(not hasattr(signal, "SIGKILL"), reason="needs SIGKILL")
@pytest.mark.parametrize("name", ["random", pytest.param("mcts", marks=pytest.mark.slow)])
def test_a_screening_search_killed_mid_run_resumes_to_the_uninterrupted_one(
    tmp_path: Path, name: str
) -> None:
    path = tmp_path / "run.sqlite"
    script = tmp_path / "search.py"
    script.write_text(SCRIPT)
    here = str(Path(__file__).parent)
    proc = subprocess.Popen([sys.executable, str(script), str(path), here, "60", name])
    kill_once_stored(proc, path, 15)

    def rows(found):
        return [
            (r.eval_index, r.design_hash, r.reward, r.fidelity, r.screen_reward, r.reason)
            for r in found
        ]

    _, resumed, _ = _search(path, iterations=60, name=name)
    _, reference, _ = _search(tmp_path / "ref.sqlite", iterations=60, name=name)
    assert rows(resumed) == rows(reference)
