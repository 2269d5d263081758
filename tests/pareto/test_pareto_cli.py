"""``rgc search --terrain a,b``, ``rgc eval-store``, ``rgc pareto``: multi-terrain runs end to end.

Most tests stub the simulator (a reward from the design's size that differs per terrain, so
fronts have more than one design); the ones marked "real" run MuJoCo with the tiny profile.
"""

from __future__ import annotations

import os
import sqlite3
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest
from click.testing import CliRunner, Result
from rgdsl.cli.main import main

from rgdsl.search import Outcome
from rgdsl.store import Store

TINY = ("--algo", "random", "--profile", "tiny")


def _stub(self, state, seed: int) -> Outcome:
    """More links is better on flat, fewer on ridged; seven-link designs fail on wall."""
    links = state.graph.number_of_nodes()
    if self.terrain == "wall" and links == 7:
        return Outcome(None, "stub: unstable on the wall")
    score = {"flat": links, "ridged": -links, "wall": links % 3}.get(self.terrain, 0)
    return Outcome(4.0 + score / 100 + (seed % 5) * 1e-4, "")


@pytest.fixture
def rgc(monkeypatch: pytest.MonkeyPatch) -> Callable[..., Result]:
    """``rgc(*args)`` with the stub simulator."""
    monkeypatch.setattr("rgdsl.app.evaluator.SimEvaluator.__call__", _stub)
    monkeypatch.setenv("RGDSL_TRACEBACK", "1")

    def run(*args: object) -> Result:
        return CliRunner().invoke(main, [str(a) for a in args], catch_exceptions=False)

    return run


def _parts(path: Path) -> dict[int, dict[str, float | None]]:
    with Store.open(path) as store:
        out: dict[int, dict[str, float | None]] = {}
        for r in store.iter_terrain_results():
            out.setdefault(r.eval_index, {})[r.terrain] = r.reward
        return out


def test_a_two_terrain_search_stores_each_terrain_and_learns_their_mean_real(tmp_path: Path):
    path = tmp_path / "run.sqlite"
    result = CliRunner().invoke(
        main, ["search", "standard", "--terrain", "flat,ridged", "-n", "2", *TINY, "--store", path]
    )
    assert result.exit_code == 0, result.output
    parts = _parts(path)
    with Store.open(path) as store:
        rows = list(store.iter_evaluations())
        assert store.meta.terrain == "flat,ridged" and store.meta.combine == "mean"
    for rec in rows:
        flat, ridged = parts[rec.eval_index]["flat"], parts[rec.eval_index]["ridged"]
        if rec.reward is not None:
            assert rec.reward == pytest.approx((flat + ridged) / 2)
        else:
            assert rec.reason.startswith("invalid on ")


def test_min_is_the_worst_terrain(rgc, tmp_path: Path) -> None:
    path = tmp_path / "run.sqlite"
    result = rgc("search", "standard", "--terrain", "flat,ridged", "--combine", "min", "-n", "4",
                 *TINY, "--store", path)  # fmt: skip
    assert result.exit_code == 0, result.output
    parts = _parts(path)
    with Store.open(path) as store:
        for rec in store.iter_evaluations():
            terrain = parts[rec.eval_index]
            expected = None if None in terrain.values() else min(terrain.values())
            assert rec.reward == expected


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (("--combine", "min"), "needs several terrains to combine"),
        (("--terrain", "flat,ridged", "--combine", "weighted:1"), r"1 weight\(s\) for 2"),
        (("--terrain", "flat,flat"), "'flat' is listed twice"),
        (("--terrain", "flat,nowhere"), "nowhere"),
    ],
)
def test_bad_terrains_or_combinations_stop_before_any_store(
    rgc, tmp_path: Path, args: tuple[str, ...], message: str
) -> None:
    result = CliRunner().invoke(
        main, ["search", "standard", "-n", "1", *TINY, "--store", tmp_path / "s", *args]
    )
    assert result.exit_code == 1
    assert result.output.startswith("error: ")
    assert __import__("re").search(message, result.output), result.output
    assert not (tmp_path / "s").exists()


def test_eval_store_adds_each_design_once_and_a_rerun_adds_nothing(rgc, tmp_path: Path) -> None:
    path = tmp_path / "run.sqlite"
    assert rgc("search", "standard", "-n", "5", *TINY, "--store", path).exit_code == 0
    with Store.open(path) as store:
        designs = {r.design_hash: r.eval_seed for r in reversed(list(store.iter_evaluations()))}
    result = rgc("eval-store", path, "--terrain", "ridged,wall")
    assert result.exit_code == 0, result.output
    assert f"{len(designs)} designs on ridged, wall: {2 * len(designs)} evaluated now" in (
        result.output
    )
    with Store.open(path) as store:
        added = [r for r in store.iter_terrain_results() if r.terrain != "flat"]
        assert [label for label, _, _ in store.evaluators()] == ["flat", "ridged", "wall"]
    assert len(added) == 2 * len(designs)
    assert all(r.eval_index is None and r.eval_seed == designs[r.design_hash] for r in added)
    again = rgc("eval-store", path, "--terrain", "ridged")
    assert f"0 evaluated now (0 invalid) in 0.0 s, {len(designs)} already in the store" in (
        again.output
    )


