"""The search's own overhead: GHS's design and learning phases, before and after issue 14.

GHS runs on the standard grammar with a *synthetic* reward (a smooth function of the
design's links and hinges plus a fixed per-design jitter, microseconds to compute), so the
times are the search's alone, not MuJoCo's. The ε schedule spans ``--iterations``, so the
run goes from random walks to greedy ones as a real search does. For each variant and seed it
prints:

- ``design ms/cand``: design-phase time per candidate (a phase's time over its walks), the
  run's mean and its last quarter's (the greedy phase; issue 14's goal: ≤ 20 ms both);
- ``late graphs/cand`` and ``late network ms/cand``: in the last quarter, the next states
  the value network scores per candidate and the network's time on them (the floor under the
  design phase: the original scores every next state of every greedy step, so only a cheaper
  network or fewer next states lowers it);
- ``learn s/iter``: the learning phase (``opt_iter`` Adam steps) per iteration (goal ≤ 0.5 s);

all in CPU seconds of this process (torch runs one thread), which a busy shared machine
inflates less than wall time;

``--next-states`` instead times deriving one next state (matching, rewriting, exact hash) as
``GrammarSpace.step`` does it, the hash built from the parent's subtree strings, against the
full ``canonical_hash`` of each new graph, interleaved in one process on the states a real
run's last quarter expanded;

and, for each seed, every variant beside ``float64``: the first iteration whose proposal
differs, the mean training loss and prediction error of each, and the best reward each
found, so a change of numerics is judged on its learning curve and not only on its speed.

Variants: ``float32`` and ``float64`` (GHS's ``dtype``), and ``before``: float64 with the
search as it was before issue 14 (the network's full ``forward``, with its two unused
DiffPool losses; no GNN inputs kept with a proposal; a design space that matches every rule
again for each step and builds the robot for every GNN input; next states cached only for a
state reached by the same rules; the garbage collector running), patched back in here so
that before and after run in one process on one machine load. ``before`` and ``float64``
must propose the same designs (the changes are exact). The variants alternate per seed, so
the load hits all alike; the load average is printed with the table. Run:

    nice -n 10 .venv/bin/python benchmarks/bench_ghs_overhead.py --iterations 40 --seeds 0 1
"""

from __future__ import annotations

import argparse
import hashlib
import math
import os
import sys
import time
from typing import Any

import numpy as np

from rgdsl import derive
from rgdsl.lang import load_grammar
from rgdsl.robot.build import build_robot
from rgdsl.search import DesignState, GrammarSpace, Outcome
from rgdsl.search.ghs import GHSConfig, GHSSearch
from rgdsl.search.ghs.features import robot_features


class BeforeSpace(GrammarSpace):
    """The design space before issue 14: every step matched its rule again in full, and the
    GNN inputs came from the built robot."""

    def features(self, state: DesignState) -> tuple[np.ndarray, np.ndarray]:
        return robot_features(build_robot(state.graph), self._labels)

    def actions(self, state: DesignState) -> list[int]:
        if state.depth >= self.max_depth:
            return []
        return sorted(derive.applicable_rules(self.grammar, state.graph))

    def step(self, state: DesignState, action: int) -> DesignState:
        rule = self.grammar.rules[action]
        graph = derive.apply_rule(
            state.graph, rule, derive.applicable_matches(rule, state.graph)[0]
        )
        return DesignState(graph, (*state.rules, action), derive.canonical_hash(graph))


def children_before(search: GHSSearch, state: DesignState) -> list[DesignState]:
    """GHS's next states before issue 14: cached only for a state reached by the same rules."""
    hit = search._transitions.get(state.key)
    if hit is not None and hit[0].rules == state.rules:
        search._transitions.move_to_end(state.key)
        return hit[1]
    nexts = [search.space.step(state, a) for a in search.space.actions(state)]
    nexts = [n for n in nexts if search._finishable(n)]
    search._transitions[state.key] = (state, nexts)
    if len(search._transitions) > search.config.transition_cache:
        search._transitions.popitem(last=False)
    return nexts


