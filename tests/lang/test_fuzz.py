"""Fuzzing the ``.rg`` compiler and the DOT importer: no traceback, every error located.

Inputs are mutations of real grammars (the shipped ``.rg`` grammars and test cases; the
original RoboGrammar DOT files from ``../shared`` and the DOT test cases), token soups,
amplified slices, hostile literals and random bytes. For every input the properties are:

- the front end returns diagnostics, never raises (a raise is a traceback for the user);
- every error and warning has a location (``file:line:col``, in the file, 1-based);
- a grammar that compiles also formats (``.rg``) or prints and compiles back equal (DOT);
- under ``-m fuzz``, each input finishes within ``TIME_LIMIT`` seconds (a hang detector with
  a wide margin: inputs are kilobytes and take milliseconds).

The default run uses a few examples per property (a few seconds in all). The long run:

    RGDSL_FUZZ_EXAMPLES=2000 RGDSL_FUZZ_REPORT=fuzz.json \\
        .venv/bin/python -m pytest tests/lang/test_fuzz.py -m fuzz -q

(see ``docs/fuzzing.md``); the report gives inputs tried, failures and the slowest input.
"""

from __future__ import annotations

import json
import os
import random
import re
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from shared_data import ORIGINALS, in_ci

from rgdsl.derive.grammar import Grammar
from rgdsl.diag import Diagnostic
from rgdsl.diag.render import FileReport, render_human
from rgdsl.lang.compile import compile_bytes
from rgdsl.lang.dot import decode_dot, import_dot, printed_size_error
from rgdsl.lang.fmt import format_text
from rgdsl.lang.printer import grammar_to_rg

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).parent
RG_SOURCES = [
    p.read_text(encoding="utf-8")
    for p in [*sorted((ROOT / "grammars").glob("*.rg")), *sorted(HERE.glob("cases/*/*.rg"))]
]
DOT_CASES = [p.read_text(encoding="utf-8") for p in sorted((HERE / "dot_cases").glob("*.dot"))]
ORIGINAL_DOTS = [p.read_text(encoding="utf-8") for p in sorted(ORIGINALS.glob("*.dot"))]
DOT_SOURCES = ORIGINAL_DOTS + DOT_CASES

LONG = os.environ.get("RGDSL_FUZZ_EXAMPLES")
#: Per-input wall-clock bound of the long run (a hang detector; inputs take milliseconds).
TIME_LIMIT = 10.0
QUICK = settings(
    max_examples=15, deadline=None, suppress_health_check=list(HealthCheck), database=None
)
FUZZ = settings(
    max_examples=int(LONG or 1000),
    deadline=None,
    suppress_health_check=list(HealthCheck),
    database=None,
)

# ---------------------------------------------------------------------------------------------
# what is recorded for the long run's report
# ---------------------------------------------------------------------------------------------

_STATS: dict[str, dict] = {}


def _record(kind: str, seconds: float, data: bytes) -> None:
    entry = _STATS.setdefault(kind, {"inputs": 0, "slowest_s": 0.0, "slowest_input": ""})
    entry["inputs"] += 1
    if seconds > entry["slowest_s"]:
        entry["slowest_s"] = seconds
        entry["slowest_input"] = data[:300].decode("utf-8", "replace") + (
            f"... ({len(data)} bytes)" if len(data) > 300 else ""
        )


@pytest.fixture(scope="module", autouse=True)
def _report() -> Iterator[None]:
    yield
    target = os.environ.get("RGDSL_FUZZ_REPORT")
    if target and _STATS:
        Path(target).write_text(json.dumps(_STATS, indent=2) + "\n", encoding="utf-8")


# ---------------------------------------------------------------------------------------------
# the properties
# ---------------------------------------------------------------------------------------------


def _located(diags: list[Diagnostic], path: str, text: str | None) -> None:
    lines = (text.count("\n") + 2) if text is not None else None
    for d in diags:
        assert re.fullmatch(r"RG\d{3}", d.code), d
        assert d.message and "Traceback" not in d.message, d
        assert d.span is not None, f"no location: {d}"
        assert d.span.path == path, d
        assert d.span.line >= 1 and d.span.column >= 1, d
        if lines is not None:
            assert d.span.line <= lines, d


def check_rg(data: bytes, *, timed: bool = False) -> None:
    """The ``.rg`` properties for one input (see the module docstring)."""
    start = time.perf_counter()
    grammar, diags = compile_bytes(data, path="fuzz.rg")
    text = data.decode("utf-8", "replace").removeprefix("\ufeff")
    _located(diags, "fuzz.rg", text)
    if grammar is None:
        assert any(d.is_error for d in diags)
    else:
        assert not any(d.is_error for d in diags)
        _ = grammar.content_hash
        formatted = format_text(text, path="fuzz.rg")
        assert format_text(formatted, path="fuzz.rg") == formatted
    render_human([FileReport("fuzz.rg", diags, grammar, text)])
    _finish("rg", start, data, timed)


