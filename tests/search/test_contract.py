"""Every registered backend honours the protocol on the toy space (lark's _TO_TEST style)."""

from __future__ import annotations

import subprocess
import sys

import pytest

from rgdsl.diag import PluginError
from rgdsl.search import SearchBackend, available_backends, get_backend
from rgdsl.search.toy import ToySpace, toy_reward

SMALL = {"ghs": {"max_nodes": 16, "opt_iter": 1, "num_samples": 2}}


def _make(name: str, seed: int) -> SearchBackend:
    cls = get_backend(name)
    return cls(ToySpace(), cls.config_from_dict(SMALL.get(name, {})), seed=seed)


def test_builtin_backends_are_registered() -> None:
    assert {"ghs", "mcts", "random"} <= set(available_backends())


def test_unknown_backend_lists_the_installed_ones() -> None:
    with pytest.raises(PluginError, match=r"Available: .*mcts"):
        get_backend("annealing")


@pytest.mark.parametrize("name", ["ghs", "mcts", "random"])
def test_backend_is_reproducible_and_proposes_complete_designs(name: str) -> None:
    def run(seed: int) -> list[tuple[int, ...]]:
        backend, out = _make(name, seed), []
        for _ in range(8):
            p = backend.propose()
            assert ToySpace().is_complete(p.state)
            assert p.iteration == backend.iterations_done
            out.append(p.state.rules)
            backend.observe(p, toy_reward(p.state))
        return out

    assert run(1) == run(1)


@pytest.mark.parametrize("name", ["ghs", "mcts", "random"])
def test_config_has_frozen_paper_defaults(name: str) -> None:
    cfg = get_backend(name).Config()
    with pytest.raises(AttributeError):
        cfg.max_tries = 1  # type: ignore[misc]


def test_search_modules_do_not_import_torch_or_mujoco() -> None:
    code = (
        "import sys, rgdsl.search, rgdsl.search.mcts, rgdsl.search.random_search, "
        "rgdsl.search.ghs, rgdsl.search.ghs.features, rgdsl.store;"
        "bad = {'torch', 'mujoco'} & set(sys.modules); assert not bad, bad"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
