"""Graph Heuristic Search: ε schedules, V̂ propagation, batched greedy steps, the GNN (§6.5-6.7)."""

from __future__ import annotations

import math

import pytest
import torch

from rgdsl.search import Outcome
from rgdsl.search.ghs import GHSConfig, GHSSearch
from rgdsl.search.ghs.ghs import epsilon_schedule
from rgdsl.search.ghs.gnn import ValueNet, pad_batch
from rgdsl.search.toy import ToySpace, toy_reward

FAST = {"max_nodes": 16, "opt_iter": 2, "num_samples": 4, "num_iterations": 50}


def _ghs(space: ToySpace, seed: int = 0, **changes: object) -> GHSSearch:
    return GHSSearch(space, GHSConfig(**{**FAST, **changes}), seed=seed)


def test_paper_defaults() -> None:
    cfg = GHSConfig()
    assert (cfg.eps_start, cfg.eps_end, cfg.eps_decay) == (1.0, 0.1, 0.3)
    assert (cfg.num_samples, cfg.opt_iter, cfg.batch_size, cfg.lr) == (16, 25, 32, 1e-4)
    assert (cfg.num_iterations, cfg.max_nodes, cfg.invalid_reward) == (2000, 80, -2.0)


@pytest.mark.parametrize(
    ("i", "expected"),
    [(0, 1.0), (600, 0.1 + 0.9 / math.e), (2000, 0.1 + 0.9 * math.exp(-1 / 0.3))],
)
def test_epsilon_decays_exponentially_from_eps0_to_eps1(i: int, expected: float) -> None:
    assert epsilon_schedule(i, 2000, 1.0, 0.1, 0.3) == pytest.approx(expected)


def test_backend_reports_the_current_epsilons(space: ToySpace) -> None:
    search = _ghs(space, num_iterations=10, eps_sample_end=0.5)
    search.iterations_done = 3
    eps, eps_sample = search.epsilons()
    assert eps == pytest.approx(0.1 + 0.9 * math.exp(-0.3 / 0.3))
    assert eps_sample == pytest.approx(0.5 + 0.5 * math.exp(-0.3 / 0.3))


def test_vhat_is_the_max_reward_over_every_ancestor_of_the_chosen_design(space: ToySpace) -> None:
    search = _ghs(space)
    p1 = search.propose()
    search.observe(p1, Outcome(0.5))
    keys1 = [k for k, _ in p1.info["_trajectory"]]
    assert keys1[0] == "S" and keys1[-1] == p1.state.key
    assert all(search.vhat[k] == 0.5 for k in keys1)
    p2 = search.propose()
    search.observe(p2, Outcome(0.2))
    keys2 = [k for k, _ in p2.info["_trajectory"]]
    assert search.vhat["S"] == 0.5  # max, not last
    for k in set(keys2) - set(keys1):
        assert search.vhat[k] == 0.2
    p3 = search.propose()
    search.observe(p3, Outcome(0.9))
    assert search.vhat["S"] == 0.9


def test_invalid_designs_score_minus_two(space: ToySpace) -> None:
    search = _ghs(space)
    p = search.propose()
    search.observe(p, Outcome(None, "self-collision"))
    assert search.vhat[p.state.key] == -2.0


def test_seen_states_join_the_pool_once(space: ToySpace) -> None:
    search = _ghs(space)
    for _ in range(5):
        p = search.propose()
        search.observe(p, toy_reward(p.state))
    keys = [k for k, _ in search.pool]
    assert len(keys) == len(set(keys)) == len(search.vhat)


def test_second_epsilon_draws_one_candidate_else_k(space: ToySpace) -> None:
    one = _ghs(space, eps_sample_start=1.0, eps_sample_end=1.0)
    k = _ghs(space, eps_sample_start=0.0, eps_sample_end=0.0)
    assert one.propose().info["candidates"] == 1
    assert k.propose().info["candidates"] == FAST["num_samples"]


def test_greedy_step_scores_all_next_states_in_one_batched_pass(space: ToySpace) -> None:
    search = _ghs(space, eps_start=0.0, eps_end=0.0, eps_sample_start=1.0, eps_sample_end=1.0)
    batches: list[int] = []
    value = search.model.value

    def counting(x, adj, mask=None):
        batches.append(x.shape[0])
        return value(x, adj, mask)

    search.model.value = counting
    p = search.propose()
    greedy_steps = p.state.depth
    assert batches[0] == len(space.rule_names)  # every applicable rule's next state at once
    assert len(batches) <= greedy_steps + 1


def test_greedy_candidate_follows_the_value_function(space: ToySpace) -> None:
    search = _ghs(space, eps_start=0.0, eps_end=0.0)
    root = space.initial()
    nexts = [space.step(root, a) for a in space.actions(root)]
    values = search.predict(nexts)
    p = search.propose()
    assert p.state.rules[0] == max(range(len(values)), key=values.__getitem__)


