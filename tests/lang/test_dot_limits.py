"""The DOT importer's limits: file size, subgraph nesting, edge expansion, printed size.

Each is refused up front with a located diagnostic that names the limit: never a
``RecursionError``, never an "internal error" about a file that does not exist.
"""

from __future__ import annotations

import re

import pytest
from click.testing import CliRunner

from rgdsl.diag import GrammarError
from rgdsl.lang.dot import (
    MAX_DOT_BYTES,
    MAX_DOT_DEPTH,
    MAX_DOT_EDGES,
    import_dot,
    load_dot,
    read_dot,
)
from rgdsl.lang.dot import importer as dot_import

RULE = 'digraph r { subgraph L { a [require_label="robot"] } subgraph R { a [label="b"] } }\n'
LOCATED = re.compile(r"^\S+\.dot:\d+:\d+: error\[RG1\d\d\]: ", re.M)


def run_cli(*args: str):
    from rgdsl.cli.main import main

    return CliRunner().invoke(main, ["import-dot", *args])


def nested(depth: int) -> str:
    return (
        'digraph r { subgraph L { a [require_label="robot"] } '
        + ("subgraph { " * depth + "x" + " }" * depth)
        + " }\n"
    )


def test_a_file_over_the_size_limit_is_rg111_at_its_start(tmp_path) -> None:
    path = tmp_path / "big.dot"
    path.write_text(RULE + "// " + "x" * MAX_DOT_BYTES + "\n")
    text, [d] = read_dot(path)
    assert text is None and d.code == "RG111"
    assert (d.span.path, d.span.line, d.span.column) == (str(path), 1, 1)
    assert f"{MAX_DOT_BYTES:,}" in d.message
    result = run_cli(str(path))
    assert result.exit_code == 1 and LOCATED.search(result.stderr), result.stderr


def test_text_over_the_size_limit_is_refused_in_process_too() -> None:
    g, [d] = import_dot(RULE + " " * MAX_DOT_BYTES, path="big.dot")
    assert g is None and d.code == "RG111"


@pytest.mark.parametrize("depth", [MAX_DOT_DEPTH + 1, 5_000])
def test_deep_subgraph_nesting_is_rg168_not_a_recursion_error(depth: int) -> None:
    g, diags = import_dot(nested(depth), path="deep.dot")
    assert g is None
    [d] = [d for d in diags if d.is_error]
    assert d.code == "RG168" and str(MAX_DOT_DEPTH) in d.message
    assert d.span.line == 1 and d.span.column > 1


def test_nesting_at_the_limit_is_not_refused_for_depth() -> None:
    _, diags = import_dot(nested(MAX_DOT_DEPTH - 2), path="ok.dot")
    assert "RG168" not in [d.code for d in diags]


def test_deep_nesting_through_the_cli_is_a_located_error(tmp_path) -> None:
    path = tmp_path / "deep.dot"
    path.write_text(nested(20_000))
    result = run_cli(str(path))
    assert result.exit_code == 1
    assert "deep.dot:1:" in result.stderr and "error[RG168]" in result.stderr
    assert "Traceback" not in result.output


def test_an_edge_statement_making_too_many_edges_is_rg168() -> None:
    side = int(MAX_DOT_EDGES**0.5) + 1
    heads = " ".join(f"b{i}" for i in range(side))
    tails = " ".join(f"c{i}" for i in range(side))
    text = (
        'digraph r { subgraph L { a [require_label="robot"] } '
        f"subgraph R {{ {{{heads}}} -> {{{tails}}} }} }}"
    )
    g, diags = import_dot(text, path="bomb.dot")
    [d] = [d for d in diags if d.is_error]
    assert g is None and d.code == "RG168" and f"{MAX_DOT_EDGES:,}" in d.message


def test_a_printed_grammar_over_the_rg_limit_is_rg168_not_an_internal_error(
    tmp_path, monkeypatch
) -> None:
    path = tmp_path / "g.dot"
    path.write_text(RULE)
    monkeypatch.setattr(dot_import, "MAX_SOURCE_BYTES", 100)
    result = run_cli(str(path))
    assert result.exit_code == 1
    assert f"{path}:1:1: error[RG168]" in result.stderr
    assert "internal error" not in result.output


def test_undecodable_bytes_are_a_located_rg110(tmp_path) -> None:
    path = tmp_path / "latin1.dot"
    path.write_bytes(b'digraph r {\n  a [label="caf\xe9"] }')
    with pytest.raises(GrammarError) as info:
        load_dot(path)
    [d] = info.value.diagnostics
    assert (d.code, d.span.line, d.span.column) == ("RG110", 2, 16)
    result = run_cli(str(path))
    assert result.exit_code == 1 and f"{path}:2:16: error[RG110]" in result.stderr


def test_a_given_start_symbol_that_is_no_label_is_located() -> None:
    g, diags = import_dot(RULE, path="s.dot", start="nope")
    [d] = [d for d in diags if d.is_error]
    assert g is None and d.code == "RG164" and d.span is not None and d.span.path == "s.dot"


def test_an_unclosed_unnamed_digraph_is_described_in_words() -> None:
    _, [d] = import_dot("digraph { subgraph L { a ", path="u.dot")
    assert d.code == "RG150" and "the unnamed digraph is not closed" in d.message
    assert "None" not in d.message


def test_a_huge_value_is_abbreviated_in_the_message() -> None:
    text = 'digraph r { subgraph L { a [require_label="robot"] } subgraph R { a [length=' + (
        "9" * 5000 + "] } }"
    )
    _, diags = import_dot(text, path="v.dot")
    [d] = [d for d in diags if d.is_error]
    assert d.code == "RG160" and len(d.message) < 200


@pytest.mark.parametrize(
    ("piece", "what"),
    [
        ('b [label="rule"]', "node label 'rule'"),
        ('b [label="a b"]', "node label 'a b'"),
        ('b [label="x"] a -> b [label="\x00j"]', "edge label"),
    ],
)
def test_a_name_rg_cannot_hold_is_rg169_at_the_label(piece: str, what: str) -> None:
    """These imported, then failed to print ("cannot print ... as .rg", with no location)."""
    text = RULE.replace('a [label="b"]', f'a [label="b"] {piece} a -> b')
    g, diags = import_dot(text, path="n.dot")
    errors = [d for d in diags if d.is_error]
    assert g is None and errors and {d.code for d in errors} == {"RG169"}
    assert any(what in d.message for d in errors)
    assert all(d.span is not None and d.span.path == "n.dot" for d in errors)


def test_a_grammar_name_rg_cannot_hold_is_rg169() -> None:
    g, diags = import_dot(RULE, path="n.dot", name="my grammar")
    assert g is None and [d.code for d in diags if d.is_error] == ["RG169"]
