"""Searches on a real two-node Ray cluster (the session's ``ray_cluster`` fixture)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from faulty import grammar_and_package_file

from rgdsl.search.executors import get_executor


def test_shipped_grammars_are_found_beside_a_folder_named_rgdsl(tmp_path: Path) -> None:
    (tmp_path / "rgdsl").mkdir()  # empty: `import rgdsl` finds a namespace package here first
    code = (
        "import sys; sys.path.insert(0, '')\n"
        "import rgdsl; assert rgdsl.__file__ is None\n"
        "from rgdsl.lang import load_grammar\n"
        "print(load_grammar('standard').name)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, check=True
    )
    assert out.stdout.strip() == "standard"


def test_ray_workers_find_shipped_grammars_from_a_folder_holding_rgdsl(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, on_ray_cluster
) -> None:
    from rgdsl.lang import load_grammar

    (tmp_path / "rgdsl").mkdir()
    monkeypatch.chdir(tmp_path)  # Ray puts the driver's working directory first on sys.path
    pool = get_executor("ray")(2)
    try:
        seen = [pool.submit(grammar_and_package_file, "standard") for _ in range(2)]
        assert [f.result(timeout=120) for f in seen] == [(load_grammar("standard").name, None)] * 2
    finally:
        pool.shutdown()
