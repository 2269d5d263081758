"""Parsing: the syntax tree, spans, layout-insensitivity, and no traceback on any input."""

from __future__ import annotations

from pathlib import Path

import pytest

from rgdsl.diag import RgSyntaxError
from rgdsl.lang import ast, compile_source, parse_file, parse_string
from rgdsl.lang.compile import compile_bytes
from rgdsl.lang.parse import MAX_SOURCE_BYTES
from rgdsl.lang.syntax import get_parser

STANDARD = Path(__file__).resolve().parents[2] / "grammars" / "standard.rg"


def test_the_parser_is_built_once_per_process() -> None:
    assert get_parser() is get_parser()


def test_standard_parses_into_items_in_source_order() -> None:
    module = parse_file(STANDARD)
    kinds = [type(i).__name__ for i in module.items]
    assert kinds[:4] == ["Pragma", "GrammarDecl", "StartDecl", "MaxStepsDecl"]
    assert sum(isinstance(i, (ast.RuleBlock, ast.RuleRefine)) for i in module.items) == 20


def test_every_node_carries_a_one_based_span() -> None:
    module = parse_string("rg 1\nnode a, b\n", path="x.rg")
    decl = module.items[1]
    assert isinstance(decl, ast.SymbolDecl)
    assert (decl.span.line, decl.span.column) == (2, 1)
    assert (decl.names[1].span.line, decl.names[1].span.column) == (2, 9)
    assert decl.span.path == "x.rg"


def test_layout_and_comments_do_not_change_the_tree() -> None:
    a = parse_string("rg 1\nrule r { lhs { a: b } rhs { a -> c: t mirrored } }")
    b = parse_string("rg 1 # v\n\nrule r {\n lhs {a:b}\n rhs {\n  a->c : t  mirrored # m\n }\n}\n")
    assert a == b


def test_edge_statement_keeps_all_its_parts() -> None:
    module = parse_string("rule r { lhs { } rhs { a -> b: t { offset: 0.5 } mirrored as e } }")
    stmt = module.items[0].rhs.stmts[0]
    assert stmt == ast.EdgeStmt(
        ast.Name("a"),
        ast.Name("b"),
        ast.Name("t"),
        ast.AttrBlock((ast.Attr(ast.Name("offset"), ast.Quantity("0.5")),)),
        True,
        ast.Name("e"),
    )


def test_units_with_operators_are_one_unit() -> None:
    module = parse_string("joint j { torque: 2 N*m } link l { density: 3 kg/m }")
    assert module.items[0].attrs.attrs[0].value.unit == "N*m"
    assert module.items[1].attrs.attrs[0].value.unit == "kg/m"


def test_link_and_joint_are_names_where_a_name_is_expected() -> None:
    module = parse_string("terminal node link\nterminal edge joint\nlink l: link { }")
    assert module.items[0].names[0].text == "link"
    assert module.items[2].symbol.text == "link"


def test_parse_string_raises_with_every_syntax_error() -> None:
    with pytest.raises(RgSyntaxError) as info:
        parse_string("node a b\nrule r: x y\n")
    assert [d.code for d in info.value.diagnostics] == ["RG115", "RG113"]


# ---- robustness: never a traceback ---------------------------------------------------------


@pytest.mark.parametrize(
    "data",
    [
        b"",
        b"\n\n  \t",
        b"# only a comment",
        b"\x00\x01\x02\xff\xfe",
        bytes(range(256)),
        b"\xef\xbb\xbfrg 1",
        "rg 1\ngrammar é\n".encode(),
        b"rule " * 1000,
        b"{" * 5000,
        b"[" * 5000 + b"]" * 5000,
        b"rg 1\nlink a { color: [" + b"1, " * 10000 + b"] }",
        STANDARD.read_bytes()[: len(STANDARD.read_bytes()) // 2],
        STANDARD.read_bytes().replace(b"}", b""),
        STANDARD.read_bytes().replace(b":", b"="),
    ],
    ids=lambda d: repr(d[:16]),
)
def test_hostile_input_gives_diagnostics_not_exceptions(data: bytes) -> None:
    grammar, diags = compile_bytes(data, path="hostile.rg")
    assert grammar is None
    assert diags and all(d.span is None or d.span.line >= 1 for d in diags)


def test_invalid_utf8_is_located() -> None:
    _, diags = compile_bytes(b"rg 1\ngrammar \xff\n", path="bad.rg")
    assert [(d.code, d.span.line, d.span.column) for d in diags] == [("RG110", 2, 9)]


def test_a_10_mb_file_is_refused_quickly() -> None:
    data = STANDARD.read_bytes() * (10 * 1024 * 1024 // len(STANDARD.read_bytes()) + 1)
    assert len(data) > MAX_SOURCE_BYTES
    grammar, diags = compile_bytes(data, path="huge.rg")
    assert grammar is None and [d.code for d in diags] == ["RG111"]


def test_many_errors_are_capped() -> None:
    text = "rg 1\n" + "rule r: a\n" * 200
    _, diags = compile_source(text, path="many.rg")
    assert diags[-1].code == "RG112"
    assert len(diags) == 51
