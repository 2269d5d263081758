"""The search evaluator's identity (``rgdsl.app.evaluator``): what makes stored results
reusable, and a terrain that cannot be read is an error, never an empty hash."""

from __future__ import annotations

import hashlib
from pathlib import Path

import pytest

from rgdsl.app.evaluator import SimEvaluator, terrain_hash
from rgdsl.diag import ConfigError
from rgdsl.resources import resolve


def test_the_terrain_hash_is_the_digest_of_the_terrain_files_bytes() -> None:
    data = resolve("terrains", "flat").read_bytes()
    assert terrain_hash("flat") == hashlib.sha256(data).hexdigest()


def test_an_edited_terrain_file_has_another_hash(tmp_path: Path) -> None:
    path = tmp_path / "mine.toml"
    path.write_bytes(resolve("terrains", "flat").read_bytes())
    before = terrain_hash(str(path))
    path.write_bytes(path.read_bytes() + b"\n# edited\n")
    assert terrain_hash(str(path)) != before


def test_an_unreadable_terrain_is_an_error_naming_the_file(tmp_path: Path) -> None:
    folder = tmp_path / "not-a-file.toml"
    folder.mkdir()  # exists, so it resolves, but has no bytes to read
    with pytest.raises(ConfigError, match=r"not-a-file\.toml.*cannot read"):
        terrain_hash(str(folder))


def test_a_missing_terrain_is_an_error_not_an_empty_hash(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="no such file"):
        terrain_hash(str(tmp_path / "gone.toml"))


def test_threads_are_no_part_of_the_identity() -> None:
    one = SimEvaluator("flat", "tiny", nthread=1).identity()
    assert SimEvaluator("flat", "tiny", nthread=4).identity() == one


def test_an_override_is_part_of_the_identity() -> None:
    plain = SimEvaluator("flat", "tiny").identity()
    assert SimEvaluator("flat", "tiny", {"samples": "8"}).identity() != plain
