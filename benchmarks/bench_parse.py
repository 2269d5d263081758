"""Parse and compile time of ``grammars/standard.rg``: cold (first call in a process) and cached.

Cold includes building the LALR parser (lark loads its tables from its on-disk cache after the
first run); cached reuses the process-wide parser, which is what every call after the first
pays. Run as ``.venv/bin/python benchmarks/bench_parse.py``.
"""

from __future__ import annotations

import statistics
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SOURCE = (ROOT / "grammars" / "standard.rg").read_text()
REPEAT = 50


def _time(fn, repeat: int = REPEAT) -> tuple[float, float]:
    samples = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        samples.append(time.perf_counter() - t0)
    return min(samples), statistics.median(samples)


def main() -> None:
    t0 = time.perf_counter()
    from rgdsl.lang.compile import compile_source
    from rgdsl.lang.parse import parse_text

    t1 = time.perf_counter()
    compile_source(SOURCE, path="standard.rg")
    t2 = time.perf_counter()

    from rgdsl.lang.check import analyse
    from rgdsl.lang.fmt import format_text
    from rgdsl.lang.lower import lower

    module, _ = parse_text(SOURCE)
    rows = [
        ("import rgdsl.lang", t1 - t0, t1 - t0),
        ("first compile (builds parser)", t2 - t1, t2 - t1),
        ("parse (cached parser)", *_time(lambda: parse_text(SOURCE))),
        ("lower (AST -> Grammar)", *_time(lambda: lower(module))),
        ("analyses", *_time(lambda: analyse(lower(module).grammar))),
        ("compile_source (cached)", *_time(lambda: compile_source(SOURCE))),
        ("format_text (with checks)", *_time(lambda: format_text(SOURCE), 10)),
    ]
    tokens = len(SOURCE.split())
    print(f"standard.rg: {len(SOURCE)} chars, ~{tokens} words, 20 rules")
    print(f"{'step':32} {'min ms':>9} {'median ms':>10}")
    for name, best, median in rows:
        print(f"{name:32} {best * 1e3:9.2f} {median * 1e3:10.2f}")


if __name__ == "__main__":
    main()
