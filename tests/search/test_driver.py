"""run_search: every evaluation committed, resumable replay, reuse of stored results."""

from __future__ import annotations

import os

import pytest
from rendezvous import Rendezvous

from rgdsl.diag import StoreError
from rgdsl.search import Outcome, eval_seed, get_backend, run_search
from rgdsl.search.toy import ToySpace, toy_reward
from rgdsl.store import EvaluationRecord

CONFIGS = {
    "random": {"max_tries": 50},
    "mcts": {"max_tries": 10},
    "ghs": {"max_nodes": 16, "opt_iter": 2, "num_samples": 4, "num_iterations": 12},
}


def _backend(name: str, space: ToySpace, seed: int = 0):
    cls = get_backend(name)
    return cls(space, cls.config_from_dict(CONFIGS[name]), seed=seed)


class Counting:
    """The toy reward, counting calls; raises KeyboardInterrupt on call ``stop_after + 1``."""

    def __init__(self, stop_after: int | None = None) -> None:
        self.calls = 0
        self.stop_after = stop_after

    def __call__(self, state, seed: int) -> Outcome:
        if self.stop_after is not None and self.calls >= self.stop_after:
            raise KeyboardInterrupt
        self.calls += 1
        return toy_reward(state, seed)


def _rows(store) -> list[tuple]:
    return [
        (r.eval_index, r.iteration, r.rule_indices, r.reward, r.eval_seed)
        for r in store.iter_evaluations()
    ]


def test_every_evaluation_is_recorded_in_proposal_order(space, new_store) -> None:
    backend = _backend("random", space)
    store = new_store(backend)
    summary = run_search(backend, space, toy_reward, store, iterations=10, seed=0)
    rows = list(store.iter_evaluations())
    assert [r.eval_index for r in rows] == list(range(summary.evaluations))
    assert sum(r.valid for r in rows) == 10 == summary.iterations_done
    assert all(r.eval_seed == eval_seed(0, r.eval_index) for r in rows)
    assert all(r.rule_names == tuple(space.rule_names[i] for i in r.rule_indices) for r in rows)
    assert summary.best_reward == max(r.reward for r in rows if r.valid)


@pytest.mark.parametrize("name", sorted(CONFIGS))
@pytest.mark.parametrize("checkpoint_every", [1, 3])
def test_an_interrupted_search_resumes_exactly(space, new_store, name, checkpoint_every) -> None:
    ref_backend = _backend(name, space)
    ref = new_store(ref_backend, name="ref.sqlite")
    run_search(ref_backend, space, toy_reward, ref, iterations=12, seed=0)

    first = _backend(name, space)
    store = new_store(first)
    with pytest.raises(KeyboardInterrupt):
        run_search(
            first,
            space,
            Counting(stop_after=7),
            store,
            iterations=12,
            seed=0,
            checkpoint_every=checkpoint_every,
        )
    assert store.count_evaluations() == 7
    again = Counting()
    run_search(
        _backend(name, space),
        space,
        again,
        store,
        iterations=12,
        seed=0,
        checkpoint_every=checkpoint_every,
    )
    assert _rows(store) == _rows(ref)
    assert again.calls == ref.count_evaluations() - 7  # nothing re-simulated


def test_resume_with_a_larger_budget_continues_the_iterations(space, new_store) -> None:
    backend = _backend("mcts", space)
    store = new_store(backend)
    run_search(backend, space, toy_reward, store, iterations=5, seed=0)
    summary = run_search(_backend("mcts", space), space, toy_reward, store, iterations=9, seed=0)
    assert summary.iterations_done == 9
    assert max(r.iteration for r in store.iter_evaluations()) == 8


def test_a_stored_result_for_the_same_design_and_seed_is_reused(space, new_store) -> None:
    probe = _backend("random", space).propose()
    backend = _backend("random", space)
    store = new_store(backend)
    store.add_evaluation(
        EvaluationRecord(
            eval_index=1000,
            iteration=0,
            design_hash=probe.state.key,
            rule_names=(),
            rule_indices=probe.state.rules,
            reward=0.25,
            reason="",
            eval_seed=eval_seed(0, 0),
        )
    )
    calls = Counting()
    run_search(backend, space, calls, store, iterations=1, seed=0)
    first = next(store.iter_evaluations())
    assert (first.eval_index, first.reward, first.reused_from) == (0, 0.25, 1000)
    assert calls.calls == 0


def test_replay_that_diverges_from_the_store_is_an_error(space, new_store) -> None:
    backend = _backend("random", space)
    store = new_store(backend)
    store.add_evaluation(
        EvaluationRecord(
            eval_index=0,
            iteration=0,
            design_hash="not-this-design",
            rule_names=(),
            rule_indices=(9,),
            reward=1.0,
            reason="",
            eval_seed=1,
        )
    )
    with pytest.raises(StoreError, match="replay diverged at evaluation 0"):
        run_search(backend, space, toy_reward, store, iterations=1, seed=0)


def test_resuming_with_another_batch_size_is_refused(space, new_store) -> None:
    backend = _backend("random", space)
    store = new_store(backend, batch=2)
    with pytest.raises(StoreError, match="-j 2"):
        run_search(backend, space, toy_reward, store, iterations=1, seed=0, workers=1)


def test_parallel_workers_give_the_same_search_as_serial_batches(
    space, new_store, tmp_path
) -> None:
    serial_backend = _backend("ghs", space)
    serial = new_store(serial_backend, batch=2, name="serial.sqlite")
    from rgdsl.search.executors import SerialExecutor as _Serial

    run_search(
        serial_backend,
        space,
        toy_reward,
        serial,
        iterations=6,
        seed=0,
        workers=2,
        executor=_Serial(),
    )
    backend = _backend("ghs", space)
    parallel = new_store(backend, batch=2, name="parallel.sqlite")
    # the toy reward, but the first two evaluations wait for each other: they can only both
    # finish promptly by running at once, in the pool's two worker processes
    meeting = Rendezvous(str(tmp_path))
    run_search(backend, space, meeting, parallel, iterations=6, seed=0, workers=2)
    assert _rows(parallel) == _rows(serial)
    assert [r.iteration for r in parallel.iter_evaluations()] == list(range(6))
    assert [t.iteration for t in parallel.iter_training()] == list(range(6))
    workers = {r.worker for r in parallel.iter_evaluations()}
    assert len(workers) == 2 and f"pid{os.getpid()}" not in workers, workers


def test_ghs_records_one_training_row_per_iteration(space, new_store) -> None:
    backend = _backend("ghs", space)
    store = new_store(backend)
    run_search(backend, space, toy_reward, store, iterations=4, seed=0)
    rows = list(store.iter_training())
    assert [r.iteration for r in rows] == [0, 1, 2, 3]
    assert rows[0].epsilon == pytest.approx(1.0)
    evals = list(store.iter_evaluations())
    assert all("epsilon" in r.info and "predicted" in r.info for r in evals)
    assert all(not k.startswith("_") for r in evals for k in r.info)