def check_dot(data: bytes, *, timed: bool = False) -> None:
    """The DOT properties for one input: located errors, or a grammar that prints back."""
    start = time.perf_counter()
    text, diags = decode_dot(data, "fuzz.dot")
    grammar: Grammar | None = None
    if text is not None:
        grammar, diags = import_dot(text, path="fuzz.dot")
    _located(diags, "fuzz.dot", text)
    if grammar is not None:
        source = grammar_to_rg(grammar, rule_indices=True)
        if printed_size_error(source, "fuzz.dot") is None:
            from rgdsl.lang import compile_source

            again, rg_diags = compile_source(source, path="printed.rg")
            assert again == grammar, rg_diags
    else:
        assert any(d.is_error for d in diags)
    _finish("dot", start, data, timed)


def _finish(kind: str, start: float, data: bytes, timed: bool) -> None:
    seconds = time.perf_counter() - start
    _record(kind, seconds, data)
    if timed:
        assert seconds < TIME_LIMIT, f"{seconds:.1f} s on {data[:200]!r}"


# ---------------------------------------------------------------------------------------------
# inputs
# ---------------------------------------------------------------------------------------------

RG_TOKEN = re.compile(r"\s+|#[^\n]*|[A-Za-z_]\w*|[+-]?[0-9.]+(?:[eE][+-]?\d+)?|->|=>|\S")
DOT_TOKEN = re.compile(r'\s+|//[^\n]*|/\*.*?\*/|"(?:\\.|[^"\\])*"|[A-Za-z_]\w*|-?[0-9.]+|->|--|\S')
HOSTILE = [
    "9" * 5000,
    "1e400",
    "-1e400",
    "nan",
    "inf",
    "1e-400",
    "0." + "0" * 400 + "1",
    "-0",
    "+5",
    "0x1F",
    "1_000",
    "max_steps " + "9" * 4400,
    "[" * 300,
    "{" * 300,
    "}" * 50,
    "\x00",
    "\r",
    "\ufeff",
    "\u00e9",
    "\U0001f916",
    "a" * 3000,
    "#" + "x" * 500,
    "limits: [0 deg, 0 deg]",
    "rotation: 90 deg about [0, 0, 0]",
    "from",
    "mirrored",
    "as",
    "subgraph { " * 200,
    "digraph",
    '"',
    "/*",
    "<",
    ":",
    "+",
    "{"
    + " ".join(f"n{i}" for i in range(400))
    + "} -> {"
    + " ".join(f"m{i}" for i in range(400))
    + "}",
]


@st.composite
def token_mutants(draw: st.DrawFn, sources: list[str], token: re.Pattern[str]) -> bytes:
    """A real grammar with a few token edits: the inputs that are *almost* valid."""
    source = draw(st.sampled_from(sources))
    toks = token.findall(source)
    pool = toks + HOSTILE
    for _ in range(draw(st.integers(1, 6))):
        if not toks:
            break
        i = draw(st.integers(0, len(toks) - 1))
        op = draw(st.sampled_from(["delete", "duplicate", "swap", "replace", "insert", "repeat"]))
        if op == "delete":
            del toks[i]
        elif op == "duplicate":
            toks.insert(i, toks[i])
        elif op == "swap" and i + 1 < len(toks):
            toks[i], toks[i + 1] = toks[i + 1], toks[i]
        elif op == "replace":
            toks[i] = draw(st.sampled_from(pool))
        elif op == "insert":
            toks.insert(i, draw(st.sampled_from(pool)))
        elif op == "repeat":  # amplify a slice: many statements, deep nesting, long lines
            j = draw(st.integers(i, min(len(toks), i + 40)))
            toks[i:j] = toks[i:j] * draw(st.integers(2, 60))
    return "".join(toks).encode("utf-8")


@st.composite
def byte_mutants(draw: st.DrawFn, sources: list[str]) -> bytes:
    """A real grammar with a few byte edits (invalid UTF-8, cut characters, stray bytes)."""
    data = bytearray(draw(st.sampled_from(sources)).encode("utf-8"))
    for _ in range(draw(st.integers(1, 5))):
        if not data:
            break
        i = draw(st.integers(0, len(data) - 1))
        op = draw(st.sampled_from(["flip", "insert", "delete", "truncate", "splice"]))
        if op == "flip":
            data[i] ^= 1 << draw(st.integers(0, 7))
        elif op == "insert":
            data[i:i] = draw(st.binary(min_size=1, max_size=8))
        elif op == "delete":
            del data[i : i + draw(st.integers(1, 16))]
        elif op == "truncate":
            del data[i:]
        else:
            other = draw(st.sampled_from(sources)).encode("utf-8")
            j = draw(st.integers(0, len(other)))
            data[i:] = other[j:]
    return bytes(data)


def seeded_mutants(sources: list[str], token: re.Pattern[str], seed: int, count: int):
    """Plain-``random`` mutants for the CLI tests (cheaper to run than hypothesis)."""
    rng = random.Random(seed)
    for _ in range(count):
        toks = token.findall(rng.choice(sources))
        for _ in range(rng.randint(1, 5)):
            if toks:
                i = rng.randrange(len(toks))
                toks[i : i + 1] = rng.choice([[], [toks[i]] * 2, [rng.choice(HOSTILE)]])
        yield "".join(toks).encode("utf-8")


