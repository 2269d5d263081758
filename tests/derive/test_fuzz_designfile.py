"""Mutation fuzzing of design files: real files, hostile edits, only clean located errors.

Every input is a real design file (the original's FrozenLake design and seeded random designs
of the shipped grammars) with one to three edits: a value anywhere replaced by a hostile one
(wrong type, NaN, infinity, 1e308, a huge integer, deep nesting), a key dropped or added, a
list entry duplicated or dropped, bytes flipped, the text truncated. Loading it, with and
without its grammar, and building its robot must either work or raise the project's own
error, naming the file and a place in it; never a traceback.

The default run tries a bounded number of inputs; ``pytest -m fuzz tests/derive`` runs
``RGDSL_FUZZ_EXAMPLES`` (default 3000) and prints the counts (inputs, tracebacks, errors
without a location, the slowest input).
"""

from __future__ import annotations

import copy
import json
import math
import os
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from derive_fixtures import FROZEN_LAKE
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rgdsl.derive import random_derivation, replay_indices
from rgdsl.derive.derivation import derive
from rgdsl.derive.designfile import design_to_dict, load_design
from rgdsl.diag import RgError
from rgdsl.lang import load_grammar
from rgdsl.robot import build_robot

GRAMMARS = {name: load_grammar(name) for name in ("standard", "wheel", "headtail")}


def _real_files() -> list[tuple[str, str]]:
    g = GRAMMARS["standard"]
    d = replay_indices(g, FROZEN_LAKE)
    files = [("standard", json.dumps(design_to_dict(g, d, derive(g, d.steps)), indent=1))]
    for i, (name, grammar) in enumerate(GRAMMARS.items()):
        d = random_derivation(grammar, np.random.default_rng(i), max_steps=25)
        files.append((name, json.dumps(design_to_dict(grammar, d, derive(grammar, d.steps)))))
    return files


FILES = _real_files()

HOSTILE: list[Any] = [
    None,
    True,
    0,
    -1,
    0.5,
    -0.0,
    1e308,
    -1e308,
    math.nan,
    math.inf,
    -math.inf,
    10**30,
    "",
    "yes",
    "capsule",
    "abc",
    [],
    [1],
    [1.0, 2.0],
    [0.0, 0.0, 0.0],
    [math.nan, 0.0, 1.0],
    ["a", "b", "c"],
    {},
    {"a": 1},
    [[[[[[[[[[[[[[[[[[[[0]]]]]]]]]]]]]]]]]]]],
]

#: Where an error may point: a JSON path, a line, a byte, or the file as a whole.
LOCATIONS = (
    "graph",
    "derivation",
    "grammar",
    "design_hash",
    "complete",
    "format",
    "version",
    "the top level",
    "line ",
    "byte ",
    "nested",
    "larger than",
)


def _paths(value: Any, prefix: tuple = ()) -> list[tuple]:
    out = [prefix]
    if isinstance(value, dict):
        for k, v in value.items():
            out.extend(_paths(v, (*prefix, k)))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            out.extend(_paths(v, (*prefix, i)))
    return out


def _parent(data: Any, path: tuple) -> Any:
    for k in path[:-1]:
        data = data[k]
    return data


@st.composite
def mutated(draw: st.DrawFn) -> tuple[str, bytes]:
    grammar, text = draw(st.sampled_from(FILES))
    data = json.loads(text)
    for _ in range(draw(st.integers(1, 3))):
        paths = [p for p in _paths(data) if p]
        path = draw(st.sampled_from(paths))
        parent = _parent(data, path)
        kind = draw(st.sampled_from(["replace", "replace", "replace", "drop", "add", "dup"]))
        if kind == "replace":
            parent[path[-1]] = copy.deepcopy(draw(st.sampled_from(HOSTILE)))
        elif kind == "drop":
            del parent[path[-1]]
        elif kind == "add" and isinstance(parent, dict):
            key = draw(st.sampled_from(["extra", "mass", "id", "mirror"]))
            parent[key] = copy.deepcopy(draw(st.sampled_from(HOSTILE)))
        elif kind == "dup" and isinstance(parent, list):
            parent.insert(path[-1], copy.deepcopy(parent[path[-1]]))
    raw = json.dumps(data).encode()
    if draw(st.integers(0, 9)) == 0:  # a byte-level edit on top
        at = draw(st.integers(0, len(raw) - 1))
        edit = draw(st.sampled_from(["flip", "truncate", "insert"]))
        if edit == "flip":
            raw = raw[:at] + bytes([raw[at] ^ draw(st.integers(1, 255))]) + raw[at + 1 :]
        elif edit == "truncate":
            raw = raw[:at]
        else:
            raw = raw[:at] + draw(st.sampled_from([b"\xff", b"[", b"{", b"NaN", b'"'])) + raw[at:]
    return grammar, raw


class Tally:
    """Counts of a fuzz run: inputs, tracebacks, unlocated errors, the slowest input."""

    def __init__(self) -> None:
        self.inputs = self.accepted = self.tracebacks = self.unlocated = 0
        self.slowest = (0.0, b"")

    def report(self, what: str) -> str:
        return (
            f"{what}: {self.inputs} inputs, {self.accepted} accepted, {self.tracebacks} "
            f"tracebacks, {self.unlocated} errors without a location, slowest "
            f"{self.slowest[0] * 1000:.0f} ms ({len(self.slowest[1])} bytes)"
        )


def _try(path: Path, grammar: str, raw: bytes, tally: Tally) -> None:
    path.write_bytes(raw)
    start = time.perf_counter()
    tally.inputs += 1
    try:
        for with_grammar in (False, True):
            try:
                design = load_design(path, GRAMMARS[grammar] if with_grammar else None)
            except RgError as err:
                message = str(err)
                if not (message.startswith(f"{path}: ") and any(w in message for w in LOCATIONS)):
                    tally.unlocated += 1
                    raise AssertionError(f"an error without a location: {message}") from None
                continue
            tally.accepted += 1
            try:
                build_robot(design.graph)
            except RgError:
                pass
    except AssertionError:
        raise
    except Exception:
        tally.tracebacks += 1
        raise
    finally:
        elapsed = time.perf_counter() - start
        if elapsed > tally.slowest[0]:
            tally.slowest = (elapsed, raw)


def _run(tmp_path: Path, examples: int) -> Tally:
    tally = Tally()

    @settings(
        max_examples=examples,
        deadline=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
        database=None,
    )
    @given(mutated())
    def fuzz(case: tuple[str, bytes]) -> None:
        _try(tmp_path / "fuzzed.json", *case, tally)

    try:
        fuzz()
    finally:
        print(tally.report("design-file fuzz"))
    return tally


def test_mutated_design_files_give_clean_located_errors(tmp_path: Path) -> None:
    tally = _run(tmp_path, 120)
    assert tally.tracebacks == 0 and tally.unlocated == 0


@pytest.mark.fuzz
def test_long_fuzz_of_design_files(tmp_path: Path) -> None:
    tally = _run(tmp_path, int(os.environ.get("RGDSL_FUZZ_EXAMPLES", "3000")))
    assert tally.tracebacks == 0 and tally.unlocated == 0
