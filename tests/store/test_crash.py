"""A search killed with SIGKILL mid-run resumes without losing or repeating an evaluation."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
from kill_child import kill_once_stored

from rgdsl.search import get_backend, run_search
from rgdsl.search.toy import ToySpace, toy_reward
from rgdsl.store import SearchMeta, Store

SCRIPT = textwrap.dedent(
    """
    import json, sys, time
    from rgdsl.search import get_backend, run_search
    from rgdsl.search.toy import ToySpace, toy_reward
    from rgdsl.store import SearchMeta, Store

    def slow(state, seed):
        time.sleep(0.02)  # only so the parent can kill us mid-search
        return toy_reward(state, seed)

    path, name, config = sys.argv[1], sys.argv[2], json.loads(sys.argv[3])
    space = ToySpace()
    cls = get_backend(name)
    backend = cls(space, cls.config_from_dict(config), seed=0)
    meta = SearchMeta("toy", "toy-v1", "", "toy", {}, backend.config_dict(), name, 0)
    store, _ = Store.open_or_create(path, meta)
    run_search(backend, space, slow, store, iterations=int(sys.argv[4]), seed=0)
    """
)
ITERATIONS = 80
CONFIG = {"max_tries": 10}


def _backend(name: str, space: ToySpace):
    cls = get_backend(name)
    return cls(space, cls.config_from_dict(CONFIG), seed=0)


def _meta(backend) -> SearchMeta:
    return SearchMeta("toy", "toy-v1", "", "toy", {}, backend.config_dict(), backend.name, 0)


def _rows(store: Store) -> list[tuple]:
    return [(r.eval_index, r.iteration, r.rule_indices, r.reward) for r in store.iter_evaluations()]


@pytest.mark.skipif(not hasattr(signal, "SIGKILL"), reason="needs SIGKILL")
@pytest.mark.parametrize("name", ["random", "mcts"])
def test_sigkill_mid_search_loses_nothing_and_repeats_nothing(tmp_path: Path, name: str) -> None:
    path = tmp_path / "run.sqlite"
    script = tmp_path / "search.py"
    script.write_text(SCRIPT)
    args = [str(path), name, json.dumps(CONFIG), str(ITERATIONS)]
    proc = subprocess.Popen([sys.executable, str(script), *args])
    killed_at = kill_once_stored(proc, path, 20)

    with Store.open(path) as reader:
        survived = reader.count_evaluations()
    assert survived >= killed_at  # nothing committed was lost

    space = ToySpace()
    calls = []

    def counting(state, seed):
        calls.append(seed)
        return toy_reward(state, seed)

    backend = _backend(name, space)
    store, resumed = Store.open_or_create(path, _meta(backend))
    assert resumed
    with store:
        summary = run_search(backend, space, counting, store, iterations=ITERATIONS, seed=0)
        rows = _rows(store)
    assert summary.iterations_done == ITERATIONS
    indices = [r[0] for r in rows]
    assert indices == list(range(len(rows)))  # no gap, no duplicate
    assert len(calls) == len(rows) - survived  # finished evaluations were not repeated

    ref_backend = _backend(name, space)
    with Store.create(tmp_path / "ref.sqlite", _meta(ref_backend)) as ref:
        run_search(ref_backend, space, toy_reward, ref, iterations=ITERATIONS, seed=0)
        assert rows == _rows(ref)
