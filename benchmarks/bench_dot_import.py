"""DOT import and ``.rg`` printing speed on the original RoboGrammar grammar files.

For each original grammar (``../shared/original-grammars``, skipped if absent) this prints
the file size, the rule count, the time to import it (lex, parse, build the rules) and the
time to print the result as ``.rg`` source, each the best of several repeats.

Run: ``.venv/bin/python benchmarks/bench_dot_import.py [--repeat N]``.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from functools import partial
from pathlib import Path

from rgdsl.lang.dot import dot_to_grammar
from rgdsl.lang.printer import grammar_to_rg

ORIGINALS = Path(__file__).resolve().parents[1].parent / "shared" / "original-grammars"


def best_of(repeat: int, fn: Callable[[], object]) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=20)
    args = parser.parse_args()
    files = sorted(ORIGINALS.glob("*.dot"))
    if not files:
        print(f"no original grammars under {ORIGINALS}; nothing to measure")
        return
    print(f"{'file':<26} {'bytes':>6} {'rules':>5} {'import ms':>10} {'print ms':>9}")
    for path in files:
        text = path.read_text()
        grammar = dot_to_grammar(text, path=str(path))
        t_import = best_of(args.repeat, partial(dot_to_grammar, text, path=str(path)))
        t_print = best_of(args.repeat, partial(grammar_to_rg, grammar))
        print(
            f"{path.name:<26} {len(text):>6} {len(grammar.rules):>5} "
            f"{t_import * 1e3:>10.2f} {t_print * 1e3:>9.2f}"
        )


if __name__ == "__main__":
    main()
