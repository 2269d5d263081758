"""A throw-away installed distribution: a ``*.dist-info`` folder and its modules on sys.path.

``importlib.metadata`` finds entry points by scanning sys.path for ``*.dist-info`` folders,
so a folder holding one (and the modules it names) is, to rgdsl, an installed plug-in
package: the tests exercise the same discovery a ``pip install`` would feed.
"""

from __future__ import annotations

import sys
import textwrap
from pathlib import Path

import pytest


def install(
    root: Path,
    monkeypatch: pytest.MonkeyPatch,
    entry_points: dict[str, dict[str, str]],
    modules: dict[str, str],
    *,
    name: str = "rgdsl_test_plugin",
) -> Path:
    """Put distribution ``name`` with ``entry_points`` ({group: {name: value}}) and
    ``modules`` ({module name: source}) on sys.path for this test; its folder."""
    site = root / f"site-{name}"
    info = site / f"{name}-0.1.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {name}\nVersion: 0.1\n")
    lines = []
    for group, eps in entry_points.items():
        lines.append(f"[{group}]")
        lines += [f"{ep} = {value}" for ep, value in eps.items()]
        lines.append("")
    (info / "entry_points.txt").write_text("\n".join(lines))
    for module, source in modules.items():
        (site / f"{module}.py").write_text(textwrap.dedent(source))
    monkeypatch.syspath_prepend(str(site))
    for module in modules:  # a module of the same name from another test must not linger
        monkeypatch.delitem(sys.modules, module, raising=False)
    return site
