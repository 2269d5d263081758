"""The terrain file format: declarative TOML, validated with located diagnostics.

A terrain file describes static boxes in MuJoCo's frame (x forward, y left, z up; the ground
top is z = 0 where the robot starts) and, optionally, seeded *generators* that place boxes the
way the original's terrain tasks do (docs/compatibility.md §5). Every random draw comes from
``numpy.random.RandomState(seed)`` in the original's order, so a file with ``seed = 0``
reproduces the original's seed-0 terrains exactly. See ``docs/terrains.md``.

Top-level keys: ``description`` (required), ``friction`` (required; the terrain's component
of the friction *product*), ``seed``, ``name``, ``color``. Sections: ``[control]``
(``horizon``), ``[[box]]`` (any number), and at most one of each generator: ``[ridges]``,
``[gaps]``, ``[steps]``, ``[slalom]``.

:func:`load_terrain` (in ``rgdsl.terrain``) reads a file into a :class:`Terrain`;
:func:`parse_terrain` does the same from text. Problems raise :class:`TerrainError` whose
``diagnostics`` name the file, line, key and the fix.
"""

from __future__ import annotations

import math
import re
import tomllib
from typing import Any

from rgdsl.diag import Diagnostic, Severity, Span, TerrainError
from rgdsl.terrain.generators import GENERATORS, generate_boxes
from rgdsl.terrain.model import DEFAULT_COLOR, Box, Terrain

__all__ = [
    "GENERATORS",
    "MAX_BOXES",
    "MAX_COORDINATE",
    "MAX_HORIZON",
    "MAX_TERRAIN_BYTES",
    "MIN_HALF_EXTENT",
    "SCHEMA",
    "parse_terrain",
]

#: Limits of a terrain file, checked before any box is generated (``docs/terrains.md``).
#: Size of the file itself.
MAX_TERRAIN_BYTES = 1024 * 1024
#: Boxes of one terrain, written and generated together (the shipped ones have at most 42).
MAX_BOXES = 10_000
#: Largest magnitude of any number in metres (centres, extents, generator parameters).
MAX_COORDINATE = 10_000.0
#: Smallest half extent of a box, written or generated; MuJoCo cannot collide a thinner one.
MIN_HALF_EXTENT = 1e-4
#: Largest ``[control] horizon``: the bound of ``MPPIConfig.horizon`` (rgdsl.control.config).
MAX_HORIZON = 1024

# --- schema ---------------------------------------------------------------------------------
# kind: "float" (number), "int", "str", "vec3" (3 numbers), "color" (3 or 4 numbers in [0, 1]),
# "numbers" (list of numbers). A default of ... means required.
REQUIRED = ...