def _need_originals() -> None:
    if not ORIGINAL_DOTS:
        message = f"the original DOT grammars are not under {ORIGINALS}"
        if in_ci():
            pytest.fail(f"{message}; CI=true, so this is a failure, not a skip", pytrace=False)
        pytest.skip(message)


rg_mutants = token_mutants(RG_SOURCES, RG_TOKEN)
dot_mutants = token_mutants(DOT_SOURCES, DOT_TOKEN)
rg_soup = st.text(alphabet="rgulenodkaxsfm{}[]:,->=#*/ \n0123456789.e", max_size=400)
dot_soup = st.text(alphabet='digraphsubLR{}[];,="->\n abcx0123456789./*', max_size=400)


def _both(prop: Callable[[bytes], None]) -> tuple[Callable, Callable]:
    """The same property as a quick default test and a long ``-m fuzz`` one."""

    def quick(data: bytes) -> None:
        prop(data)

    def long(data: bytes) -> None:
        prop(data, timed=True)  # type: ignore[call-arg]

    return quick, long


check_rg_quick, check_rg_long = _both(check_rg)
check_dot_quick, check_dot_long = _both(check_dot)

# ---------------------------------------------------------------------------------------------
# the default (quick) run
# ---------------------------------------------------------------------------------------------


@QUICK
@given(rg_mutants)
def test_rg_token_mutants(data: bytes) -> None:
    check_rg_quick(data)


@QUICK
@given(byte_mutants(RG_SOURCES))
def test_rg_byte_mutants(data: bytes) -> None:
    check_rg_quick(data)


@QUICK
@given(st.binary(max_size=500) | rg_soup.map(str.encode))
def test_rg_random_bytes_and_soup(data: bytes) -> None:
    check_rg_quick(data)


@QUICK
@given(dot_mutants)
def test_dot_token_mutants(data: bytes) -> None:
    _need_originals()
    check_dot_quick(data)


@QUICK
@given(byte_mutants(DOT_SOURCES))
def test_dot_byte_mutants(data: bytes) -> None:
    _need_originals()
    check_dot_quick(data)


@QUICK
@given(st.binary(max_size=500) | dot_soup.map(str.encode))
def test_dot_random_bytes_and_soup(data: bytes) -> None:
    check_dot_quick(data)


def test_every_hostile_piece_alone_and_in_a_grammar() -> None:
    for piece in HOSTILE:
        check_rg(piece.encode())
        check_dot(piece.encode())
        check_rg(RG_SOURCES[0].replace("max_steps 40", piece, 1).encode())
        check_dot(DOT_SOURCES[0].replace("subgraph R", piece + " subgraph R", 1).encode())


def _cli_ok(args: list[str], data: bytes, tmp_path: Path, suffix: str) -> None:
    from rgdsl.cli.main import main

    path = tmp_path / f"fuzz{suffix}"
    path.write_bytes(data)
    result = CliRunner().invoke(main, [*args, str(path)])
    assert result.exit_code in (0, 1), (result.exit_code, result.output[-2000:], data[:200])
    assert result.exception is None or isinstance(result.exception, SystemExit), result.output
    assert "Traceback" not in result.output
    errors = [line for line in result.output.splitlines() if "error[" in line]
    located = re.compile(rf"^({re.escape(str(path))}:\d+:\d+: )?error\[RG\d{{3}}\]")
    for line in errors:
        assert located.match(line) or "-->" in line, line


@pytest.mark.parametrize("seed", range(3))
def test_cli_check_and_import_dot_on_mutants(seed: int, tmp_path: Path) -> None:
    for data in seeded_mutants(RG_SOURCES, RG_TOKEN, seed, 3):
        _cli_ok(["check"], data, tmp_path, ".rg")
    for data in seeded_mutants(DOT_SOURCES, DOT_TOKEN, seed, 3):
        _cli_ok(["import-dot"], data, tmp_path, ".dot")


# ---------------------------------------------------------------------------------------------
# the long run (-m fuzz; RGDSL_FUZZ_EXAMPLES sets the examples per property)
# ---------------------------------------------------------------------------------------------


@pytest.mark.fuzz
@FUZZ
@given(rg_mutants | byte_mutants(RG_SOURCES) | st.binary(max_size=2000) | rg_soup.map(str.encode))
def test_fuzz_rg(data: bytes) -> None:
    check_rg_long(data)


@pytest.mark.fuzz
@FUZZ
@given(
    dot_mutants | byte_mutants(DOT_SOURCES) | st.binary(max_size=2000) | dot_soup.map(str.encode)
)
def test_fuzz_dot(data: bytes) -> None:
    _need_originals()
    check_dot_long(data)


@pytest.mark.fuzz
def test_fuzz_cli(tmp_path: Path) -> None:
    count = max(1, int(LONG or 1000) // 20)
    for data in seeded_mutants(RG_SOURCES, RG_TOKEN, 1000, count):
        _cli_ok(["check"], data, tmp_path, ".rg")
    for data in seeded_mutants(DOT_SOURCES, DOT_TOKEN, 1000, count):
        _cli_ok(["import-dot"], data, tmp_path, ".dot")
