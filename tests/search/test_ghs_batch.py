"""GHS with -j N: one design phase proposes N distinct designs, one learning phase per N
outcomes, deterministic and resumable exactly (toy grammar, no simulator)."""

from __future__ import annotations

import json

import pytest

from rgdsl.search import Outcome, run_search
from rgdsl.search.checkpoint import CheckpointError
from rgdsl.search.executors import SerialExecutor
from rgdsl.search.ghs import GHSConfig, GHSSearch
from rgdsl.search.toy import ToySpace, toy_reward

FAST = {"max_nodes": 16, "opt_iter": 2, "num_samples": 4, "num_iterations": 16}


def _ghs(space: ToySpace, workers: int, seed: int = 0, **changes: object) -> GHSSearch:
    search = GHSSearch(space, GHSConfig(**{**FAST, **changes}), seed=seed)
    search.plan(workers)
    return search


class Stop:
    """The toy reward; raises KeyboardInterrupt instead of evaluation ``stop_after + 1``."""

    def __init__(self, stop_after: int) -> None:
        self.calls, self.stop_after = 0, stop_after

    def __call__(self, state, seed: int) -> Outcome:
        if self.calls >= self.stop_after:
            raise KeyboardInterrupt
        self.calls += 1
        return toy_reward(state, seed)


def _search(space, store, *, workers: int, iterations: int, evaluate=toy_reward, **kw) -> None:
    run_search(
        _ghs(space, 1, seed=kw.pop("seed", 0)),  # the driver tells it -j
        space,
        evaluate,
        store,
        iterations=iterations,
        seed=0,
        workers=workers,
        executor=SerialExecutor(),
        **kw,
    )


def _rows(store) -> list[tuple]:
    return [
        (r.eval_index, r.iteration, r.rule_indices, r.reward, r.info)
        for r in store.iter_evaluations()
    ]


def test_a_design_phase_proposes_j_distinct_designs(space: ToySpace) -> None:
    search = _ghs(space, 4, eps_start=0.0, eps_end=0.0)  # greedy walks: all alike
    designed: list[int] = []
    inner = search._design
    search._design = lambda m: designed.append(m) or inner(m)  # type: ignore[method-assign]
    batch = [search.propose() for _ in range(4)]
    assert designed == [4]
    assert len({p.state.key for p in batch}) == 4
    assert [p.iteration for p in batch] == [0, 1, 2, 3]
    assert all(space.is_complete(p.state) for p in batch)


def test_the_driver_gets_j_distinct_designs_per_batch(space: ToySpace, new_store) -> None:
    store = new_store(_ghs(space, 4), batch=4)
    _search(space, store, workers=4, iterations=12)
    rows = list(store.iter_evaluations())
    assert len(rows) == 12
    for at in range(0, 12, 4):
        assert len({r.design_hash for r in rows[at : at + 4]}) == 4
    assert all(r.info["designed_together"] == 4 for r in rows)


def test_learning_runs_once_per_j_outcomes(space: ToySpace) -> None:
    search = _ghs(space, 4)
    trained: list[int] = []
    inner = search.train
    search.train = lambda: trained.append(search.iterations_done) or inner()  # type: ignore[method-assign]
    for _ in range(2):
        batch = [search.propose() for _ in range(4)]
        for p in batch:
            search.observe(p, toy_reward(p.state))
    assert trained == [3, 7]  # after the 4th and the 8th outcome
    assert len(search.vhat) >= len({p.state.key for p in batch})


def test_the_same_seed_and_j_give_the_same_search(space: ToySpace, new_store) -> None:
    a = new_store(_ghs(space, 4), batch=4, name="a.sqlite")
    b = new_store(_ghs(space, 4), batch=4, name="b.sqlite")
    _search(space, a, workers=4, iterations=12)
    _search(space, b, workers=4, iterations=12)
    assert _rows(a) == _rows(b)


@pytest.mark.parametrize("asynchronous", [False, True])
def test_an_interrupted_j4_search_resumes_exactly(
    space: ToySpace, new_store, asynchronous: bool
) -> None:
    ref = new_store(_ghs(space, 4), batch=4, name="ref.sqlite")
    _search(space, ref, workers=4, iterations=16, asynchronous=asynchronous)
    store = new_store(_ghs(space, 4), batch=4)
    with pytest.raises(KeyboardInterrupt):
        _search(
            space, store, workers=4, iterations=16, evaluate=Stop(10), asynchronous=asynchronous
        )
    kept = store.count_evaluations()  # asynchronously, those the backend was told of
    assert kept == (8 if asynchronous else 10)
    again = Stop(10**6)
    _search(space, store, workers=4, iterations=16, evaluate=again, asynchronous=asynchronous)
    assert again.calls == 16 - kept  # nothing stored runs twice
    assert _rows(store) == _rows(ref)
    assert [t.loss for t in store.iter_training()] == [t.loss for t in ref.iter_training()]


def test_a_checkpoint_keeps_the_designs_not_yet_sent_out_and_the_unlearned_outcomes(
    space: ToySpace,
) -> None:
    a = _ghs(space, 4, seed=2)
    for p in [a.propose() for _ in range(4)]:
        a.observe(p, toy_reward(p.state))
    for p in [a.propose() for _ in range(2)]:  # a run that ends mid-phase, as -n 6 does
        a.observe(p, toy_reward(p.state))
    state = json.loads(a.checkpoint())["state"]
    assert (len(state["queue"]), state["unlearned"]) == (2, 2)
    b = _ghs(space, 4, seed=99)
    b.restore(a.checkpoint())
    for _ in range(8):
        pa, pb = a.propose(), b.propose()
        assert (pa.state.key, pa.iteration, pa.info) == (pb.state.key, pb.iteration, pb.info)
        ta, tb = a.observe(pa, toy_reward(pa.state)), b.observe(pb, toy_reward(pb.state))
        assert ta == tb


def test_a_queued_design_that_is_no_derivation_is_refused(space: ToySpace) -> None:
    a = _ghs(space, 4)
    a.propose()
    blob = json.loads(a.checkpoint())
    blob["state"]["queue"][0]["rules"] = [len(space.rule_names) - 1] * 40
    with pytest.raises(CheckpointError, match=r"state\.queue\[0\]\.rules"):
        _ghs(space, 4).restore(json.dumps(blob).encode())


def test_j1_designs_one_candidate_set_per_proposal_and_learns_every_outcome(
    space: ToySpace,
) -> None:
    search = _ghs(space, 1)
    trained: list[int] = []
    inner = search.train
    search.train = lambda: trained.append(search.iterations_done) or inner()  # type: ignore[method-assign]
    for _ in range(3):
        p = search.propose()
        assert "designed_together" not in p.info
        search.observe(p, toy_reward(p.state))
    assert trained == [0, 1, 2]
    assert not search._queue
