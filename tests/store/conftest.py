"""A real small results store, made by ``rgc search`` once per session, for damaging in tests."""

from __future__ import annotations

import shutil
from collections.abc import Callable
from pathlib import Path

import pytest
from click.testing import CliRunner, Result
from rgdsl.cli.main import main

from rgdsl.search import Outcome

#: the search that made the store; running it again resumes it
SEARCH = ("search", "standard", "--algo", "random", "-n", "4", "--profile", "tiny")


def _stub_reward(self, state, seed: int) -> Outcome:
    """A stand-in for MuJoCo: more links is better (deterministic, instant)."""
    return Outcome(state.graph.number_of_nodes() / 10.0 + (seed % 7) * 1e-3, "")


@pytest.fixture(scope="session")
def _pristine(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("pristine") / "run.sqlite"
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr("rgdsl.app.evaluator.SimEvaluator.__call__", _stub_reward)
        result = CliRunner().invoke(main, [*SEARCH, "--store", str(path)])
    assert result.exit_code == 0, result.output
    return path


@pytest.fixture
def real_store(_pristine: Path, tmp_path: Path) -> Path:
    """A fresh copy of a finished 4-iteration random search of the standard grammar."""
    return Path(shutil.copy(_pristine, tmp_path / "run.sqlite"))


@pytest.fixture
def search_args() -> tuple[str, ...]:
    """The ``rgc search`` arguments that made :func:`real_store` (without ``--store``)."""
    return SEARCH


@pytest.fixture
def rgc(monkeypatch: pytest.MonkeyPatch) -> Callable[..., Result]:
    """``rgc(*args)``: run the CLI with the stub evaluator; an exception no rgdsl code raised
    on purpose propagates (RGDSL_TRACEBACK) instead of becoming an "internal error"."""
    monkeypatch.setattr("rgdsl.app.evaluator.SimEvaluator.__call__", _stub_reward)
    monkeypatch.setenv("RGDSL_TRACEBACK", "1")

    def run(*args: str) -> Result:
        return CliRunner().invoke(main, [str(a) for a in args], catch_exceptions=False)

    return run
