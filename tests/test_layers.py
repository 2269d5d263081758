"""The pipeline's import direction: a lower stage never imports a higher one.

text → grammar → design → robot → MJCF → evaluation → search; ``app`` (the composition layer)
may import every stage and no stage imports it; ``cli`` sits on top of both and nothing imports
it. Checked statically from each module's import statements, so the test is cheap and
catches a shortcut the moment it is written.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / "rgdsl"

#: package -> packages it must never import
FORBIDDEN: dict[str, set[str]] = {
    "diag": {
        "lang",
        "derive",
        "robot",
        "terrain",
        "mjcf",
        "control",
        "exec",
        "search",
        "store",
        "cli",
    },
    # the shared vector types (Vec3, Quat, Rgba): below every stage, as the diagnostics are
    "vectors": {
        "diag",
        "lang",
        "derive",
        "robot",
        "terrain",
        "mjcf",
        "control",
        "exec",
        "search",
        "store",
        "cli",
    },
    "derive": {"lang", "robot", "terrain", "mjcf", "control", "exec", "search", "store", "cli"},
    "lang": {"robot", "terrain", "mjcf", "control", "exec", "search", "store", "cli"},
    "robot": {"lang", "mjcf", "control", "exec", "search", "store", "cli"},
    "terrain": {"derive", "lang", "robot", "mjcf", "control", "exec", "search", "store", "cli"},
    "mjcf": {"lang", "control", "exec", "search", "store", "cli"},
    "control": {"lang", "derive", "robot", "terrain", "mjcf", "exec", "search", "store", "cli"},
    "exec": {"search", "store", "cli"},
    "search": {"exec", "mjcf", "control", "cli"},
    "store": {"exec", "mjcf", "control", "search", "cli"},
    # the language server: a top layer beside the CLI, on the front end only
    "lsp": {"robot", "terrain", "mjcf", "control", "exec", "search", "store", "cli"},
    # the composition layer: every stage below it, nothing above it
    "app": {"cli", "lsp"},
    # the report: a top layer over the composition layer, reading stores and drawing them
    "report": {"cli", "lsp"},
    # Pareto analysis: reads stores and draws designs; the report may use it, so not app
    "pareto": {"cli", "lsp", "app", "report", "exec", "control"},
}


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text())
    names: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
    return {n.split(".")[1] for n in names if n.startswith("rgdsl.") and n.count(".") >= 1}


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_package_respects_the_pipeline_direction(package: str) -> None:
    base = ROOT / package
    files = (
        [base.with_suffix(".py")]
        if base.with_suffix(".py").exists()
        else sorted(base.rglob("*.py"))
    )
    offenders = {
        f"{f.relative_to(ROOT.parent)} imports rgdsl.{dep}"
        for f in files
        for dep in _imports(f) & FORBIDDEN[package]
    }
    assert not offenders, sorted(offenders)


def test_no_stage_imports_the_application_layer() -> None:
    """``rgdsl.app`` composes the stages; a stage that imported it would run in a circle.
    Only the report, which sits on top like the CLI, may use it (its ranking)."""
    offenders = {
        str(f.relative_to(ROOT.parent))
        for f in ROOT.rglob("*.py")
        if not {"app", "report"} & set(f.relative_to(ROOT).parts) and "app" in _imports(f)
    }
    assert not offenders, sorted(offenders)


def test_nothing_but_the_cli_imports_the_report() -> None:
    """``rgdsl.report`` draws what the stages made; a stage that imported it would loop."""
    offenders = {
        str(f.relative_to(ROOT.parent))
        for f in ROOT.rglob("*.py")
        if "report" not in f.relative_to(ROOT).parts and "report" in _imports(f)
    }
    assert not offenders, sorted(offenders)


def test_the_search_command_runs_the_search_job_of_the_application_layer() -> None:
    """The CLI holds no search logic of its own: it builds its job with ``rgdsl.app``."""
    cli = ROOT.parent / "cli" / "cmd_search.py"
    assert "app" in _imports(cli) and "store" not in _imports(cli)


def test_nothing_in_the_library_imports_the_language_server() -> None:
    offenders = {
        str(f.relative_to(ROOT.parent))
        for f in ROOT.rglob("*.py")
        if "lsp" not in f.relative_to(ROOT).parts and "lsp" in _imports(f)
    }
    assert not offenders, sorted(offenders)


def test_mujoco_and_torch_stay_out_of_the_front_end() -> None:
    for package in ("lang", "derive", "lsp"):
        for f in (ROOT / package).rglob("*.py"):
            text = f.read_text()
            assert "import mujoco" not in text and "import torch" not in text, f
