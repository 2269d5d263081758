"""Diagnostics latency of ``rgc lsp`` for edits in a 2,000-line grammar (goal: < 100 ms).

A real server subprocess is driven over stdio by pygls's client, exactly as an editor would:
the document is opened, then edited, and the time from sending ``didChange`` to receiving
``publishDiagnostics`` for the new version is measured. Three edits: one that keeps the file
valid (a number changes), one that breaks it (a ``}`` is deleted halfway down, so the
syntax-error recovery runs), and a burst of 10 keystrokes sent at once (the debounce makes
one compile of them). The protocol rows run with the debounce off (``debounce_ms`` 0: the
latency of the work itself) and at the default 50 ms (what a user gets).

The in-process rows split the work: the compile ``rgc check`` runs (``compile_tree``), the
server's incremental path, and the extras computed on the first request. They give wall
time and CPU time; on a shared machine the wall time includes waiting for a core, the CPU
time is what the step costs on an idle one. Run as
``.venv/bin/python benchmarks/bench_lsp.py [--repeat N]``.
"""

from __future__ import annotations

import argparse
import asyncio
import statistics
import sys
import time

from lsprotocol import types
from pygls.lsp.client import LanguageClient

URI = "file:///tmp/bench_lsp.rg"


def big_grammar(lines: int = 2000) -> str:
    """A grammar of chained parts, each with its own symbols, types and rules; ~``lines``."""
    out = [
        "rg 1",
        "grammar big",
        "start part_0",
        "max_steps 40",
        "terminal node link",
        "terminal edge joint",
        "",
    ]
    i = 0
    while len(out) < lines - 4:
        out += [
            f"# part {i}: one segment, then the next part",
            f"node part_{i}",
            f"edge joint_{i}",
            f"link seg_{i} {{ length: 0.{1 + i % 8} m, radius: 0.0{1 + i % 5} m, "
            "density: 2 kg/m }",
            f"joint hinge_{i} {{ type: hinge, axis: [0, 1, 0], rotation: {i % 90} deg about "
            "[0, 0, 1] }",
            f"rule grow_{i} {{",
            f"  lhs {{ p: part_{i} }}",
            "  rhs {",
            f"    p: seg_{i}",
            f"    q: part_{i + 1}",
            f"    p -> q: joint_{i}",
            "  }",
            "}",
            f"rule finish_joint_{i}: joint_{i} => hinge_{i}",
            f"rule stop_{i}: part_{i} => seg_{i}",
            "",
        ]
        i += 1
    out += [f"node part_{i}", f"rule stop_{i}: part_{i} => link", ""]
    return "\n".join(out)


class _Client:
    def __init__(self, debounce_ms: int) -> None:
        self.client = LanguageClient("bench", "1")
        self.debounce_ms = debounce_ms
        self.waiters: dict[int, asyncio.Future[float]] = {}
        self.published: list[int] = []

        @self.client.feature(types.TEXT_DOCUMENT_PUBLISH_DIAGNOSTICS)
        def _published(params: types.PublishDiagnosticsParams) -> None:
            now = time.perf_counter()
            version = params.version or 0
            self.published.append(version)
            fut = self.waiters.pop(version, None)
            if fut is not None and not fut.done():
                fut.set_result(now)

    def expect(self, version: int) -> asyncio.Future[float]:
        fut: asyncio.Future[float] = asyncio.get_running_loop().create_future()
        self.waiters[version] = fut
        return fut

    async def start(self, text: str) -> None:
        await self.client.start_io(sys.executable, "-m", "rgdsl.lsp")
        await self.client.initialize_async(
            types.InitializeParams(
                capabilities=types.ClientCapabilities(),
                initialization_options={"debounce_ms": self.debounce_ms},
            )
        )
        self.client.initialized(types.InitializedParams())
        fut = self.expect(1)
        self.client.text_document_did_open(
            types.DidOpenTextDocumentParams(
                text_document=types.TextDocumentItem(
                    uri=URI, language_id="rg", version=1, text=text
                )
            )
        )
        await fut

    def change(self, version: int, text: str) -> None:
        self.client.text_document_did_change(
            types.DidChangeTextDocumentParams(
                text_document=types.VersionedTextDocumentIdentifier(uri=URI, version=version),
                content_changes=[types.TextDocumentContentChangeWholeDocument(text=text)],
            )
        )

    async def stop(self) -> None:
        await self.client.shutdown_async(None)
        self.client.exit(None)
        await self.client.stop()


