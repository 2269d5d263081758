"""Terrains: declarative TOML files compiled to static boxes (docs/compatibility.md, "Terrains").

Stages: ``format`` (the file, validated) → ``generators`` (the original's seeded terrains as
boxes) → ``model`` (:class:`Terrain`, :class:`Box`). Turning the boxes into MuJoCo geoms is
the simulation's business: :func:`rgdsl.mjcf.terrain.add_terrain`.

Shipped terrains (``flat``, ``frozen_lake``, ``ridged``, ``gap``, ``stepped``, ``wall``) are
found by name; any path to a ``.toml`` file works too. See ``docs/terrains.md``.
"""

from __future__ import annotations

from pathlib import Path

from rgdsl.diag import ConfigError, TerrainError
from rgdsl.terrain.format import MAX_TERRAIN_BYTES, parse_terrain
from rgdsl.terrain.model import Box, Terrain

__all__ = ["Box", "Terrain", "list_terrains", "load_terrain", "parse_terrain"]


def load_terrain(name_or_path: str | Path) -> Terrain:
    """A shipped terrain by name, or a terrain file by path; raises :class:`TerrainError`."""
    from rgdsl.resources import resolve

    try:
        path = resolve("terrains", name_or_path)
    except ConfigError as err:
        raise TerrainError(str(err)) from err
    try:
        if path.stat().st_size > MAX_TERRAIN_BYTES:
            raise TerrainError(
                f"{path}: the terrain file is larger than the limit of "
                f"{MAX_TERRAIN_BYTES // 1024} KiB; a terrain is a few boxes and generators"
            )
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise TerrainError(f"{path}: cannot read the terrain file: {err}") from err
    return parse_terrain(text, path=str(path), name=path.stem)


def list_terrains() -> list[tuple[str, str]]:
    """(name, description) of every shipped terrain, sorted by name."""
    from rgdsl.resources import list_shipped

    return [(name, load_terrain(name).description) for name in list_shipped("terrains")]