SCHEMA: dict[str, dict[str, tuple[str, Any, str]]] = {
    "": {
        "name": ("str", None, "the terrain's name (defaults to the file name)"),
        "description": ("str", REQUIRED, "a one-line description shown by `rgc terrains`"),
        "friction": ("float", REQUIRED, "the terrain's factor of the friction product (0.5)"),
        "seed": ("int", 0, "seed of every generator's numpy RandomState"),
        "color": ("color", DEFAULT_COLOR, "RGB(A) of boxes without their own color"),
    },
    "control": {
        "horizon": ("int", None, "MPPI horizon hint in control steps (the wall task uses 32)"),
    },
    "box": {
        "name": ("str", REQUIRED, "a unique name (MJCF geom terrain_<name>)"),
        "center": ("vec3", REQUIRED, "centre [x, y, z] in metres"),
        "half_extents": ("vec3", REQUIRED, "half extents [x, y, z] in metres, all positive"),
        "color": ("color", None, "RGB(A) in [0, 1]"),
    },
    "ridges": {
        "count": ("int", REQUIRED, "number of ridges"),
        "x_mean": ("float", REQUIRED, "mean x of ridge 0"),
        "spacing": ("float", REQUIRED, "x step between ridge means"),
        "x_std": ("float", REQUIRED, "std of each ridge's x jitter"),
        "half_extents": ("vec3", REQUIRED, "half extents of every ridge"),
        "top_first": ("float", REQUIRED, "top height of ridge 0"),
        "top_step": ("float", REQUIRED, "top height increase per ridge"),
    },
    "gaps": {
        "x_min": ("float", REQUIRED, "start of the first platform"),
        "x_max": ("float", REQUIRED, "end of the last platform"),
        "count": ("int", REQUIRED, "number of gaps (platforms = count + 1)"),
        "first_center": ("float", REQUIRED, "mean centre x of gap 0"),
        "spacing": ("float", REQUIRED, "x step between gap centres"),
        "center_std": ("float", REQUIRED, "std of each gap centre's jitter"),
        "width_min": ("float", REQUIRED, "width of gap 0"),
        "width_max": ("float", REQUIRED, "width of the last gap (linear in between)"),
        "top_std_step": ("float", REQUIRED, "platform i's top is N(0, i * top_std_step)"),
        "half_height": ("float", REQUIRED, "platform half height"),
        "half_width": ("float", REQUIRED, "platform half width along y"),
    },
    "steps": {
        "x_min": ("float", REQUIRED, "start of the first platform"),
        "x_max": ("float", REQUIRED, "end of the last platform"),
        "count": ("int", REQUIRED, "number of step edges (platforms = count + 1)"),
        "first_edge": ("float", REQUIRED, "mean x of edge 0"),
        "spacing": ("float", REQUIRED, "x step between edge means"),
        "edge_std": ("float", REQUIRED, "std of each edge's jitter"),
        "rise_std_step": (
            "float",
            REQUIRED,
            "after platform i the top moves by N(0, min(i * rise_std_step, rise_std_max))",
        ),
        "rise_std_max": ("float", REQUIRED, "cap of the rise std"),
        "half_height": ("float", REQUIRED, "platform half height"),
        "half_width": ("float", REQUIRED, "platform half width along y"),
    },
    "slalom": {
        "count": ("int", REQUIRED, "number of walls"),
        "first_x": ("float", REQUIRED, "mean x of wall 0"),
        "spacing": ("float", REQUIRED, "x step between wall means"),
        "x_std": ("float", REQUIRED, "std of each wall's x jitter"),
        "y_means": ("numbers", REQUIRED, "mean y of wall i is y_means[i % len(y_means)]"),
        "y_std": ("float", REQUIRED, "std of each wall's y jitter"),
        "half_extents": ("vec3", REQUIRED, "half extents of every wall"),
        "center_z": ("float", REQUIRED, "centre height of every wall"),
    },
}

_ARRAY_TABLES = {"box"}

CODE_SYNTAX = "RG501"
CODE_UNKNOWN = "RG502"
CODE_MISSING = "RG503"
CODE_TYPE = "RG504"
CODE_VALUE = "RG505"


class _Locator:
    """Finds the line of a key in a TOML text (tomllib keeps no positions)."""

    _HEADER = re.compile(r"^\s*(\[\[?)\s*([A-Za-z0-9_.\-\"']+)\s*\]\]?")
    _KEY = re.compile(r"^\s*([A-Za-z0-9_\-]+)\s*=")

    def __init__(self, text: str) -> None:
        self.headers: dict[tuple[str, int], int] = {}
        self.keys: dict[tuple[str, int, str], int] = {}
        table, index = "", 0
        counts: dict[str, int] = {}
        for number, line in enumerate(text.splitlines(), start=1):
            header = self._HEADER.match(line)
            if header:
                table = header.group(2)
                if header.group(1) == "[[":
                    index = counts.get(table, 0)
                    counts[table] = index + 1
                else:
                    index = 0
                self.headers.setdefault((table, index), number)
                continue
            key = self._KEY.match(line)
            if key:
                self.keys.setdefault((table, index, key.group(1)), number)

    def line(self, table: str, index: int, key: str | None) -> int:
        if key is not None and (table, index, key) in self.keys:
            return self.keys[(table, index, key)]
        return self.headers.get((table, index), 1)


