"""Hostile design files: every bad value is refused with the file, the JSON path and a fix.

Each case edits one thing of a real design file (the original's FrozenLake design) and names
the JSON path the error must point at. The graph section is checked before the recorded hash,
so a forger who recomputes ``design_hash`` gets the same errors.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import pytest
from click.testing import CliRunner
from derive_fixtures import FROZEN_LAKE

from rgdsl.derive import canonical_hash, replay_indices
from rgdsl.derive.attr_rules import JOINT_RULES, LINK_RULES
from rgdsl.derive.designfile import graph_from_dict, load_design, save_design
from rgdsl.diag import DesignFileError
from rgdsl.lang import load_grammar

Edit = Callable[[dict], None]


@pytest.fixture(scope="module")
def content(tmp_path_factory: pytest.TempPathFactory) -> dict:
    grammar = load_grammar("standard")
    path = tmp_path_factory.mktemp("design") / "frozen.json"
    return save_design(path, grammar, replay_indices(grammar, FROZEN_LAKE))


def _write(tmp_path: Path, data: dict, *, rehash: bool = False) -> Path:
    if rehash:
        data["design_hash"] = canonical_hash(graph_from_dict(data["graph"]))
    path = tmp_path / "edited.json"
    path.write_text(json.dumps(data))
    return path


def _set(*keys: object, value: object) -> Edit:
    def edit(d: dict) -> None:
        for k in keys[:-1]:
            d = d[k]  # type: ignore[index]
        d[keys[-1]] = value  # type: ignore[index]

    return edit


def _drop_edge(index: int) -> Edit:
    def edit(d: dict) -> None:
        edges = d["graph"]["edges"]
        del edges[index]
        for k, e in enumerate(sorted(edges, key=lambda e: e["key"])):
            e["key"] = k

    return edit


CASES: dict[str, tuple[Edit, str, str]] = {
    "negative density": (
        _set("graph", "nodes", 1, "link", "density", value=-3.0),
        "graph.nodes[1].link.density",
        "at least",
    ),
    "negative kd": (
        _set("graph", "edges", 1, "joint", "kd", value=-0.5),
        "graph.edges[1].joint.kd",
        "cannot be negative",
    ),
    "NaN axis": (
        _set("graph", "edges", 1, "joint", "axis", value=[float("nan"), 0.0, 1.0]),
        "graph.edges[1].joint.axis",
        "finite",
    ),
    "two roots": (_drop_edge(0), "graph.edges", "2 roots"),
    "two parents": (
        _set("graph", "edges", 4, "source", value=1),
        "graph.edges[4].target",
        "second parent",
    ),
    "mirror as a string": (
        _set("graph", "edges", 4, "mirror", value="yes"),
        "graph.edges[4].mirror",
        "true or false",
    ),
    "fractional match": (_set("derivation", 0, "match", value=0.5), "derivation[0].match", "whole"),
    "negative match": (_set("derivation", 0, "match", value=-1), "derivation[0].match", "least 0"),
    "link as a string": (
        _set("graph", "nodes", 1, "link", value="capsule"),
        "graph.nodes[1].link",
        "object",
    ),
    "radius as text": (
        _set("graph", "nodes", 1, "link", "radius", value="abc"),
        "graph.nodes[1].link.radius",
        "takes a number",
    ),
    "one-component axis": (
        _set("graph", "edges", 1, "joint", "axis", value=[1]),
        "graph.edges[1].joint.axis",
        "vector of 3",
    ),
    "one limit": (
        _set("graph", "edges", 1, "joint", "limits", value=[1.0]),
        "graph.edges[1].joint.limits",
        "vector of 2",
    ),
    "colour by name": (
        _set("graph", "nodes", 1, "link", "color", value="red"),
        "graph.nodes[1].link.color",
        "vector of 3",
    ),
    "huge length": (
        _set("graph", "nodes", 1, "link", "length", value=1e308),
        "graph.nodes[1].link.length",
        "within",
    ),
    "infinite rotation": (
        _set("graph", "edges", 0, "joint", "rotation_angle", value=float("inf")),
        "graph.edges[0].joint.rotation_angle",
        "finite",
    ),
    "unknown shape": (
        _set("graph", "nodes", 1, "link", "shape", value="sphere"),
        "graph.nodes[1].link.shape",
        "capsule, cylinder",
    ),
    "missing attribute": (
        lambda d: d["graph"]["nodes"][1]["link"].pop("radius"),
        "graph.nodes[1].link",
        "'radius'",
    ),
    "unknown attribute": (
        _set("graph", "nodes", 1, "link", "mass", value=1.0),
        "graph.nodes[1].link.mass",
        "not a field",
    ),
    "edge to nowhere": (
        _set("graph", "edges", 1, "target", value=99),
        "graph.edges[1].target",
        "nodes are 0..8",
    ),
    "duplicate edge key": (
        _set("graph", "edges", 1, "key", value=0),
        "graph.edges[1].key",
        "each once",
    ),
    "derivation as an object": (_set("derivation", value={}), "derivation", "must be a list"),
    "grammar name as a number": (_set("grammar", "name", value=3), "grammar.name", "string"),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_a_bad_value_is_refused_at_its_json_path(content: dict, tmp_path: Path, case: str) -> None:
    edit, where, says = CASES[case]
    data = json.loads(json.dumps(content))
    edit(data)
    path = _write(tmp_path, data)
    with pytest.raises(DesignFileError) as err:
        load_design(path)
    message = str(err.value)
    assert message.startswith(f"{path}: ") and where in message and says in message


def test_the_checks_are_the_language_rules(content: dict, tmp_path: Path) -> None:
    """Every link and joint field the shared table knows is exactly what a file must hold."""
    node = content["graph"]["nodes"][1]
    edge = content["graph"]["edges"][1]
    assert set(node["link"]) == set(LINK_RULES) and set(edge["joint"]) == set(JOINT_RULES)


def test_a_forged_hash_does_not_get_a_bad_graph_through(content: dict, tmp_path: Path) -> None:
    data = json.loads(json.dumps(content))
    _drop_edge(0)(data)
    with pytest.raises(DesignFileError, match="2 roots"):
        load_design(_write(tmp_path, data, rehash=True))


def test_invalid_utf8_names_the_byte(tmp_path: Path) -> None:
    path = tmp_path / "latin1.json"
    path.write_bytes(b'{"format": "rgdsl-design", "name": "caf\xe9"}')
    with pytest.raises(DesignFileError, match=r"not UTF-8 text \(byte 40, line 1"):
        load_design(path)


def test_deep_nesting_is_refused_without_recursion(tmp_path: Path) -> None:
    for depth in (40, 100_000):
        path = tmp_path / f"deep{depth}.json"
        path.write_text('{"format": "rgdsl-design", "x": ' + "[" * depth + "]" * depth + "}")
        with pytest.raises(DesignFileError, match="nested"):
            load_design(path)


def test_a_number_of_thousands_of_digits_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "digits.json"
    path.write_text('{"format": "rgdsl-design", "version": ' + "9" * 5000 + "}")
    with pytest.raises(DesignFileError, match="not JSON rgdsl can read"):
        load_design(path)


def test_a_file_over_the_size_limit_is_refused_unread(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr("rgdsl.derive.designfile.MAX_DESIGN_FILE_BYTES", 1000)
    path = tmp_path / "big.json"
    path.write_text(" " * 1001)
    with pytest.raises(DesignFileError, match="larger than the limit"):
        load_design(path)


def test_a_design_of_another_grammar_names_both(content: dict, tmp_path: Path) -> None:
    path = _write(tmp_path, json.loads(json.dumps(content)))
    with pytest.raises(DesignFileError, match="derived with grammar 'standard', not 'simple'"):
        load_design(path, load_grammar("simple"))


def test_replay_enforces_the_grammars_max_steps(content: dict, tmp_path: Path) -> None:
    data = json.loads(json.dumps(content))
    data["derivation"] = data["derivation"] + data["derivation"]  # 50 steps > max_steps 40
    path = _write(tmp_path, data)
    with pytest.raises(DesignFileError, match=r"50 steps, more than grammar 'standard' allows"):
        load_design(path, load_grammar("standard"), force=True)


def test_the_cli_prints_the_paragraph_and_exits_1(content: dict, tmp_path: Path) -> None:
    from rgdsl.cli.main import main

    data = json.loads(json.dumps(content))
    CASES["radius as text"][0](data)
    path = _write(tmp_path, data)
    result = CliRunner().invoke(main, ["inspect", str(path)])
    assert result.exit_code == 1
    assert "graph.nodes[1].link.radius takes a number" in result.output
    assert "Traceback" not in result.output


def test_a_graph_over_the_node_limit_is_refused_before_it_is_built(
    content: dict, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr("rgdsl.derive.design_check.MAX_DESIGN_NODES", 5)
    path = _write(tmp_path, json.loads(json.dumps(content)))
    with pytest.raises(
        DesignFileError, match=r"graph.nodes has 9 entries, more than the limit of 5"
    ):
        load_design(path)