def synthetic_reward(space: GrammarSpace, state: Any) -> float:
    """4 (standing still) + up to 2 for hinges, less for size, plus a fixed jitter: the
    network has something to learn, and nearby designs score differently."""
    x, _ = space.features(state)
    hinges = float(x[:, 2].sum())
    jitter = int(hashlib.sha1(state.key.encode()).hexdigest()[:8], 16) / 2**32
    return 4.0 + 2.0 * math.tanh(hinges / 8.0) - 0.02 * len(x) + 0.3 * (jitter - 0.5)


def run(variant: str, seed: int, iterations: int) -> dict[str, Any]:
    dtype = "float64" if variant == "before" else variant
    grammar = load_grammar("standard")
    space = BeforeSpace(grammar) if variant == "before" else GrammarSpace(grammar)
    search = GHSSearch(space, GHSConfig(num_iterations=iterations, dtype=dtype), seed=seed)
    if variant == "before":
        model = search.model
        model.value = lambda x, adj, mask=None: type(model).forward(model, x, adj, mask)[0]
        search._keep_features = lambda walk: None
        search._children = lambda state: children_before(search, state)
        search.propose = lambda: GHSSearch._propose(search)  # the collector left running
        # learning drew its inputs from the design phase's cache, re-deriving evicted states
        search._pool_input = lambda key, rules: search._feature(key, None, rules)
        search._keep_pool_input = lambda key, inputs: inputs
    design, learn, losses, errors, rewards, keys = [], [], [], [], [], []
    scored = {"graphs": 0, "seconds": 0.0, "on": False}  # the design phase's network work
    value = search.model.value

    def counted(x: Any, adj: Any, mask: Any = None) -> Any:
        if not scored["on"]:
            return value(x, adj, mask)
        start = time.process_time()
        try:
            return value(x, adj, mask)
        finally:
            scored["graphs"] += int(x.shape[0])
            scored["seconds"] += time.process_time() - start

    search.model.value = counted
    late_from, late_candidates = 3 * iterations // 4, 0
    for i in range(iterations):
        scored["on"] = i >= late_from
        start = time.process_time()
        proposal = search.propose()
        mid = time.process_time()
        scored["on"] = False
        if i >= late_from:
            late_candidates += proposal.info["candidates"]
        reward = synthetic_reward(space, proposal.state)
        learned = time.process_time()
        record = search.observe(proposal, Outcome(reward))
        end = time.process_time()
        design.append((mid - start) / proposal.info["candidates"])
        learn.append(end - learned)
        losses.append(record.loss)
        errors.append(record.prediction_error)
        rewards.append(reward)
        keys.append(proposal.state.key)
    late = design[late_from:]
    return {
        "design": float(np.mean(design)),
        "design_late": float(np.mean(late)),
        "graphs_late": scored["graphs"] / max(late_candidates, 1),
        "network_late": scored["seconds"] / max(late_candidates, 1),
        "learn": float(np.mean(learn)),
        "loss": float(np.mean(losses)),
        "error": float(np.mean(errors)),
        "best": float(max(rewards)),
        "keys": keys,
    }


