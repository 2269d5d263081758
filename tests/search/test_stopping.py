"""Stopping a search at a target score or a CPU budget (rgdsl.search.stopping), on the toy.

The CPU clock is a counter the toy search advances: 10 "seconds" per evaluation and 1 per
proposal (the driver's own work), so every tick is known exactly.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import meta_for

from rgdsl.diag import StoreError
from rgdsl.search import Outcome, run_search
from rgdsl.search.random_search import RandomSearch
from rgdsl.search.stopping import CpuWatch, StopSearch, Tick, summarise, time_to_target
from rgdsl.search.toy import ToySpace, toy_reward
from rgdsl.store import Store


class Clock:
    def __init__(self) -> None:
        self.now = 0.0
        self.evaluations = 0

    def __call__(self) -> float:
        return self.now

    def evaluate(self, state, seed: int) -> Outcome:
        self.now += 10.0
        self.evaluations += 1
        return toy_reward(state)


def search(
    path: Path, clock: Clock, *, threshold: float, budget: float, ticks: list[Tick] = ()
) -> tuple[str, CpuWatch]:
    """One sitting of seed 3's random search with a watch; the reason it stopped."""
    backend = RandomSearch(ToySpace(), seed=3)
    propose = backend.propose

    def costly_propose():
        clock.now += 1.0
        return propose()

    backend.propose = costly_propose
    watch = CpuWatch(
        score=lambda r: r.reward, threshold=threshold, budget_s=budget, ticks=ticks, clock=clock
    )
    store, _ = Store.open_or_create(path, meta_for(backend, seed=3))
    with store:
        watch.open(path)
        try:
            # no checkpoint, so a second sitting replays every stored evaluation
            run_search(
                backend,
                ToySpace(),
                clock.evaluate,
                store,
                iterations=10_000,
                seed=3,
                progress=watch,
                checkpoint_every=10_000,
            )
        except StopSearch as stop:
            return stop.reason, watch
        finally:
            watch.close()
    return "finished", watch


def test_the_search_stops_at_its_first_evaluation_that_reaches_the_target(tmp_path) -> None:
    reason, watch = search(tmp_path / "run.sqlite", Clock(), threshold=0.7, budget=1e9)
    assert reason == "target"
    scores = [t.score for t in watch.ticks]
    assert scores[-1] >= 0.7
    assert all(s is None or s < 0.7 for s in scores[:-1])
    with Store.open(tmp_path / "run.sqlite") as store:
        assert store.count_evaluations() == len(watch.ticks)


def test_every_evaluation_is_ticked_with_the_cpu_time_spent_when_it_was_in(tmp_path) -> None:
    reason, watch = search(tmp_path / "run.sqlite", Clock(), threshold=2.0, budget=55.0)
    assert reason == "budget"
    assert [t.cpu_s for t in watch.ticks] == [11.0, 22.0, 33.0, 44.0, 55.0]
    assert [t.index for t in watch.ticks] == [0, 1, 2, 3, 4]


def test_a_capped_search_continued_with_a_larger_budget_is_the_run_straight_through(
    tmp_path,
) -> None:
    straight = search(tmp_path / "straight.sqlite", Clock(), threshold=2.0, budget=110.0)[1]
    clock = Clock()
    first = search(tmp_path / "run.sqlite", clock, threshold=2.0, budget=55.0)[1]
    reason, second = search(
        tmp_path / "run.sqlite", clock, threshold=2.0, budget=110.0, ticks=first.ticks
    )
    assert reason == "budget"
    assert second.ticks == straight.ticks  # the replay's proposals are not counted
    assert clock.evaluations == len(straight.ticks)  # nothing was simulated twice


def test_a_row_stored_but_never_ticked_is_counted_with_its_wall_time(tmp_path) -> None:
    path = tmp_path / "run.sqlite"
    first = search(path, Clock(), threshold=2.0, budget=55.0)[1]
    lost = first.ticks.pop()  # killed between the commit and the tick
    watch = CpuWatch(score=lambda r: r.reward, threshold=2.0, budget_s=1e9, ticks=first.ticks)
    watch.open(path)
    watch.close()
    with Store.open(path) as store:
        wall = list(store.iter_evaluations())[-1].wall_time
    assert watch.ticks[-1].index == lost.index
    assert watch.ticks[-1].estimated
    assert watch.ticks[-1].cpu_s == pytest.approx(first.ticks[-1].cpu_s + wall)


def test_ticks_of_a_longer_copy_of_the_search_are_refused(tmp_path) -> None:
    first = search(tmp_path / "run.sqlite", Clock(), threshold=2.0, budget=55.0)[1]
    search(tmp_path / "fresh.sqlite", Clock(), threshold=2.0, budget=22.0)
    watch = CpuWatch(score=lambda r: r.reward, threshold=2.0, budget_s=1e9, ticks=first.ticks)
    with pytest.raises(StoreError, match="holds 2 evaluations but 5 were ticked"):
        watch.open(tmp_path / "fresh.sqlite")


def test_time_to_target_is_the_first_tick_at_or_above_the_threshold() -> None:
    ticks = [Tick(0, 5.0, 4.0, 4.0), Tick(1, 9.0, None, None), Tick(2, 14.0, 5.5, 5.5)]
    assert time_to_target(ticks, 5.5) == ticks[2]
    assert time_to_target(ticks, 5.6) is None


def test_a_median_on_a_censored_run_is_reported_as_a_lower_bound() -> None:
    s = summarise([4.0, None, 31.0, 10.0], cap=30.0)  # 31 > cap: censored too
    assert (s.runs, s.found, s.censored) == (4, 2, 2)
    assert s.median is None and s.median_above == 20.0  # (10 + 30) / 2
    assert s.low == 4.0 and s.high is None
    assert summarise([4.0, 10.0, None], cap=30.0).median == 10.0
