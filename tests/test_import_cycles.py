"""No two modules of rgdsl import each other, directly or round a longer loop.

Checked statically from every import statement, those inside functions and under
``TYPE_CHECKING`` included: a lazy import hides a cycle from the interpreter, not from the
reader, who still cannot understand one module without the other. A package's ``__init__``
importing its own submodules is no cycle; a submodule importing *from* its package's
``__init__`` is one when that ``__init__`` imports it back.
"""

from __future__ import annotations

import ast
from pathlib import Path

import networkx as nx

REPO = Path(__file__).resolve().parents[1]
#: package -> its folder (``rgdsl.cli`` is installed from ``cli/``, pyproject's package-dir)
PACKAGES = {"rgdsl": REPO / "rgdsl", "rgdsl.cli": REPO / "cli"}


def _modules() -> dict[str, Path]:
    out = {}
    for package, folder in PACKAGES.items():
        for f in folder.rglob("*.py"):
            parts = (*package.split("."), *f.relative_to(folder).with_suffix("").parts)
            out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = f
    return out


def _imported(name: str, path: Path, modules: dict[str, Path]) -> set[str]:
    """The rgdsl modules ``name`` imports (``from P import m`` counts as importing ``P.m``
    when that is a module, else as importing ``P``)."""
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            out.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")[: len(package.split(".")) - node.level + 1]
                source = ".".join([*base, *([node.module] if node.module else [])])
            else:
                source = node.module or ""
            for alias in node.names:
                sub = f"{source}.{alias.name}"
                out.add(sub if sub in modules else source)
    return {m for m in out if m in modules and m != name}


def import_graph() -> nx.DiGraph:
    modules = _modules()
    graph = nx.DiGraph()
    graph.add_nodes_from(modules)
    for name, path in modules.items():
        graph.add_edges_from((name, dep) for dep in _imported(name, path, modules))
    return graph


def test_the_graph_sees_the_library() -> None:
    """The check looks at real edges (a broken walker would find no cycle in an empty graph)."""
    graph = import_graph()
    assert graph.has_edge("rgdsl.lang.compile", "rgdsl.derive.analysis")
    assert graph.has_edge("rgdsl.lang.lower", "rgdsl.lang.lower_rule")
    assert graph.has_edge("rgdsl.terrain.format", "rgdsl.terrain.generators")


def test_a_lazy_import_back_is_a_cycle() -> None:
    graph = import_graph()
    graph.add_edge("rgdsl.lang.lower_rule", "rgdsl.lang.lower")  # as it was before
    assert any(len(c) > 1 for c in nx.strongly_connected_components(graph))


def test_no_module_of_rgdsl_is_in_an_import_cycle() -> None:
    cycles = [
        sorted(component)
        for component in nx.strongly_connected_components(import_graph())
        if len(component) > 1
    ]
    assert not cycles, cycles