def next_state_cost(seed: int, iterations: int, rounds: int = 5) -> dict[str, float]:
    """CPU µs to derive one next state (match, rewrite, exact hash) the way
    ``GrammarSpace.step`` does (the hash from the parent's subtrees) and the way it did before
    (``apply_rule`` + a full ``canonical_hash``), interleaved in one process with the
    collector paused as in a design phase, on the states a real run's last quarter expanded."""
    import gc

    grammar = load_grammar("standard")
    space = GrammarSpace(grammar)
    search = GHSSearch(space, GHSConfig(num_iterations=iterations), seed=seed)
    expanded: list[DesignState] = []
    children = search._children

    def recording(state: DesignState) -> list[DesignState]:
        if search.iterations_done >= 3 * iterations // 4 and len(expanded) < 800:
            expanded.append(state)
        return children(state)

    search._children = recording
    for _ in range(iterations):
        proposal = search.propose()
        search.observe(proposal, Outcome(synthetic_reward(space, proposal.state)))
    work = [(state, space.actions(state)) for state in expanded]
    count = sum(len(actions) for _, actions in work)

    def incremental() -> float:
        fresh = GrammarSpace(grammar)
        start = time.process_time()
        for state, actions in work:
            for a in actions:
                fresh.step(state, a)
        return time.process_time() - start

    def full() -> float:
        start = time.process_time()
        for state, actions in work:
            for a in actions:
                rule = grammar.rules[a]
                match = derive.first_applicable_match(rule, state.graph)
                derive.canonical_hash(derive.apply_rule(state.graph, rule, match))
        return time.process_time() - start

    times: dict[str, list[float]] = {"full hash": [], "incremental hash": []}
    was = gc.isenabled()
    gc.disable()
    try:
        for _ in range(rounds):
            times["full hash"].append(full())
            times["incremental hash"].append(incremental())
    finally:
        if was:
            gc.enable()
    out = {k: 1e6 * float(np.median(v)) / count for k, v in times.items()}
    out["next states"] = float(count)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=60)
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument(
        "--variants",
        nargs="+",
        default=["before", "float64", "float32"],
        choices=["before", "float64", "float32"],
    )
    parser.add_argument(
        "--next-states",
        action="store_true",
        help="only time deriving a next state, full against incremental hash (seed 0)",
    )
    args = parser.parse_args(argv)
    if args.next_states:
        cost = next_state_cost(args.seeds[0], args.iterations)
        print(
            f"deriving a next state (match, rewrite, exact hash), CPU µs, median of 5 rounds "
            f"over the {cost['next states']:.0f} next states of the states seed "
            f"{args.seeds[0]}'s last quarter expanded:"
        )
        print(f"{'hash':<18}{'µs/next state':>14}")
        for name in ("full hash", "incremental hash"):
            print(f"{name:<18}{cost[name]:>14.1f}")
        return 0
    results: dict[tuple[str, int], dict[str, Any]] = {}
    for seed in args.seeds:
        for variant in args.variants:
            results[variant, seed] = run(variant, seed, args.iterations)
            r = results[variant, seed]
            print(
                f"  {variant} seed {seed}: design {1000 * r['design']:.1f} ms/cand, "
                f"learn {r['learn']:.3f} s/iter",
                file=sys.stderr,
                flush=True,
            )

    load = os.getloadavg()
    print(
        f"\nGHS overhead, standard grammar, synthetic reward, {args.iterations} iterations "
        f"(ε schedule over the run), seeds {args.seeds}; load average "
        f"{load[0]:.1f} {load[1]:.1f} {load[2]:.1f} on {os.cpu_count()} CPUs"
    )
    head = (
        f"{'variant':<9}{'design ms/cand':>16}{'late ms/cand':>14}{'late graphs/cand':>18}"
        f"{'late network ms/cand':>22}{'learn s/iter':>14}"
    )
    print(head)
    print("-" * len(head))
    for variant in args.variants:
        rs = [results[variant, s] for s in args.seeds]
        print(
            f"{variant:<9}{1000 * np.mean([r['design'] for r in rs]):>16.1f}"
            f"{1000 * np.mean([r['design_late'] for r in rs]):>14.1f}"
            f"{np.mean([r['graphs_late'] for r in rs]):>18.0f}"
            f"{1000 * np.mean([r['network_late'] for r in rs]):>22.1f}"
            f"{np.mean([r['learn'] for r in rs]):>14.3f}"
        )
    print(
        "late graphs/cand: next states the network scores per candidate in the last quarter\n"
        "(every next state of every greedy step, as the original does); late network ms/cand:\n"
        "the network's time on them, a floor under 'late ms/cand' that only a cheaper network\n"
        "or fewer scored states lowers"
    )
    for b in (v for v in args.variants if v != "float64" and "float64" in args.variants):
        a = "float64"
        print(f"\nlearning curve, {a} | {b}")
        head = (
            f"{'seed':<6}{'first different proposal':>26}{'mean loss':>22}"
            f"{'mean |pred - r|':>22}{'best reward':>18}"
        )
        print(head)
        print("-" * len(head))
        for s in args.seeds:
            ra, rb = results[a, s], results[b, s]
            differ = [
                i for i, (x, y) in enumerate(zip(ra["keys"], rb["keys"], strict=True)) if x != y
            ]
            first = str(differ[0]) if differ else "none"
            print(
                f"{s:<6}{first:>26}{ra['loss']:>11.4f} |{rb['loss']:>8.4f}"
                f"{ra['error']:>11.4f} |{rb['error']:>8.4f}"
                f"{ra['best']:>8.3f} |{rb['best']:>7.3f}"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