class _Checker:
    def __init__(self, text: str, path: str) -> None:
        self.path = path
        self.locator = _Locator(text)
        self.diagnostics: list[Diagnostic] = []

    def error(
        self, code: str, message: str, table: str, index: int, key: str | None, help: str
    ) -> None:
        line = self.locator.line(table, index, key)
        self.diagnostics.append(
            Diagnostic(code, Severity.ERROR, message, Span(self.path, line, 1), help=help)
        )

    def section(self, table: str, index: int, values: dict[str, Any]) -> dict[str, Any]:
        """Validate one table against its schema; returns the values with defaults filled in."""
        schema = SCHEMA[table]
        where = f"[{table}]" if table else "the top level"
        if table in _ARRAY_TABLES:
            where = f"[[{table}]] #{index + 1}"
        out: dict[str, Any] = {}
        for key, value in values.items():
            if key not in schema:
                if table == "" and isinstance(value, dict | list):
                    continue  # sections are checked by the caller
                choices = ", ".join(schema)
                self.error(
                    CODE_UNKNOWN,
                    f"unknown key {key!r} in {where}",
                    table,
                    index,
                    key,
                    f"the keys allowed here are: {choices}",
                )
                continue
            kind, _, doc = schema[key]
            bad = _bad_number(value)
            if bad is not None:
                self.error(
                    CODE_VALUE,
                    f"{_path(table, index, key)} {bad}",
                    table,
                    index,
                    key,
                    f"{key} is {doc}",
                )
                continue
            converted = _convert(kind, value)
            if converted is None:
                self.error(
                    CODE_TYPE,
                    f"{key!r} in {where} must be {_KIND_TEXT[kind]}, got {value!r}",
                    table,
                    index,
                    key,
                    f"{key} is {doc}",
                )
                continue
            out[key] = converted
        for key, (_, default, doc) in schema.items():
            if key in out or key in values:  # present (a wrong type was already reported)
                continue
            if default is REQUIRED:
                self.error(
                    CODE_MISSING,
                    f"missing key {key!r} in {where}",
                    table,
                    index,
                    None,
                    f"add `{key} = ...`: {doc}",
                )
            else:
                out[key] = default
        return out


_KIND_TEXT = {
    "float": "a number",
    "int": "an integer",
    "str": "a string",
    "vec3": "a list of 3 numbers",
    "color": "a list of 3 or 4 numbers in [0, 1]",
    "numbers": "a non-empty list of numbers",
}


def _path(table: str, index: int, key: str | None) -> str:
    """The TOML key path of a value, as messages name it (``box[2].half_extents``)."""
    head = f"{table}[{index}]" if table in _ARRAY_TABLES else table
    if key is None:
        return head or "the top level"
    return f"{head}.{key}" if head else key


def _bad_number(value: Any) -> str | None:
    """Why a number (or a list of numbers) is unusable: not finite, or beyond the limit."""
    items = value if isinstance(value, list) else [value]
    for item in items:
        if isinstance(item, bool) or not isinstance(item, int | float):
            continue
        if not math.isfinite(item):
            return f"must be a finite number, got {item}"
        if abs(item) > MAX_COORDINATE and not isinstance(item, int):
            return f"must lie within ±{MAX_COORDINATE:g}, got {item:g}"
    return None


def _number(value: Any) -> float | None:
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    return float(value)


def _convert(kind: str, value: Any) -> Any:
    """The value as ``kind``, or ``None`` if it has the wrong type."""
    if kind == "float":
        return _number(value)
    if kind == "int":
        return value if isinstance(value, int) and not isinstance(value, bool) else None
    if kind == "str":
        return value if isinstance(value, str) else None
    if not isinstance(value, list):
        return None
    numbers = [_number(v) for v in value]
    if any(n is None for n in numbers):
        return None
    if kind == "vec3":
        return tuple(numbers) if len(numbers) == 3 else None
    if kind == "color":
        if len(numbers) not in (3, 4) or not all(0.0 <= n <= 1.0 for n in numbers):  # type: ignore[operator]
            return None
        return tuple(numbers) if len(numbers) == 4 else (*numbers, 1.0)
    if kind == "numbers":
        return tuple(numbers) if numbers else None
    raise AssertionError(kind)


