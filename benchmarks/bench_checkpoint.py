"""Checkpoints: the data-only JSON format against the pickle it replaced (time and size).

Run: ``.venv/bin/python benchmarks/bench_checkpoint.py [--nodes 1000 10000]``. For MCTS trees
of each size (synthetic: random statistics, 5 tried actions and 10 AMAF entries per node, which
is what the cost depends on) times ``checkpoint()`` and ``restore()`` (the data format,
validated) against pickling the same state the way rgdsl did before (``pickle.dumps`` /
``pickle.loads`` of the node objects), best of three; then the same for GHS's value network and
Adam state after a few iterations on the toy grammar.
"""

from __future__ import annotations

import argparse
import pickle
import random
import time
from collections.abc import Callable
from typing import Any

from rgdsl.search.mcts import MCTSConfig, MCTSSearch, TreeNode, _bump
from rgdsl.search.toy import ToySpace, toy_reward


def best_of(fn: Callable[[], Any], n: int = 3) -> tuple[float, Any]:
    times, out = [], None
    for _ in range(n):
        start = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - start)
    return min(times), out


def synthetic_mcts(space: ToySpace, nodes: int) -> MCTSSearch:
    search = MCTSSearch(space, MCTSConfig(max_tries=20), seed=0)
    rng = random.Random(0)
    for _ in range(nodes):
        node = TreeNode(visit_count=rng.randint(1, 50), result_sum=rng.random() * 20)
        node.result_max = rng.random()
        for a in range(5):
            _bump(node.action_visits, node.action_sums, node.action_maxes, a, rng.random())
        for a in range(10):
            _bump(node.amaf_visits, node.amaf_sums, node.amaf_maxes, a % 5, rng.random())
        search.nodes[f"{rng.getrandbits(256):064x}"] = node  # keys like real design hashes
    return search


def old_state(search: Any, backend_state: dict[str, Any]) -> bytes:
    blob = {"rng": search.rng.bit_generator.state, "done": 0, "backend": backend_state}
    return pickle.dumps(blob, protocol=pickle.HIGHEST_PROTOCOL)


def row(what: str, save_old: float, load_old: float, size_old: int, new: tuple) -> None:
    save, load, size = new
    print(
        f"{what:<22} {save_old * 1e3:>9.1f} {load_old * 1e3:>9.1f} {size_old / 1e6:>9.2f}"
        f" {save * 1e3:>9.1f} {load * 1e3:>9.1f} {size / 1e6:>9.2f}"
    )


def bench_mcts(space: ToySpace, nodes: int) -> None:
    search = synthetic_mcts(space, nodes)
    legacy = {
        "nodes": search.nodes,
        "nblocked": search.nblocked,
        "leaf": None if search.leaf is None else [s.rules for s in search.leaf],
        "leaf_actions": search.leaf_actions,
        "leaf_serial": search.leaf_serial,
        "tries": search.tries,
    }
    t_old, blob_old = best_of(lambda: old_state(search, legacy))
    l_old, _ = best_of(lambda: pickle.loads(blob_old))
    t_new, blob = best_of(search.checkpoint)
    fresh = MCTSSearch(space, MCTSConfig(max_tries=20), seed=1)
    l_new, _ = best_of(lambda: fresh.restore(blob))
    what = f"MCTS, {len(search.nodes)} nodes"
    row(what, t_old, l_old, len(blob_old), (t_new, l_new, len(blob)))


def bench_ghs(space: ToySpace) -> None:
    from rgdsl.search.ghs import GHSConfig, GHSSearch

    ghs = GHSSearch(space, GHSConfig(num_samples=2, opt_iter=2), seed=0)
    for _ in range(5):
        p = ghs.propose()
        ghs.observe(p, toy_reward(p.state))
    legacy = {"model": ghs.model.state_dict(), "optimizer": ghs.optimizer.state_dict()}
    t_old, blob_old = best_of(lambda: old_state(ghs, legacy))
    l_old, _ = best_of(lambda: pickle.loads(blob_old))
    t_new, blob = best_of(ghs.checkpoint)
    other = GHSSearch(space, GHSConfig(num_samples=2, opt_iter=2), seed=1)
    l_new, _ = best_of(lambda: other.restore(blob))
    row("GHS net + Adam", t_old, l_old, len(blob_old), (t_new, l_new, len(blob)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--nodes", type=int, nargs="+", default=[1000, 10000])
    args = parser.parse_args()
    space = ToySpace()
    print(f"{'':<22} {'pickle':^28} {'data-only JSON':^28}")
    cols = " ".join(f"{c:>9}" for c in ("save ms", "load ms", "MB"))
    print(f"{'state':<22} {cols} {cols}")
    for n in args.nodes:
        bench_mcts(space, n)
    bench_ghs(space)


if __name__ == "__main__":
    main()
