"""rgc search / results / best / plot through click's CliRunner."""

from __future__ import annotations

import csv
import io
import math
import os
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner
from rgdsl.cli.main import main

from rgdsl.search import Outcome
from rgdsl.store import Store


def _stub_reward(self, state, seed: int) -> Outcome:
    """Cheap stand-in for MuJoCo: more links is better, mirrored legs invalid past 3."""
    n = state.graph.number_of_nodes()
    return Outcome(float(n) / 10.0 + (seed % 7) * 1e-3, "")


@pytest.fixture
def stub_evaluator(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr("rgdsl.app.evaluator.SimEvaluator.__call__", _stub_reward)


def _run(*args: str) -> object:
    return CliRunner().invoke(main, list(args), catch_exceptions=False)


def assert_simulated_or_refused(r) -> None:
    """A stored evaluation is either a simulated reward (standing still scores 4.0; results
    above 10 are refused as the original does) with no reason, or no reward and the reason."""
    if r.valid:
        assert 0.0 < r.reward < 10.0 and r.reason == "", (r.reward, r.reason)
    else:
        assert r.reward is None and r.reason.strip(), r.reason


@pytest.mark.parametrize("command", ["search", "results", "best", "plot"])
def test_help(command: str) -> None:
    result = _run(command, "--help")
    assert result.exit_code == 0 and "Usage" in result.output


@pytest.mark.parametrize("algo", ["random", "mcts", "ghs"])
def test_search_writes_a_store(tmp_path: Path, stub_evaluator: None, algo: str) -> None:
    store = tmp_path / "run.sqlite"
    # keep ε at 1 so the three iterations stay cheap and exploratory
    ghs = ["num_samples=2", "opt_iter=2", "eps_end=1.0", "eps_sample_end=1.0"]
    options = [x for o in ghs for x in ("--option", o)] if algo == "ghs" else []
    result = _run(
        "search",
        "standard",
        "--algo",
        algo,
        "-n",
        "3",
        "--store",
        str(store),
        "--profile",
        "tiny",
        *options,
    )
    assert result.exit_code == 0, result.output
    assert "3 iterations" in result.output and "best reward" in result.output
    with Store.open(store) as s:
        assert s.meta.backend == algo and s.meta.grammar_name == "standard"
        assert s.count_evaluations() >= 3
        assert len(list(s.iter_training())) == (3 if algo == "ghs" else 0)
    if algo == "ghs":  # the plot gains the learning panel
        out = tmp_path / "curve.png"
        assert _run("plot", str(store), "-o", str(out)).exit_code == 0
        assert out.stat().st_size > 0


def test_ghs_epsilon_decays_over_the_runs_iterations_and_keeps_that_length_on_resume(
    tmp_path: Path, stub_evaluator: None
) -> None:
    store = str(tmp_path / "run.sqlite")
    cheap = ["--option", "num_samples=2", "--option", "opt_iter=1", "--profile", "tiny"]
    first = _run("search", "standard", "--algo", "ghs", "-n", "2", "--store", store, *cheap)
    assert first.exit_code == 0, first.output
    more = _run("search", "standard", "--algo", "ghs", "-n", "3", "--store", store, *cheap)
    assert more.exit_code == 0 and "resuming" in more.output, more.output
    with Store.open(store) as s:
        assert s.meta.search_config["num_iterations"] == 2
        eps = [t.epsilon for t in s.iter_training()]
    assert eps[0] == 1.0 and eps[2] == pytest.approx(0.1 + 0.9 * math.exp(-1 / 0.3))


def test_running_again_resumes_and_extends(tmp_path: Path, stub_evaluator: None) -> None:
    store = str(tmp_path / "run.sqlite")
    _run("search", "standard", "--algo", "mcts", "-n", "2", "--store", store)
    result = _run("search", "standard", "--algo", "mcts", "-n", "4", "--store", store)
    assert result.exit_code == 0
    assert "resuming" in result.output
    assert "4 iterations" in result.output


def test_resuming_with_another_terrain_is_a_clear_error(tmp_path: Path, stub_evaluator) -> None:
    store = str(tmp_path / "run.sqlite")
    _run("search", "standard", "--algo", "random", "-n", "1", "--store", store)
    result = CliRunner().invoke(
        main,
        [
            "search",
            "standard",
            "--algo",
            "random",
            "-n",
            "1",
            "--store",
            store,
            "--terrain",
            "ridged",
        ],
    )
    assert result.exit_code == 1
    assert "belongs to a different search" in result.output and "terrain" in result.output


def test_ctrl_c_says_how_to_resume(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr("rgdsl.search.run_search", interrupted)
    store = str(tmp_path / "run.sqlite")
    result = CliRunner().invoke(
        main, ["search", "standard", "--algo", "random", "-n", "1", "--store", store]
    )
    assert result.exit_code == 130
    assert "Resume with the same command" in result.output and store in result.output


def test_unknown_backend_option_is_a_clear_error(tmp_path: Path) -> None:
    result = CliRunner().invoke(
        main,
        [
            "search",
            "standard",
            "--algo",
            "mcts",
            "-n",
            "1",
            "--option",
            "bogus=1",
            "--store",
            str(tmp_path / "r"),
        ],
    )
    assert result.exit_code == 1 and "max_tries" in result.output


def test_ray_executor_without_ray_is_a_clear_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "ray", None)  # `import ray` raises ImportError
    result = _run(
        "search", "standard", "--algo", "random", "-n", "1",
        "--executor", "ray", "--store", str(tmp_path / "r"),
    )  # fmt: skip
    assert result.exit_code == 1 and "needs Ray" in result.output


@pytest.fixture
def finished_store(tmp_path: Path, stub_evaluator: None) -> Path:
    store = tmp_path / "run.sqlite"
    result = _run("search", "standard", "--algo", "random", "-n", "6", "--store", str(store))
    assert result.exit_code == 0
    return store


def test_results_summary(finished_store: Path) -> None:
    result = _run("results", str(finished_store))
    assert "6 iterations" in result.output and "best" in result.output


def test_csv_export_has_the_original_columns_first(finished_store: Path) -> None:
    result = _run("results", str(finished_store), "--csv")
    rows = list(csv.reader(io.StringIO(result.output)))
    assert rows[0][:4] == ["iteration", "rule_seq", "opt_seed", "result"]
    assert rows[0][4:9] == ["design_hash", "valid", "reason", "wall_time", "worker"]
    assert rows[0][9:] == ["fidelity", "screen_reward", "stopped_at"]
    assert rows[1][1].startswith("[0, ")


def test_csv_round_trip_through_import(finished_store: Path, tmp_path: Path) -> None:
    out = tmp_path / "log.csv"
    _run("results", str(finished_store), "--csv", "-o", str(out))
    imported = tmp_path / "imported.sqlite"
    result = _run("results", "import", str(out), "--grammar", "standard", "-o", str(imported))
    assert result.exit_code == 0 and "imported" in result.output
    with Store.open(finished_store) as a, Store.open(imported) as b:
        ra = [
            (r.iteration, r.rule_indices, r.eval_seed, r.reward, r.design_hash, r.rule_names)
            for r in a.iter_evaluations()
        ]
        rb = [
            (r.iteration, r.rule_indices, r.eval_seed, r.reward, r.design_hash, r.rule_names)
            for r in b.iter_evaluations()
        ]
    assert ra == rb


def test_import_reports_rows_that_do_not_replay(tmp_path: Path) -> None:
    log = tmp_path / "mcts_2020.csv"
    log.write_text(
        "iteration,rule_seq,opt_seed,result\n"
        '0,"[0, 1, 2]",12,1.5\n'
        '1,"[5]",13,2.0\n'  # rule 5 cannot apply to the initial graph
        "2,not-a-list,14,1.0\n"
    )
    out = tmp_path / "imported.sqlite"
    result = CliRunner().invoke(
        main, ["results", "import", str(log), "--grammar", "standard", "-o", str(out)]
    )
    assert result.exit_code == 0
    assert f"{log}:3:" in result.output and f"{log}:4:" in result.output
    with Store.open(out) as s:
        (row,) = s.iter_evaluations()
    assert (row.rule_indices, row.eval_seed, row.reward) == ((0, 1, 2), 12, 1.5)


def test_best_writes_loadable_design_files(finished_store: Path, tmp_path: Path) -> None:
    from rgdsl.derive.designfile import load_design
    from rgdsl.lang import load_grammar

    out = tmp_path / "best"
    result = _run("best", str(finished_store), "-k", "2", "-o", str(out))
    assert result.exit_code == 0
    files = sorted(out.glob("*.json"))
    assert len(files) == 2
    design = load_design(files[0], load_grammar("standard"), require_complete=True)
    assert design is not None


def test_plot_writes_a_png(finished_store: Path, tmp_path: Path) -> None:
    out = tmp_path / "curve.png"
    result = _run("plot", str(finished_store), "-o", str(out))
    assert result.exit_code == 0 and out.read_bytes()[:4] == b"\x89PNG"


def test_a_corrupt_store_is_a_one_line_error(tmp_path: Path) -> None:
    bad = tmp_path / "bad.sqlite"
    bad.write_bytes(b"garbage" * 200)
    result = CliRunner().invoke(main, ["results", str(bad)])
    assert result.exit_code == 1 and "corrupt or not SQLite" in result.output


def test_end_to_end_search_with_the_real_evaluator(tmp_path: Path) -> None:
    """MuJoCo + MPPI on the cheapest profile: a real reward comes back and is stored."""
    store = tmp_path / "run.sqlite"
    result = _run(
        "search",
        "standard",
        "--algo",
        "random",
        "-n",
        "2",
        "--profile",
        "tiny",
        "--seed",
        "1",
        "--store",
        str(store),
    )
    assert result.exit_code == 0, result.output
    with Store.open(store) as s:
        rows = list(s.iter_evaluations())
        assert s.meta.evaluator_config["profile"] == "tiny"
    assert sum(r.valid for r in rows) == 2
    assert all(r.wall_time > 0 and r.worker.startswith("pid") for r in rows)
    for r in rows:  # a simulated reward and no reason, or no reward and the reason
        assert_simulated_or_refused(r)


def test_a_ghs_search_on_the_quick_profile_scores_real_designs(tmp_path: Path) -> None:
    """Two GHS iterations with the quick MPPI profile: rewards are real simulations."""
    store = tmp_path / "run.sqlite"
    result = _run(
        "search", "standard", "--algo", "ghs", "-n", "2", "--profile", "quick",
        "--option", "num_samples=2", "--seed", "3", "--store", str(store),
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    with Store.open(store) as s:
        rows = list(s.iter_evaluations())
        assert s.meta.evaluator_config["mppi"]["first_samples"] == 128  # the quick profile
        assert len(list(s.iter_training())) == 2
    assert len(rows) == 2 and any(r.valid for r in rows)
    for r in rows:
        assert_simulated_or_refused(r)
        assert r.wall_time > 0.1  # MPPI on MuJoCo, not a stand-in


@pytest.mark.slow
@pytest.mark.parametrize("algo", ["mcts", "ghs"])
def test_end_to_end_search_of_every_backend_with_two_workers(tmp_path: Path, algo: str) -> None:
    store = tmp_path / "run.sqlite"
    result = _run(
        "search",
        "standard",
        "--algo",
        algo,
        "-n",
        "4",
        "-j",
        "2",
        "--profile",
        "tiny",
        "--store",
        str(store),
    )
    assert result.exit_code == 0, result.output
    with Store.open(store) as s:
        rows = list(s.iter_evaluations())
        assert s.meta.batch == 2
    assert any(r.valid for r in rows)
    # -j 2 ran the designs in a pool of (at most) two worker processes, not in this one;
    # that the pool runs two at once is shown without timing in test_driver.py (Rendezvous)
    workers = {r.worker for r in rows}
    assert 1 <= len(workers) <= 2 and f"pid{os.getpid()}" not in workers, workers
    assert all(w.startswith("pid") for w in workers), workers
    for r in rows:
        assert_simulated_or_refused(r)


def test_import_an_original_log_against_the_original_grammar(
    tmp_path: Path, original_grammars: Path
) -> None:
    """The FrozenLake README sequence (original-semantics §1.11) replays in grammar_apr30."""
    log = tmp_path / "mcts_flat.csv"
    seq = "[0, 1, 1, 1, 6, 7, 10, 11, 13, 2, 4, 3, 4, 16, 8, 14, 4, 8, 3, 15, 15, 5, 3, 9, 8]"
    log.write_text(f'iteration,rule_seq,opt_seed,result\n0,"{seq}",7,5.25\n1,"[0, 1]",8,None\n')
    out = tmp_path / "imported.sqlite"
    grammar = str(original_grammars / "grammar_apr30.dot")
    result = _run("results", "import", str(log), "--grammar", grammar, "-o", str(out))
    assert result.exit_code == 0 and "imported 2 evaluations" in result.output
    with Store.open(out) as s:
        first, second = s.iter_evaluations()
    assert first.reward == 5.25 and len(first.rule_indices) == 25
    assert second.reward is None and not second.valid


def test_the_search_evaluator_keeps_mujoco_warnings_out_of_the_terminal() -> None:
    import mujoco

    from rgdsl.app.evaluator import SimEvaluator
    from rgdsl.lang import load_grammar
    from rgdsl.search import GrammarSpace
    from rgdsl.search.random_search import random_walk

    space = GrammarSpace(load_grammar("standard"))
    mujoco.set_mju_user_warning(None)
    try:
        import numpy as np

        SimEvaluator("flat", "tiny")(random_walk(space, np.random.default_rng(0)), 0)
        assert mujoco.get_mju_user_warning() is not None
    finally:
        mujoco.set_mju_user_warning(None)


#: Two designs: a 2-link robot with a free hinge, or one whose hinge has a marker range that
#: the test turns into the empty range MuJoCo refuses (the language itself rejects [0, 0]).
TWO_DESIGNS = """rg 1
grammar two_designs
start robot
max_steps 3

node robot
edge j
terminal node link
terminal edge joint

link part { length: 0.1 m, radius: 0.03 m }
joint marked { type: hinge, axis: [0, 0, 1], limits: [-1 deg, 1 deg] }
joint free { type: hinge, axis: [0, 0, 1] }

rule make_robot {
  lhs { robot: robot }
  rhs {
    a: part
    b: part
    a -> b: j
  }
}
rule make_refused: j => marked
rule make_free: j => free
"""


def _swap(value: object, old: object, new: object) -> object:
    """``value`` with every part equal to ``old`` replaced by ``new`` (frozen dataclasses)."""
    import dataclasses

    if type(value) is type(old) and value == old:
        return new
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        changes = {
            f.name: _swap(getattr(value, f.name), old, new)
            for f in dataclasses.fields(value)
            if f.init
        }
        return dataclasses.replace(value, **changes)
    if isinstance(value, tuple):
        return tuple(_swap(v, old, new) for v in value)
    return value


@pytest.fixture
def grammar_with_a_refused_design(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A real .rg file; its compiled 'marked' joint gets the range [0, 0] MuJoCo refuses."""
    import dataclasses

    from rgdsl.derive.attrs import JointAttrs
    from rgdsl.lang import load_grammar

    path = tmp_path / "two_designs.rg"
    path.write_text(TWO_DESIGNS)
    grammar = load_grammar(str(path))
    marked = next(t.attrs for t in grammar.types if t.name == "marked")
    assert isinstance(marked, JointAttrs)
    refused = _swap(grammar, marked, dataclasses.replace(marked, limits=(0.0, 0.0)))
    monkeypatch.setattr("rgdsl.app.search_job.load_grammar_arg", lambda spec: refused)
    return path


def _search_two(grammar: Path, store: Path, n: int) -> object:
    return _run(
        "search", str(grammar), "--algo", "random", "-n", str(n), "--profile", "tiny",
        "--seed", "2", "--store", str(store),
    )  # fmt: skip


def test_a_design_the_simulator_refuses_is_stored_invalid_and_the_search_goes_on(
    tmp_path: Path, grammar_with_a_refused_design: Path
) -> None:
    store = tmp_path / "run.sqlite"
    result = _search_two(grammar_with_a_refused_design, store, 2)
    assert result.exit_code == 0, result.output
    with Store.open(store) as s:
        rows = list(s.iter_evaluations())
    refused = [r for r in rows if r.rule_names[-1] == "make_refused"]
    assert refused and all(not r.valid for r in refused)
    assert all("MuJoCo refuses to build this design's model" in r.reason for r in refused)
    assert sum(r.valid for r in rows) == 2


def test_resuming_past_a_refused_design_continues_the_search(
    tmp_path: Path, grammar_with_a_refused_design: Path
) -> None:
    store = tmp_path / "run.sqlite"
    assert _search_two(grammar_with_a_refused_design, store, 1).exit_code == 0
    result = _search_two(grammar_with_a_refused_design, store, 3)
    assert result.exit_code == 0, result.output
    with Store.open(store) as s:
        assert sum(r.valid for r in s.iter_evaluations()) == 3