async def _measure(debounce_ms: int, text: str, repeat: int) -> dict[str, list[float]]:
    c = _Client(debounce_ms)
    await c.start(text)
    valid = text.replace("length: 0.1 m", "length: 0.2 m", 1)
    broken = text.replace("    p -> q: joint_62\n  }\n}", "    p -> q: joint_62\n  }\n", 1)
    assert valid != text and broken != text
    results: dict[str, list[float]] = {"valid edit": [], "syntax error edit": [], "burst of 10": []}
    version = 1
    for _ in range(repeat):
        for name, new in (("valid edit", valid), ("syntax error edit", broken)):
            for body in (new, text):  # edit, then undo (both timed as that edit's kind)
                version += 1
                fut = c.expect(version)
                t0 = time.perf_counter()
                c.change(version, body)
                results[name].append((await fut) - t0)
        # a burst: ten keystrokes typing a comment, then the last one's diagnostics
        start_version = version
        base = text
        for k in range(10):
            version += 1
            base = base + ("#" if k == 0 else "x")
            if k == 9:
                fut = c.expect(version)
                t0 = time.perf_counter()
            c.change(version, base)
        results["burst of 10"].append((await fut) - t0)
        published_in_burst = [v for v in c.published if start_version < v <= version]
        results.setdefault("compiles published per burst", []).append(len(published_in_burst))
        version += 1
        fut = c.expect(version)
        c.change(version, text)
        await fut
    await c.stop()
    return results


def _in_process(text: str, repeat: int) -> list[tuple[str, float, float]]:
    """``(step, median wall s, median CPU s)``: CPU time is what the step costs on an idle
    core, whatever else the machine runs (wall time includes waiting for a core)."""
    from rgdsl.lang.compile import compile_tree
    from rgdsl.lsp.analysis import analyse_text
    from rgdsl.lsp.convert import to_lsp
    from rgdsl.lsp.incremental import ParseCache, salvage

    valid = text.replace("length: 0.1 m", "length: 0.2 m", 1)
    broken = text.replace("    p -> q: joint_62\n  }\n}", "    p -> q: joint_62\n  }\n", 1)
    trees = ParseCache()
    analyse_text(text, path="big.rg", trees=trees).index  # noqa: B018 (warm the caches)
    analyse_text(broken, path="big.rg", trees=trees).index  # noqa: B018

    def median(fn, reset=None) -> tuple[float, float]:
        wall, cpu = [], []
        for _ in range(repeat):
            if reset is not None:
                reset()
            t0, c0 = time.perf_counter(), time.process_time()
            fn()
            wall.append(time.perf_counter() - t0)
            cpu.append(time.process_time() - c0)
        return statistics.median(wall), statistics.median(cpu)

    def back() -> None:  # the edit is measured from the unedited text each time
        analyse_text(text, path="big.rg", trees=trees)

    a = analyse_text(text, path="big.rg")
    rows = [
        ("compile_tree (= rgc check), valid", lambda: compile_tree(text, path="big.rg"), None),
        ("compile_tree, syntax error", lambda: compile_tree(broken, path="big.rg"), None),
        ("valid edit (incremental)", lambda: analyse_text(valid, path="big.rg", trees=trees), back),
        ("syntax error edit", lambda: analyse_text(broken, path="big.rg", trees=trees), back),
        (
            "name index (first request)",
            lambda: analyse_text(text, path="big.rg", trees=trees).index,
            None,
        ),
        ("salvage of the broken file", lambda: salvage(broken, path="big.rg", cache=trees), None),
        ("diagnostics → LSP", lambda: [to_lsp(d, a.lines, URI) for d in a.diagnostics], None),
    ]
    return [(name, *median(fn, reset)) for name, fn, reset in rows]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=10)
    args = parser.parse_args()
    text = big_grammar()
    n_lines = text.count("\n") + 1
    print(f"grammar: {n_lines} lines, {len(text)} chars; {args.repeat} repeats; median and max")
    print(f"{'in process':44} {'wall ms':>10} {'CPU ms':>8}")
    for name, wall, cpu in _in_process(text, args.repeat):
        print(f"{name:44} {wall * 1e3:10.1f} {cpu * 1e3:8.1f}")
    print()
    print(
        f"{'over the protocol (didChange → diagnostics)':44} {'debounce':>9} "
        f"{'median ms':>10} {'max ms':>8}"
    )
    for debounce in (0, 50):
        res = asyncio.run(_measure(debounce, text, args.repeat))
        for name, samples in res.items():
            if name.startswith("compiles"):
                print(f"{name:44} {debounce:>7}ms {statistics.median(samples):>10.0f}")
                continue
            print(
                f"{name:44} {debounce:>7}ms {statistics.median(samples) * 1e3:10.1f} "
                f"{max(samples) * 1e3:8.1f}"
            )


if __name__ == "__main__":
    main()