def test_eval_store_simulates_with_the_stores_contact_model_unless_told(rgc, tmp_path) -> None:
    from rgdsl.mjcf import CONTACT_MODELS, ContactConfig

    path = tmp_path / "run.sqlite"
    args = ("search", "standard", "-n", "3", *TINY, "--contact", "elliptic", "--store", path)
    assert rgc(*args).exit_code == 0
    assert rgc("eval-store", path, "--terrain", "ridged").exit_code == 0
    assert rgc("eval-store", path, "--terrain", "wall", "--contact", "hard").exit_code == 0
    with Store.open(path) as store:
        contact = {label: ident["contact"] for label, _, ident in store.evaluators()}
    assert ContactConfig.of(contact["ridged"]) == CONTACT_MODELS["elliptic"]
    assert ContactConfig.of(contact["wall"]) == CONTACT_MODELS["hard"]


def test_an_interrupted_eval_store_continues_where_it_stopped(rgc, tmp_path: Path) -> None:
    from rgdsl.app.multi_terrain import extend_store

    path = tmp_path / "run.sqlite"
    assert rgc("search", "standard", "-n", "5", *TINY, "--store", path).exit_code == 0

    def stop_after_two(p) -> None:
        if p.done == 2:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        extend_store(path, ["ridged"], progress=stop_after_two)
    rest = extend_store(path, ["ridged"])
    assert rest.skipped == 2 and rest.evaluated == rest.designs - 2


def test_eval_store_migrates_a_schema_1_store(rgc, tmp_path: Path) -> None:
    path = tmp_path / "run.sqlite"
    assert rgc("search", "standard", "-n", "3", *TINY, "--store", path).exit_code == 0
    conn = sqlite3.connect(path)  # make it the store an rgdsl before schema 2 wrote
    conn.executescript(
        "DROP TABLE terrain_results; DROP TABLE evaluators; "
        "UPDATE meta SET value = '1' WHERE key = 'schema_version';"
    )
    conn.close()
    assert rgc("eval-store", path, "--terrain", "ridged").exit_code == 0
    with Store.open(path) as store:
        assert {r.terrain for r in store.iter_terrain_results()} == {"flat", "ridged"}


def test_eval_store_on_a_missing_store_is_a_clear_error(rgc, tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["eval-store", str(tmp_path / "no.sqlite"), "--terrain", "x"])
    assert result.exit_code == 1 and "no such results store" in result.output


def test_pareto_reads_a_single_terrain_store_extended_with_eval_store(rgc, tmp_path: Path):
    path = tmp_path / "run.sqlite"
    assert rgc("search", "standard", "-n", "6", *TINY, "--store", path).exit_code == 0
    assert rgc("eval-store", path, "--terrain", "ridged").exit_code == 0
    result = rgc("pareto", path)
    assert result.exit_code == 0, result.output
    assert "Pareto front on flat + ridged:" in result.output
    assert "make_robot" in result.output  # rule names


def test_pareto_on_one_terrain_says_how_to_add_one(rgc, tmp_path: Path) -> None:
    path = tmp_path / "run.sqlite"
    assert rgc("search", "standard", "-n", "2", *TINY, "--store", path).exit_code == 0
    result = CliRunner().invoke(main, ["pareto", str(path)])
    assert result.exit_code == 1 and "rgc eval-store" in result.output


def test_a_pareto_search_needs_two_terrains_and_a_length(rgc, tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["pareto", "standard", "--terrains", "flat", "-n", "3"])
    assert result.exit_code == 1 and "two or more terrains and -n N" in result.output


def test_a_pareto_search_prints_every_pair_and_all_together(rgc, tmp_path: Path) -> None:
    path = tmp_path / "p.sqlite"
    result = rgc("pareto", "standard", "--terrains", "flat,ridged,wall", "-n", "8",
                 "--profile", "tiny", "--store", path)  # fmt: skip
    assert result.exit_code == 0, result.output
    for group in ("flat + ridged", "flat + wall", "ridged + wall", "flat + ridged + wall"):
        assert f"Pareto front on {group}:" in result.output
    resumed = rgc("pareto", "standard", "--terrains", "flat,ridged,wall", "-n", "8",
                  "--profile", "tiny", "--store", path)  # fmt: skip
    assert "(0 simulated now)" in resumed.output


