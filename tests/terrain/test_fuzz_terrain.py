"""Mutation fuzzing of terrain files: the shipped files, hostile edits, only located errors.

Each input is a shipped terrain with one to three line edits: a value replaced by a hostile
one (NaN, infinity, 1e308, a huge count, a string, deep nesting, an empty list), a line
dropped or duplicated, a section header inserted, or a byte flipped. Parsing must either give
a terrain MuJoCo accepts, or raise :class:`TerrainError` whose first diagnostic names the file
and a line; never a traceback.

The default run is bounded; ``pytest -m fuzz tests/terrain`` runs ``RGDSL_FUZZ_EXAMPLES``
(default 3000) inputs and prints the counts.
"""

from __future__ import annotations

import os
import re
import time
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rgdsl.diag import TerrainError
from rgdsl.mjcf.terrain import add_terrain
from rgdsl.terrain import parse_terrain

TERRAINS = Path(__file__).resolve().parents[2] / "terrains"
FILES = sorted((p.stem, p.read_text()) for p in TERRAINS.glob("*.toml"))
VALUE = re.compile(r"^(\s*[A-Za-z0-9_]+\s*=\s*)(.*)$")

HOSTILE = [
    "nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "0",
    "-1",
    "0.0",
    "100000000",
    "9" * 30,
    '"abc"',
    "true",
    "[]",
    "[nan, 0.0, 1.0]",
    "[0.0, 0.0, 0.0]",
    "[1.0]",
    "[1e9, 1e9, 1e9]",
    "[" * 200 + "]" * 200,
    "{ x = 1 }",
    "1000000000",
    "33",
]
HEADERS = ["[control]", "[[box]]", "[ridges]", "[gaps]", "[steps]", "[slalom]", "[hills]"]


@st.composite
def mutated(draw: st.DrawFn) -> str:
    _, text = draw(st.sampled_from(FILES))
    lines = text.splitlines()
    for _ in range(draw(st.integers(1, 3))):
        at = draw(st.integers(0, len(lines) - 1))
        kind = draw(st.sampled_from(["value", "value", "value", "drop", "dup", "header"]))
        match = VALUE.match(lines[at])
        if kind == "value" and match:
            lines[at] = match.group(1) + draw(st.sampled_from(HOSTILE))
        elif kind == "drop":
            del lines[at]
        elif kind == "dup":
            lines.insert(at, lines[at])
        elif kind == "header":
            lines.insert(at, draw(st.sampled_from(HEADERS)))
        if not lines:
            lines = [""]
    out = "\n".join(lines) + "\n"
    if draw(st.integers(0, 9)) == 0:
        at = draw(st.integers(0, len(out) - 1))
        out = out[:at] + chr(ord(out[at]) ^ draw(st.integers(1, 127))) + out[at + 1 :]
    return out


class Tally:
    def __init__(self) -> None:
        self.inputs = self.accepted = self.tracebacks = self.unlocated = 0
        self.slowest = (0.0, "")

    def report(self) -> str:
        return (
            f"terrain fuzz: {self.inputs} inputs, {self.accepted} accepted, {self.tracebacks} "
            f"tracebacks, {self.unlocated} errors without a location, slowest "
            f"{self.slowest[0] * 1000:.0f} ms ({len(self.slowest[1])} chars)"
        )


def _compile(terrain: object) -> None:
    import mujoco

    spec = mujoco.MjSpec()
    add_terrain(spec, terrain)  # type: ignore[arg-type]
    spec.compile()


def _try(text: str, tally: Tally) -> None:
    tally.inputs += 1
    start = time.perf_counter()
    try:
        try:
            terrain = parse_terrain(text, path="fuzzed.toml")
        except TerrainError as err:
            diag = err.diagnostics[0] if err.diagnostics else None
            if diag is None or diag.span is None or diag.span.path != "fuzzed.toml":
                tally.unlocated += 1
                raise AssertionError(f"an error without a location: {err}") from None
            return
        tally.accepted += 1
        _compile(terrain)
    except AssertionError:
        raise
    except Exception:
        tally.tracebacks += 1
        raise
    finally:
        elapsed = time.perf_counter() - start
        if elapsed > tally.slowest[0]:
            tally.slowest = (elapsed, text)


def _run(examples: int) -> Tally:
    tally = Tally()

    @settings(
        max_examples=examples,
        deadline=None,
        suppress_health_check=[HealthCheck.too_slow],
        database=None,
    )
    @given(mutated())
    def fuzz(text: str) -> None:
        _try(text, tally)

    try:
        fuzz()
    finally:
        print(tally.report())
    return tally


def test_mutated_terrain_files_give_clean_located_errors() -> None:
    tally = _run(150)
    assert tally.tracebacks == 0 and tally.unlocated == 0


@pytest.mark.fuzz
def test_long_fuzz_of_terrain_files() -> None:
    tally = _run(int(os.environ.get("RGDSL_FUZZ_EXAMPLES", "3000")))
    assert tally.tracebacks == 0 and tally.unlocated == 0