def parse_terrain(text: str, *, path: str = "<string>", name: str | None = None) -> Terrain:
    """Parse and validate terrain TOML ``text``; raises :class:`TerrainError` on any problem."""
    if len(text) > MAX_TERRAIN_BYTES:
        diag = Diagnostic(
            CODE_VALUE,
            Severity.ERROR,
            f"the terrain file has {len(text)} characters, more than the limit of "
            f"{MAX_TERRAIN_BYTES // 1024} KiB",
            Span(path, 1, 1),
            help="a terrain is a few boxes and generators; use [ridges]/[gaps]/[steps]/[slalom] "
            "for many boxes",
        )
        raise TerrainError(str(diag), [diag])
    try:
        data = tomllib.loads(text)
    except RecursionError:
        diag = Diagnostic(
            CODE_SYNTAX,
            Severity.ERROR,
            "not valid TOML for a terrain: its arrays or tables are nested too deeply",
            Span(path, 1, 1),
            help="terrain values are numbers and lists of numbers; see docs/terrains.md",
        )
        raise TerrainError(str(diag), [diag]) from None
    except tomllib.TOMLDecodeError as err:
        match = re.search(r"line (\d+), column (\d+)", str(err))
        span = Span(path, int(match.group(1)), int(match.group(2))) if match else Span(path, 1, 1)
        diag = Diagnostic(
            CODE_SYNTAX,
            Severity.ERROR,
            f"not valid TOML: {err}",
            span,
            help="see docs/terrains.md for the format",
        )
        raise TerrainError(str(diag), [diag]) from err
    checker = _Checker(text, path)
    top = checker.section("", 0, data)
    sections: dict[str, Any] = {}
    for key, value in data.items():
        if key in SCHEMA[""]:
            continue
        if key in _ARRAY_TABLES:
            if not isinstance(value, list):
                checker.error(
                    CODE_TYPE,
                    f"{key!r} must be an array of tables, written [[{key}]]",
                    "",
                    0,
                    key,
                    f"write each entry as a [[{key}]] section",
                )
                continue
            sections[key] = [checker.section(key, i, v) for i, v in enumerate(value)]
        elif key in SCHEMA and isinstance(value, dict):
            sections[key] = checker.section(key, 0, value)
        else:
            known = ", ".join(f"[{s}]" for s in SCHEMA if s and s not in _ARRAY_TABLES)
            checker.error(
                CODE_UNKNOWN,
                f"unknown section or key {key!r}",
                key if isinstance(value, dict) else "",
                0,
                None if isinstance(value, dict) else key,
                f"top-level keys: {', '.join(SCHEMA[''])}; sections: [[box]], {known}",
            )
    _check_values(checker, top, sections)
    if checker.diagnostics:
        first = checker.diagnostics[0]
        more = len(checker.diagnostics) - 1
        suffix = f" ({more} more problem{'s' if more != 1 else ''})" if more else ""
        raise TerrainError(f"{first}{suffix}", checker.diagnostics)
    terrain_name = top["name"] or name or "terrain"
    boxes = generate_boxes(top, sections)
    _check_boxes(checker, boxes, sections)
    if checker.diagnostics:
        raise TerrainError(str(checker.diagnostics[0]), checker.diagnostics)
    names = [b.name for b in boxes]
    duplicates = sorted({n for n in names if names.count(n) > 1})
    if duplicates:
        diag = Diagnostic(
            CODE_VALUE,
            Severity.ERROR,
            f"box names must be unique; repeated: {', '.join(duplicates)}",
            Span(path, checker.locator.line("box", 0, "name"), 1),
            help="rename the [[box]] entries (generated boxes are ridge0, gap_platform0, ...)",
        )
        raise TerrainError(str(diag), [diag])
    control = sections.get("control", {})
    return Terrain(
        name=terrain_name,
        description=top["description"],
        friction=top["friction"],
        seed=top["seed"],
        boxes=tuple(boxes),
        horizon=control.get("horizon"),
        source=path,
        parameters={"top": top, **sections},
    )


def _check_values(checker: _Checker, top: dict[str, Any], sections: dict[str, Any]) -> None:
    """Range checks that the types alone do not catch."""
    if isinstance(top.get("friction"), float) and top["friction"] < 0:
        checker.error(
            CODE_VALUE, "friction must be non-negative", "", 0, "friction", "use e.g. 0.5"
        )
    if isinstance(top.get("seed"), int) and not 0 <= top["seed"] < 2**32:
        checker.error(
            CODE_VALUE, "seed must be in [0, 2**32)", "", 0, "seed", "numpy's RandomState range"
        )
    horizon = sections.get("control", {}).get("horizon")
    if horizon is not None and not (1 <= horizon <= MAX_HORIZON and horizon % 2 == 0):
        checker.error(
            CODE_VALUE,
            f"control.horizon must be an even number from 2 to {MAX_HORIZON}, got {horizon}",
            "control",
            0,
            "horizon",
            "the MPPI horizon is in control steps (the original uses 16, and 32 on the wall "
            "task); MPPI needs it even",
        )
    _check_counts(checker, sections)
    for index, box in enumerate(sections.get("box", [])):
        half = box.get("half_extents")
        if isinstance(half, tuple) and not all(h >= MIN_HALF_EXTENT for h in half):
            checker.error(
                CODE_VALUE,
                f"box[{index}].half_extents must all be at least {MIN_HALF_EXTENT:g} m",
                "box",
                index,
                "half_extents",
                "a box of half extents [20, 10, 1] is a 40 x 20 x 2 m slab",
            )
    for table in GENERATORS:
        params = sections.get(table)
        if not params:
            continue
        if isinstance(params.get("count"), int) and params["count"] < 0:
            checker.error(
                CODE_VALUE,
                f"{table}.count must be non-negative",
                table,
                0,
                "count",
                "use 0 for none",
            )
        for key, value in params.items():
            if (
                ("std" in key.split("_") or key.startswith("half") or key == "spacing")
                and isinstance(value, int | float)
                and not isinstance(value, bool)
                and value < 0
            ):
                checker.error(
                    CODE_VALUE,
                    f"{table}.{key} must be non-negative, got {value:g}",
                    table,
                    0,
                    key,
                    f"{key} is {SCHEMA[table][key][2]}",
                )
            if (
                key == "half_extents"
                and isinstance(value, tuple)
                and not all(h >= MIN_HALF_EXTENT for h in value)
            ):
                checker.error(
                    CODE_VALUE,
                    f"{table}.half_extents must all be at least {MIN_HALF_EXTENT:g} m",
                    table,
                    0,
                    key,
                    "half extents [0.1, 10, 0.2] make a box 0.2 x 20 x 0.4 m",
                )
        if table in ("gaps", "steps") and all(
            isinstance(params.get(k), float) for k in ("x_min", "x_max")
        ):
            if params["x_min"] >= params["x_max"]:
                checker.error(
                    CODE_VALUE,
                    f"{table}.x_min must be below {table}.x_max",
                    table,
                    0,
                    "x_max",
                    "the platforms fill [x_min, x_max]",
                )