def _gl() -> str:
    from rgdsl.mjcf.render import GL_BACKENDS, _probe

    for backend in GL_BACKENDS:
        if _probe(backend):
            return backend
    pytest.skip("no offscreen OpenGL backend (install libegl1 libgl1-mesa-dri or libosmesa6)")


def test_the_pareto_plot_renders_the_front_designs_real(tmp_path: Path) -> None:
    """A fresh process (MuJoCo reads MUJOCO_GL once): search, front table, plot with renders."""
    import imageio.v3 as iio

    env = {**os.environ, "MUJOCO_GL": _gl()}
    args = ["pareto", "standard", "--terrains", "flat,ridged", "-n", "3", "--profile", "tiny",
            "--store", "p.sqlite", "-o", "pareto.png", "--thumbnails", "2"]  # fmt: skip
    done = subprocess.run(
        [sys.executable, "-m", "rgdsl.cli.main", *args],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert done.returncode == 0, done.stderr
    assert "Pareto front on flat + ridged:" in done.stdout
    image = iio.imread(tmp_path / "pareto.png")
    assert image.shape[0] > 300 and image.std() > 10


def _two_terrain_search(rgc, path: Path) -> None:
    result = rgc("search", "standard", "--terrain", "flat,ridged", "-n", "8", *TINY,
                 "--store", path)  # fmt: skip
    assert result.exit_code == 0, result.output


def _expected_best(path: Path, combine) -> tuple[str, float]:
    """The best design under ``combine(flat, ridged)``, from the stored rows by hand."""
    parts = _parts(path)
    with Store.open(path) as store:
        rows = list(store.iter_evaluations())
    scored = [
        (combine(parts[r.eval_index]["flat"], parts[r.eval_index]["ridged"]), -r.eval_index, r)
        for r in rows
        if None not in parts[r.eval_index].values()
    ]
    value, _, rec = max(scored)
    return rec.design_hash[:12], value


def test_best_ranks_a_finished_search_by_another_combination(rgc, tmp_path: Path) -> None:
    path = tmp_path / "run.sqlite"
    _two_terrain_search(rgc, path)
    design, value = _expected_best(path, lambda f, r: 0.25 * f + 0.75 * r)
    result = rgc("best", path, "--combine", "weighted:0.25,0.75", "-k", "3", "-o", tmp_path / "d")
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[0] == "ranked by weighted:0.25,0.75 of flat, ridged"
    first = lines[2].split()
    assert first[0] == "1" and float(first[1]) == pytest.approx(value, abs=1e-4)
    assert design in lines[2]
    assert sorted(p.name for p in (tmp_path / "d").iterdir())[0].startswith(f"best-01-{design}")


def test_results_shows_the_best_under_another_combination(rgc, tmp_path: Path) -> None:
    path = tmp_path / "run.sqlite"
    _two_terrain_search(rgc, path)
    _, value = _expected_best(path, min)
    result = rgc("results", path, "--combine", "min")
    assert result.exit_code == 0, result.output
    assert "scored by   mean of flat, ridged" in result.output
    assert "terrain     ridged: " in result.output
    assert f"best        {value:.4f} at iteration" in result.output.split("combined")[1]


def test_a_bad_combination_is_refused_before_anything_is_listed(rgc, tmp_path: Path) -> None:
    path = tmp_path / "run.sqlite"
    _two_terrain_search(rgc, path)
    for command in ("best", "results"):
        result = CliRunner().invoke(main, [command, str(path), "--combine", "weighted:1,2,3"])
        assert result.exit_code == 1
        assert result.output.startswith("error: --combine 'weighted:1,2,3': 3 weight(s) for 2")


def test_the_multi_terrain_evaluator_travels_to_worker_processes() -> None:
    import pickle

    from rgdsl.app.multi_terrain import search_evaluator

    evaluator = search_evaluator("flat,ridged", "min", "tiny", {}, nthread=1, actuator="bullet")
    assert pickle.loads(pickle.dumps(evaluator)) == evaluator


@pytest.mark.slow
def test_a_pareto_search_with_two_workers_real(tmp_path: Path) -> None:
    path = tmp_path / "p.sqlite"
    args = ["pareto", "standard", "--terrains", "flat,ridged", "-n", "4", "-j", "2",
            "--profile", "tiny", "--store", str(path)]  # fmt: skip
    result = CliRunner().invoke(main, args)
    assert result.exit_code == 0, result.output
    with Store.open(path) as store:
        rows = list(store.iter_evaluations())
        parts = list(store.iter_terrain_results())
    assert len(parts) == 2 * len(rows)
    assert len({r.worker for r in rows if r.worker.startswith("pid")}) == 2
