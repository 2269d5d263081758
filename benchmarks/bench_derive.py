"""Derivation speed on the standard grammar: rule application, action queries, random designs.

Run: ``.venv/bin/python benchmarks/bench_derive.py``. Prints microseconds per operation,
measured over states visited by seeded random derivations (search generates many thousands of
these, so each step should stay well under a millisecond), then seconds for large designs
(1k, 10k and 100k links, walker-shaped): the canonical hash, the robot, writing and reading
the design file. ``--large-only`` prints only the second table.
"""

from __future__ import annotations

import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from rgdsl.derive import (
    applicable_rules,
    apply_rule,
    canonical_hash,
    first_applicable_match,
    initial_graph,
    is_complete,
    random_derivation,
)
from rgdsl.robot import build_robot


def load():
    from rgdsl.lang import load_grammar

    return load_grammar("standard")


def states(grammar, n_designs: int, seed: int = 0) -> list:
    """Every intermediate state of ``n_designs`` seeded random derivations."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n_designs):
        G = initial_graph(grammar)
        out.append(G)
        for step in random_derivation(grammar, rng).steps:
            rule = grammar.rule(step.rule)
            G = apply_rule(G, rule, first_applicable_match(rule, G))
            out.append(G)
    return out


def timed(fn, items) -> float:
    t = time.perf_counter()
    for x in items:
        fn(x)
    return (time.perf_counter() - t) / len(items) * 1e6


def large_rows() -> None:
    """Seconds per operation on designs of 1k, 10k and 100k links (each once: they are slow
    enough to time alone, and the point is how they grow)."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "derive"))
    from derive_fixtures import large_design

    from rgdsl.derive.designfile import graph_to_dict, load_design

    print(f"{'links':>7} {'nodes':>7} {'hash':>7} {'robot':>7} {'save':>7} {'load':>7} {'MB':>6}")
    for links in (1_000, 10_000, 100_000):
        G = large_design(links // 5, fanout=3)
        t0 = time.perf_counter()
        h = canonical_hash(G)
        t1 = time.perf_counter()
        robot = build_robot(G)
        t2 = time.perf_counter()
        content = {
            "format": "rgdsl-design",
            "version": 1,
            "grammar": {"name": "large", "hash": "0"},
            "derivation": [],
            "complete": True,
            "design_hash": h,
            "graph": graph_to_dict(G),
        }
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "large.json"
            path.write_text(json.dumps(content, indent=1))
            t3 = time.perf_counter()
            load_design(path)
            t4 = time.perf_counter()
            mb = path.stat().st_size / 1e6
        print(
            f"{len(robot.links):>7} {len(G):>7} {t1 - t0:>7.2f} {t2 - t1:>7.2f} "
            f"{t3 - t2:>7.2f} {t4 - t3:>7.2f} {mb:>6.1f}"
        )
    print("(seconds, one core; load = read, validate, rebuild and re-hash)")


def main() -> None:
    if "--large-only" in sys.argv:
        large_rows()
        return
    g = load()
    S = states(g, 200)
    pairs = []
    for G in S:
        for i in applicable_rules(g, G):
            rule = g.rules[i]
            pairs.append((G, rule, first_applicable_match(rule, G)))
    rng = np.random.default_rng(1)
    t = time.perf_counter()
    n_designs = n_steps = 0
    while time.perf_counter() - t < 3.0:
        d = random_derivation(g, rng)
        n_designs += 1
        n_steps += len(d)
    per_design = (time.perf_counter() - t) / n_designs * 1e6
    rows = [
        ("states sampled", f"{len(S)}", f"mean {np.mean([len(G) for G in S]):.1f} nodes"),
        (
            "apply_rule (first match given)",
            f"{timed(lambda p: apply_rule(*p, check=False), pairs):.1f} us",
            "",
        ),
        (
            "applicable_rules (action set)",
            f"{timed(lambda G: applicable_rules(g, G), S):.1f} us",
            "20 rules",
        ),
        ("canonical_hash", f"{timed(canonical_hash, S):.1f} us", "exact"),
        ("is_complete", f"{timed(is_complete, S):.1f} us", ""),
        ("build_robot", f"{timed(build_robot, S):.1f} us", "normalised"),
        (
            "random derivation (whole)",
            f"{per_design:.0f} us",
            f"{n_steps / n_designs:.1f} steps avg",
        ),
        ("  per step", f"{per_design / (n_steps / n_designs):.1f} us", "query + apply"),
    ]
    width = max(len(r[0]) for r in rows)
    print(f"{'operation':<{width}}  {'time':>10}  note")
    for name, value, note in rows:
        print(f"{name:<{width}}  {value:>10}  {note}")
    print()
    large_rows()


if __name__ == "__main__":
    main()