def test_training_fits_the_lookup_table(space: ToySpace) -> None:
    search = _ghs(space, opt_iter=1, lr=3e-3)
    for _ in range(6):
        p = search.propose()
        search.observe(p, toy_reward(p.state))
    first = search.train()
    for _ in range(60):
        last = search.train()
    assert last < first


def test_a_float64_checkpoint_is_refused_by_a_float32_search_naming_the_setting(
    space: ToySpace,
) -> None:
    from rgdsl.search.checkpoint import CheckpointError

    old = _ghs(space, dtype="float64")
    p = old.propose()
    old.observe(p, toy_reward(p.state))
    with pytest.raises(CheckpointError, match=r"trained in float64.*--option dtype=float64"):
        _ghs(space, dtype="float32").restore(old.checkpoint())


def _with_adam_setting(blob: bytes, name: str, value: object) -> bytes:
    import json

    data = json.loads(blob)
    data["state"]["optimizer"]["param_groups"][0][name] = value
    return json.dumps(data).encode()


def test_a_float32_checkpoint_from_before_the_fused_kernel_resumes_on_it(
    space: ToySpace,
) -> None:
    """float32 now runs Adam's fused kernel; a checkpoint written by the loop (fused None)
    still loads, and the resumed search keeps the fused kernel."""
    old = _ghs(space, dtype="float32")
    p = old.propose()
    old.observe(p, toy_reward(p.state))
    resumed = _ghs(space, dtype="float32")
    resumed.restore(_with_adam_setting(old.checkpoint(), "fused", None))
    assert resumed.optimizer.param_groups[0]["fused"] is True
    assert resumed.iterations_done == 1


def test_a_checkpoint_cannot_switch_on_an_adam_hyperparameter(space: ToySpace) -> None:
    from rgdsl.search.checkpoint import CheckpointError

    old = _ghs(space)
    p = old.propose()
    old.observe(p, toy_reward(p.state))
    with pytest.raises(CheckpointError, match=r"\['capturable'\]: True"):
        _ghs(space).restore(_with_adam_setting(old.checkpoint(), "capturable", True))


@pytest.mark.parametrize("dtype", ["float64", "float32"])
def test_checkpoint_restores_an_identical_search_in_either_dtype(
    space: ToySpace, dtype: str
) -> None:
    """Exactly: the same proposals, predictions and losses as the uninterrupted search."""
    a = _ghs(space, seed=3, dtype=dtype)
    for _ in range(4):
        p = a.propose()
        a.observe(p, toy_reward(p.state))
    b = _ghs(space, seed=11, dtype=dtype)
    b.restore(a.checkpoint())
    for _ in range(3):
        pa, pb = a.propose(), b.propose()
        assert pa.state.rules == pb.state.rules
        assert pa.info["predicted"] == pb.info["predicted"]
        assert a.observe(pa, toy_reward(pa.state)) == b.observe(pb, toy_reward(pb.state))


def test_value_net_is_invariant_to_node_order() -> None:
    torch.manual_seed(0)
    net = ValueNet(4, max_nodes=16).double()
    x = torch.rand(5, 4, dtype=torch.float64)
    adj = torch.zeros(5, 5, dtype=torch.float64)
    for u, v in [(0, 1), (1, 2), (1, 3), (3, 4)]:
        adj[u, v] = adj[v, u] = 1.0
    perm = torch.tensor([3, 0, 4, 1, 2])
    xb, ab, mask = pad_batch([(x, adj), (x[perm], adj[perm][:, perm])], torch.float64)
    values, _, _ = net(xb, ab, mask)
    assert values.shape == (2,)
    assert values[0].item() == pytest.approx(values[1].item(), abs=1e-10)


def test_padding_does_not_change_a_graphs_value() -> None:
    torch.manual_seed(0)
    net = ValueNet(4, max_nodes=16).double()
    small = (torch.rand(2, 4, dtype=torch.float64), torch.tensor([[0.0, 1.0], [1.0, 0.0]]).double())
    big = (torch.rand(6, 4, dtype=torch.float64), torch.ones(6, 6, dtype=torch.float64))
    alone = net(*pad_batch([small], torch.float64))[0]
    padded = net(*pad_batch([small, big], torch.float64))[0]
    assert alone[0].item() == pytest.approx(padded[0].item(), abs=1e-10)


