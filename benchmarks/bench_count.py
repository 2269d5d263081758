"""Counting designs: generating polynomials (``dp``) against the exact state search.

Run: ``.venv/bin/python benchmarks/bench_count.py [--states-up-to N]``. For every shipped
grammar prints the number of distinct complete designs within 10, 20, 30 and 40 steps (dp,
no cross-check, so the time is the DP's alone), then, for small budgets, the state search's
count and time next to the DP's, so the two can be compared on the same machine.
"""

from __future__ import annotations

import argparse
import time

from rgdsl.derive.count import count_designs
from rgdsl.derive.count_dp import NotDecomposableError, count_designs_dp

SHIPPED = ["standard", "simple", "asymmetric", "wheel", "headtail"]


def load(name: str):
    from rgdsl.lang import load_grammar

    return load_grammar(name)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--states-up-to", type=int, default=9, help="largest state-search N")
    args = parser.parse_args()

    print(f"{'grammar':<11} {'N':>3} {'designs (dp)':>22} {'dp s':>7}")
    for name in SHIPPED:
        grammar = load(name)
        for n in (10, 20, 30, 40):
            t = time.perf_counter()
            try:
                result = count_designs_dp(grammar, n, verify_steps=0)
            except NotDecomposableError as exc:
                print(f"{name:<11} {n:>3} not decomposable: {exc}")
                break
            print(f"{name:<11} {n:>3} {result.count:>22} {time.perf_counter() - t:>7.3f}")

    print()
    print(f"{'grammar':<11} {'N':>3} {'states':>8} {'designs':>9} {'states s':>9} {'dp s':>7}")
    for name in SHIPPED:
        grammar = load(name)
        for n in range(7, args.states_up_to + 1):
            t = time.perf_counter()
            ref = count_designs(grammar, n)
            t_states = time.perf_counter() - t
            t = time.perf_counter()
            result = count_designs_dp(grammar, n, verify_steps=0)
            t_dp = time.perf_counter() - t
            agree = "" if result.by_steps == ref.by_steps else "  MISMATCH"
            print(
                f"{name:<11} {n:>3} {ref.states:>8} {ref.count:>9} {t_states:>9.2f} "
                f"{t_dp:>7.3f}{agree}"
            )

    grammar = load("standard")
    result = count_designs_dp(grammar, 40, verify_steps=0)
    print()
    print("standard within 40 steps, by number of links:")
    for links, count in result.by_links.items():
        print(f"  {links:>3} links: {count}")


if __name__ == "__main__":
    main()