def _check_counts(checker: _Checker, sections: dict[str, Any]) -> None:
    """The number of boxes, known before any is generated."""
    written = len(sections.get("box", []))
    total = written
    for table in GENERATORS:
        count = sections.get(table, {}).get("count")
        if not isinstance(count, int) or count < 0:
            continue
        made = count + 1 if table in ("gaps", "steps") else count
        if made > MAX_BOXES:
            checker.error(
                CODE_VALUE,
                f"{table}.count is {count}, more than the limit of {MAX_BOXES} boxes a "
                f"terrain may have",
                table,
                0,
                "count",
                "the shipped terrains have at most 42 boxes; a robot walks about 10 m in "
                "an episode",
            )
            return
        total += made
    if total > MAX_BOXES:
        checker.error(
            CODE_VALUE,
            f"the terrain would have {total} boxes ({written} written, the rest generated), "
            f"more than the limit of {MAX_BOXES}",
            "",
            0,
            None,
            "use fewer [[box]] entries or smaller generator counts",
        )


def _check_boxes(checker: _Checker, boxes: list[Box], sections: dict[str, Any]) -> None:
    """What only the generated boxes show: degenerate ones, and no ground under the start."""
    stems = {"ridge": "ridges", "gap_platform": "gaps", "step": "steps", "wall": "slalom"}
    written = {b.get("name") for b in sections.get("box", [])}
    for box in boxes:
        if box.name in written:
            continue  # written boxes were checked where they are written
        if min(box.half_extents) < MIN_HALF_EXTENT or max(map(abs, box.center)) > 2 * (
            MAX_COORDINATE
        ):
            table = next(t for stem, t in stems.items() if box.name.startswith(stem))
            checker.error(
                CODE_VALUE,
                f"[{table}] generates box {box.name!r} with half extents "
                f"{', '.join(f'{h:.3g}' for h in box.half_extents)} m at "
                f"{', '.join(f'{c:.3g}' for c in box.center)}: a box needs half extents of "
                f"at least {MIN_HALF_EXTENT:g} m",
                table,
                0,
                None,
                "widen [x_min, x_max] or make the gaps narrower / the spacing larger, so "
                "that every platform has a positive length",
            )
            return
    if not boxes:
        checker.error(
            CODE_VALUE,
            "the terrain has no boxes, so a robot would fall forever",
            "",
            0,
            None,
            'add a floor: [[box]] name = "floor", center = [0, 0, -1], half_extents = [40, 10, 1]',
        )
        return
    if not any(
        abs(b.center[0]) <= b.half_extents[0]
        and abs(b.center[1]) <= b.half_extents[1]
        and b.center[2] - b.half_extents[2] < 0.0
        for b in boxes
    ):
        checker.error(
            CODE_VALUE,
            "no box lies under the robot's start (x = 0, y = 0, below z = 0), so it would fall "
            "forever",
            "",
            0,
            None,
            "add a floor whose top is at z = 0 under x = 0, e.g. center = [0, 0, -1], "
            "half_extents = [40, 10, 1]",
        )
