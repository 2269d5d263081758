"""Every registered backend honours the protocol on the toy space (lark's _TO_TEST style)."""

from __future__ import annotations

import dataclasses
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


#: every installed backend, plug-ins included: each must honour the protocol
BACKENDS = available_backends()


def _run(name: str, seed: int) -> list[tuple[int, ...]]:
    backend, out = _make(name, seed), []
    for _ in range(8):
        p = backend.propose()
        assert p is not None and ToySpace().is_complete(p.state)
        assert p.iteration == backend.iterations_done
        out.append(p.state.rules)
        backend.observe(p, toy_reward(p.state))
    return out


@pytest.mark.parametrize("name", BACKENDS)
def test_backend_is_reproducible_and_proposes_complete_designs(name: str) -> None:
    assert _run(name, 1) == _run(name, 1)


@pytest.mark.parametrize("name", BACKENDS)
def test_backend_follows_its_seed(name: str) -> None:
    """Another seed, another search: a backend that ignored its seed would repeat itself."""
    runs = {tuple(_run(name, seed)) for seed in (1, 2, 3)}
    assert len(runs) > 1


@pytest.mark.parametrize("name", BACKENDS)
def test_config_is_frozen(name: str) -> None:
    cfg = get_backend(name).Config()
    field = dataclasses.fields(cfg)[0].name
    with pytest.raises(dataclasses.FrozenInstanceError):
        setattr(cfg, field, getattr(cfg, field))


#: The defaults a researcher expects, each from the source named: the paper's Table 1 for GHS
#: (../shared/seeds/robogrammar-paper.txt) and, where the paper and the original code differ,
#: the code (original-semantics.md §6.1, §6.3, §6.5 and §9: max_tries 1000, not the paper's
#: 100; GHS's invalid result -2.0 and its one-candidate exploration in the code only).
PAPER_DEFAULTS = {
    "random": {"max_tries": 1000},  # §6.1/6.2: up to 1000 attempts per iteration
    "mcts": {"max_tries": 1000, "amaf_threshold": 10.0},  # §6.3: beta = sqrt(10 / (3N + 10))
    "ghs": {
        "num_iterations": 2000,  # Table 1: N
        "eps_start": 1.0,  # Table 1: epsilon_0
        "eps_end": 0.1,  # Table 1: epsilon_1
        "eps_decay": 0.3,  # Table 1: epsilon_decay
        "eps_sample_start": 1.0,  # §6.5: eps-sample identical to eps
        "eps_sample_end": 0.1,
        "eps_sample_decay": 0.3,
        "num_samples": 16,  # Table 1: K candidates
        "opt_iter": 25,  # Table 1: optimisation steps
        "batch_size": 32,  # Table 1: M
        "lr": 1e-4,  # Table 1: Adam learning rate
        "states_pool_capacity": 10_000_000,  # §6.5: 1e7
        "max_nodes": 80,  # §6.5 / §6.6: DiffPool sized for 80 nodes
        "invalid_reward": -2.0,  # §6.5 step 4
        "num_threads": 1,  # §6.5: torch uses one thread
    },
}


@pytest.mark.parametrize("name", sorted(PAPER_DEFAULTS))
def test_builtin_configs_default_to_the_paper_and_the_original_code(name: str) -> None:
    cfg = get_backend(name).Config()
    assert {k: getattr(cfg, k) for k in PAPER_DEFAULTS[name]} == PAPER_DEFAULTS[name]


def test_ghs_departs_from_the_originals_float64_only_by_default() -> None:
    """§6.5: the original computes in float64; rgdsl's default is float32 (issue 14: the same
    learning curves at half the cost), and float64 is one option away."""
    from rgdsl.search.ghs import GHSConfig

    assert GHSConfig().dtype == "float32"


def test_search_modules_do_not_import_torch_or_mujoco() -> None:
    code = (
        "import sys, rgdsl.search, rgdsl.search.mcts, rgdsl.search.random_search, "
        "rgdsl.search.ghs, rgdsl.search.ghs.features, rgdsl.store;"
        "bad = {'torch', 'mujoco'} & set(sys.modules); assert not bad, bad"
    )
    subprocess.run([sys.executable, "-c", code], check=True)
