"""Parse and compile time of ``grammars/standard.rg``: cold (first call in a process) and cached.

Cold includes building the LALR parser (its tables come from the per-user cache after the
first run, :mod:`rgdsl.lang.parser_cache`); cached reuses the process-wide parser, which is
what every call after the first pays. Two more tables: the cost of the parser tables in a fresh
process, built from scratch vs loaded from the private cache (why the cache exists), and the
human rendering of N diagnostics, which must grow linearly with N (it was quadratic: the
source was split into lines once per diagnostic). Run as
``.venv/bin/python benchmarks/bench_parse.py``.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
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

    from rgdsl.derive.analysis import analyse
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


_TABLES = """
import sys, time
from lark import Lark
from rgdsl.lang.syntax import PARSER_OPTIONS
from rgdsl.lang.parser_cache import open_parser
options = {**PARSER_OPTIONS, "propagate_positions": False}
t = time.perf_counter()
if sys.argv[1] == "build":
    Lark.open_from_package("rgdsl.lang", "rg.lark", **options)
else:
    open_parser("rgdsl.lang", "rg.lark", **options)
print(time.perf_counter() - t)
"""


def parser_tables(repeat: int = 5) -> None:
    """Parser tables in a fresh process: built from scratch vs loaded from the user cache."""
    with tempfile.TemporaryDirectory() as home:
        env = {**os.environ, "XDG_CACHE_HOME": home}
        fill = [sys.executable, "-c", _TABLES, "load"]
        subprocess.run(fill, env=env, check=True, capture_output=True)
        print(f"\n{'parser tables, fresh process':32} {'min ms':>9} {'median ms':>10}")
        for mode, label in (("build", "built (no cache)"), ("load", "loaded (user cache)")):
            samples = [
                float(
                    subprocess.run(
                        [sys.executable, "-c", _TABLES, mode],
                        env=env,
                        check=True,
                        capture_output=True,
                        text=True,
                    ).stdout
                )
                for _ in range(repeat)
            ]
            best, median = min(samples), statistics.median(samples)
            print(f"{label:32} {best * 1e3:9.2f} {median * 1e3:10.2f}")


def human_render() -> None:
    """``rgc check``'s human output for N errors: linear in N (ms per 1,000 stays flat)."""
    from rgdsl.diag.render import FileReport, render_human
    from rgdsl.lang.compile import compile_source

    head = "rg 1\ngrammar g\nstart s\nnode s\nterminal node link\nrule r: s => link\n"
    print(f"\n{'human output, N errors':32} {'ms':>9} {'ms/1000':>10}")
    for n in (2_000, 8_000, 32_000):
        text = head + "".join(f"link t{i} {{ length: 1 }}\n" for i in range(n))
        grammar, diags = compile_source(text, path="big.rg")
        report = [FileReport("big.rg", diags, grammar, text)]
        best = _time(lambda report=report: render_human(report), 3)[0]
        print(f"{f'N = {n:,}':32} {best * 1e3:9.1f} {best * 1e6 / n:10.2f}")


if __name__ == "__main__":
    main()
    parser_tables()
    human_render()