def _both_paths(dtype: torch.dtype) -> list[tuple[torch.Tensor, list[torch.Tensor]]]:
    """Values and parameter gradients of ``forward`` and of ``value`` on one batch of trees."""
    torch.manual_seed(0)
    net = ValueNet(6, max_nodes=16).to(dtype)
    graphs = []
    for n in (2, 5, 9):
        x = torch.rand(n, 6, dtype=dtype)
        adj = torch.zeros(n, n, dtype=dtype)
        for v in range(1, n):
            adj[v, v // 2] = adj[v // 2, v] = 1.0
        graphs.append((x, adj))
    batch = pad_batch(graphs, dtype)
    results = []
    for run in (lambda: net(*batch)[0], lambda: net.value(*batch)):
        net.zero_grad()
        values = run()
        (values * torch.arange(1, 4, dtype=dtype)).sum().backward()
        results.append((values.detach(), [p.grad.clone() for p in net.parameters()]))
    return results


def test_the_searchs_value_path_is_the_original_network_bit_for_bit_in_float64() -> None:
    """``ValueNet.value`` drops the unused DiffPool losses and shares per-level terms: in the
    original's numerics its values and every parameter's gradient are exactly ``forward``'s."""
    (v1, g1), (v2, g2) = _both_paths(torch.float64)
    assert torch.equal(v1, v2)
    assert all(torch.equal(a, b) for a, b in zip(g1, g2, strict=True))


def test_the_float32_value_path_is_the_same_function_to_float32_rounding() -> None:
    """In float32 each level's adjacency is normalised once ((adj/deg) @ x, not
    (adj @ x)/deg): the same values and gradients, rounding apart."""
    (v1, g1), (v2, g2) = _both_paths(torch.float32)
    assert torch.allclose(v1, v2, rtol=1e-5, atol=1e-6)
    for a, b in zip(g1, g2, strict=True):
        assert torch.allclose(a, b, rtol=1e-4, atol=1e-6 * float(a.abs().max()) + 1e-9)


def test_learning_never_re_derives_a_proposed_designs_states(
    space: ToySpace, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Random steps compute no GNN inputs; the proposal keeps its derivation's, so the
    learning phase need not replay rules to rebuild them."""
    from rgdsl.search.ghs import ghs as ghs_module

    search = _ghs(space, eps_start=1.0, eps_end=1.0)

    def no_replay(*_: object) -> None:
        raise AssertionError("the learning phase re-derived a state")

    for _ in range(4):
        p = search.propose()
        with monkeypatch.context() as patch:
            patch.setattr(ghs_module, "replay", no_replay)
            search.observe(p, toy_reward(p.state))


def test_a_design_phase_does_not_evict_the_pools_inputs(
    space: ToySpace, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The design phase's cache (here one entry) churns through every next state it scores;
    the learning phase keeps the pool's inputs apart, so it never re-derives them."""
    from rgdsl.search.ghs import ghs as ghs_module

    search = _ghs(space, feature_cache=1)
    for _ in range(4):
        p = search.propose()
        search.observe(p, toy_reward(p.state))
    search.propose()

    def no_replay(*_: object) -> None:
        raise AssertionError("the learning phase re-derived a pool state")

    monkeypatch.setattr(ghs_module, "replay", no_replay)
    search.train()


def test_kept_pool_inputs_train_exactly_as_re_derived_ones(
    space: ToySpace, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The pool's kept inputs (adjacency as bool) are the features bit for bit: a search
    that keeps none and re-derives every state learns the same weights."""
    from rgdsl.search.ghs import ghs as ghs_module

    def run(feature_cache: int) -> list[torch.Tensor]:
        search = _ghs(space, opt_iter=3, feature_cache=feature_cache)
        for _ in range(5):
            p = search.propose()
            search.observe(p, toy_reward(p.state))
        return [t.clone() for t in search.model.parameters()]

    kept = run(20_000)
    monkeypatch.setattr(ghs_module, "POOL_INPUTS", 0)
    re_derived = run(0)
    assert all(torch.equal(a, b) for a, b in zip(kept, re_derived, strict=True))


def _prefer_unfinished(search: GHSSearch) -> None:
    """A value function that rates every unfinished state above every finished one."""
    search.predict = lambda states: [0.0 if "S" not in s.graph else 1.0 for s in states]


def test_greedy_walks_are_stopped_before_they_cannot_finish(space: ToySpace) -> None:
    search = _ghs(space, eps_start=0.0, eps_end=0.0, eps_sample_start=1.0, eps_sample_end=1.0)
    _prefer_unfinished(search)
    p = search.propose()
    assert p is not None and space.is_complete(p.state)
    assert p.state.depth == space.max_depth  # kept unfinished as long as it could
    assert search.invalid_candidates == 0


def test_without_pruning_greedy_walks_run_to_the_depth_limit_and_are_regenerated(
    space: ToySpace,
) -> None:
    search = _ghs(
        space,
        eps_start=0.0,
        eps_end=0.0,
        eps_sample_start=1.0,
        eps_sample_end=1.0,
        prune_unfinishable=False,
        max_candidate_tries=5,
    )
    _prefer_unfinished(search)
    assert search.propose() is None  # the original's behaviour: every walk ends incomplete
    assert search.invalid_candidates == 5


def test_greedy_walks_on_the_standard_grammar_finish_first_time() -> None:
    from rgdsl.lang import load_grammar
    from rgdsl.search import GrammarSpace

    space = GrammarSpace(load_grammar("standard"))
    search = GHSSearch(
        space, GHSConfig(eps_start=0.0, eps_end=0.0, num_samples=2, opt_iter=1), seed=0
    )
    for _ in range(2):
        p = search.propose()
        assert p is not None and space.is_complete(p.state)
        search.observe(p, Outcome(5.0))
    assert search.invalid_candidates == 0
