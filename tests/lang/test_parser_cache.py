"""The parser-table cache lives in a private per-user directory and never loads a foreign file.

lark's default cache is a pickle at a predictable name in the shared temporary directory;
another local user who plants it there runs code in every ``rgc check``. These tests plant
such a pickle (one that would create a marker file when unpickled) and check it is ignored.
"""

from __future__ import annotations

import os
import pickle
import stat
import sys
import tempfile
from pathlib import Path

import pytest

from rgdsl.lang.parser_cache import _cache_file, cache_dir, is_private, open_parser
from rgdsl.lang.syntax import PARSER_OPTIONS

pytestmark = pytest.mark.skipif(not hasattr(os, "getuid"), reason="POSIX user ids only")

SOURCE = "rg 1\ngrammar g\nstart s\nnode s\nterminal node link\nrule r: s => link\n"


class _Planted:
    """Unpickling this creates ``path``: proof that a planted cache file was loaded."""

    def __init__(self, path: str) -> None:
        self.path = path

    def __reduce__(self) -> tuple:
        return (open, (self.path, "w"))


def _target(directory: Path) -> Path:
    from importlib.resources import files

    text = files("rgdsl.lang").joinpath("rg.lark").read_text(encoding="utf-8")
    return _cache_file(directory, text, dict(PARSER_OPTIONS))


def _plant(path: Path, marker: Path, mode: int) -> None:
    path.parent.mkdir(mode=0o700, parents=True, exist_ok=True)
    with open(path, "wb") as f:
        f.write(b"0" * 64 + b"\n")  # lark reads a hash line, then unpickles before checking it
        pickle.dump(_Planted(str(marker)), f)
    os.chmod(path, mode)


def test_the_planted_file_runs_code_when_lark_loads_it(tmp_path: Path) -> None:
    """The attack the other tests defend against is real: lark unpickles a planted file."""
    from lark import Lark

    planted, marker = tmp_path / "planted", tmp_path / "pwned"
    _plant(planted, marker, 0o600)
    Lark.open_from_package("rgdsl.lang", "rg.lark", cache=str(planted), **PARSER_OPTIONS)
    assert marker.exists()


def test_cache_directory_is_created_private(tmp_path: Path) -> None:
    directory = tmp_path / "cache" / "rgdsl"
    parser = open_parser("rgdsl.lang", "rg.lark", directory=directory, **PARSER_OPTIONS)
    assert parser.parse(SOURCE) is not None
    assert stat.S_IMODE(os.stat(directory).st_mode) == 0o700
    [table] = directory.iterdir()
    assert stat.S_IMODE(os.stat(table).st_mode) == 0o600


def test_a_second_process_loads_the_tables_it_cached(tmp_path: Path) -> None:
    directory = tmp_path / "rgdsl"
    open_parser("rgdsl.lang", "rg.lark", directory=directory, **PARSER_OPTIONS)
    [table] = directory.iterdir()
    before = table.stat().st_mtime_ns
    parser = open_parser("rgdsl.lang", "rg.lark", directory=directory, **PARSER_OPTIONS)
    assert parser.parse(SOURCE) is not None
    assert [p.name for p in directory.iterdir()] == [table.name]
    assert table.stat().st_mtime_ns == before  # read, not rewritten


def test_a_group_writable_cache_file_is_not_loaded(tmp_path: Path) -> None:
    directory, marker = tmp_path / "rgdsl", tmp_path / "pwned"
    _plant(_target(directory), marker, 0o666)
    parser = open_parser("rgdsl.lang", "rg.lark", directory=directory, **PARSER_OPTIONS)
    assert parser.parse(SOURCE) is not None
    assert not marker.exists()


def test_a_cache_directory_others_can_write_is_not_used(tmp_path: Path) -> None:
    directory, marker = tmp_path / "rgdsl", tmp_path / "pwned"
    _plant(_target(directory), marker, 0o600)
    os.chmod(directory, 0o777)
    parser = open_parser("rgdsl.lang", "rg.lark", directory=directory, **PARSER_OPTIONS)
    assert parser.parse(SOURCE) is not None
    assert not marker.exists()


def test_a_symlinked_cache_file_is_not_loaded(tmp_path: Path) -> None:
    directory, marker = tmp_path / "rgdsl", tmp_path / "pwned"
    elsewhere = tmp_path / "planted.pickle"
    _plant(elsewhere, marker, 0o600)
    directory.mkdir(mode=0o700)
    _target(directory).symlink_to(elsewhere)
    open_parser("rgdsl.lang", "rg.lark", directory=directory, **PARSER_OPTIONS)
    assert not marker.exists()


def test_a_file_of_another_user_is_not_private(tmp_path: Path) -> None:
    path = tmp_path / "table"
    path.write_bytes(b"")
    os.chmod(path, 0o600)
    st = os.lstat(path)
    assert is_private(st, os.getuid(), directory=False)
    assert not is_private(st, os.getuid() + 1, directory=False)
    assert not is_private(st, os.getuid(), directory=True)


def test_an_unusable_cache_location_still_gives_a_parser(tmp_path: Path) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("not a directory")
    parser = open_parser("rgdsl.lang", "rg.lark", directory=blocker / "rgdsl", **PARSER_OPTIONS)
    assert parser.parse(SOURCE) is not None


def test_the_cache_follows_xdg_cache_home_then_home() -> None:
    assert cache_dir({"XDG_CACHE_HOME": "/x/cache", "HOME": "/h"}) == Path("/x/cache/rgdsl")
    assert cache_dir({"XDG_CACHE_HOME": "relative", "HOME": "/h"}) == Path("/h/.cache/rgdsl")
    assert cache_dir({"HOME": "/h"}) == Path("/h/.cache/rgdsl")
    assert cache_dir({}) is None


def test_nothing_is_cached_in_the_shared_temporary_directory(tmp_path: Path) -> None:
    """A fresh process with a private cache home leaves no lark file in $TMPDIR."""
    import subprocess

    shared = tmp_path / "tmp"
    shared.mkdir()
    env = {**os.environ, "TMPDIR": str(shared), "XDG_CACHE_HOME": str(tmp_path / "home")}
    code = (
        "from rgdsl.lang import compile_source\n"
        "from rgdsl.lang.syntax import get_parser\n"
        f"assert compile_source({SOURCE!r})[0] is not None\n"
        "get_parser()\n"
        "import tempfile; print(tempfile.gettempdir())\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    assert out.stdout.strip() == str(shared)
    assert list(shared.iterdir()) == []
    assert tempfile.gettempdir() != str(shared)  # this process was left alone
