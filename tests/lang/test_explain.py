"""``rgc explain``: every code has a page, and each page's bad example gives exactly its code."""

from __future__ import annotations

import codecs
import re
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner
from rgdsl.cli.main import main

from rgdsl.diag import TerrainError
from rgdsl.lang.codes import CODES
from rgdsl.lang.compile import compile_bytes, compile_source, read_source
from rgdsl.lang.dot import import_dot
from rgdsl.lang.dot import importer as dot_import
from rgdsl.lang.explain import all_pages, page
from rgdsl.lang.parse import MAX_SOURCE_BYTES, MAX_SYNTAX_ERRORS
from rgdsl.terrain import format as terrain_format

#: the DOT importer's codes, from the table in its docstring (the codes.py table is the
#: front end's; both are every code the language can emit)
DOT_CODES = set(re.findall(r"^(RG1[56]\d)\s+(?:error|warning|note)\b", dot_import.__doc__, re.M))
#: the terrain reader's codes (rgc explain covers every stage's diagnostics)
TERRAIN_CODES = {
    terrain_format.CODE_SYNTAX,
    terrain_format.CODE_UNKNOWN,
    terrain_format.CODE_MISSING,
    terrain_format.CODE_TYPE,
    terrain_format.CODE_VALUE,
}
ALL_CODES = sorted(set(CODES) | DOT_CODES | TERRAIN_CODES)
PAGES = all_pages()
CHECKED = {"rg", "dot", "rg-bytes", "toml"}


def codes_of(lang: str, source: str) -> list[str]:
    if lang == "toml":
        try:
            terrain_format.parse_terrain(source, path="example.toml")
        except TerrainError as err:
            return [d.code for d in err.diagnostics]
        return []
    if lang == "dot":
        return [d.code for d in import_dot(source, path="example.dot")[1]]
    if lang == "rg-bytes":
        data = codecs.escape_decode(source.encode("ascii"))[0]
        return [d.code for d in compile_bytes(data, path="example.rg")[1]]
    return [d.code for d in compile_source(source, path="example.rg")[1]]


def _too_many_syntax_errors() -> list[str]:
    text = "rg 1\ngrammar g\nstart s\n" + "node = a\n" * (MAX_SYNTAX_ERRORS + 5)
    return [d.code for d in compile_source(text)[1]]


def _too_large() -> list[str]:
    data = b"rg 1\n" + b"#" * MAX_SOURCE_BYTES
    return [d.code for d in compile_bytes(data, path="big.rg")[1]]


def _unreadable(tmp: Path) -> list[str]:
    return [d.code for d in read_source(tmp)[1]]  # a directory cannot be read as a file


def _dot_too_deep() -> list[str]:
    from rgdsl.lang.dot.parse import MAX_DOT_DEPTH

    depth = MAX_DOT_DEPTH + 1
    inner = 'subgraph L { a [require_label="s"] }'
    body = "subgraph x { " * depth + inner + " }" * depth
    return [d.code for d in import_dot(f"digraph r {{ {body} subgraph R {{ a }} }}")[1]]


def _dot_too_many_edges() -> list[str]:
    from rgdsl.lang.dot.parse import MAX_DOT_EDGES

    chain = " -> ".join(["a"] * (MAX_DOT_EDGES + 2))
    return [
        d.code
        for d in import_dot(f"digraph r {{ subgraph L {{ a }} subgraph R {{ {chain} }} }}")[1]
    ]


#: codes whose example cannot be a short text: generated here instead
GENERATED = {"RG111", "RG112", "RG118", "RG168"}
_ALSO = re.compile(r"Also reported here: (RG\d{3}(?:, RG\d{3})*)")


@pytest.mark.parametrize("code", ALL_CODES)
def test_every_code_has_a_page(code: str) -> None:
    assert code in PAGES, f"write rgdsl/lang/explanations/{code}.md"
    p = PAGES[code]
    assert p.title and "## Example" in p.text and "## Fix" in p.text


def test_every_page_belongs_to_a_code() -> None:
    assert set(PAGES) <= set(ALL_CODES)


@pytest.mark.parametrize("code", sorted(set(PAGES) - GENERATED))
def test_the_bad_example_produces_exactly_its_code(code: str) -> None:
    examples = [e for e in PAGES[code].examples if e.lang in CHECKED]
    assert examples, f"{code}: no checked example (```rg, ```dot, ```rg-bytes or ```toml)"
    also = _ALSO.search(PAGES[code].text)
    expected = {code, *(also.group(1).split(", ") if also else ())}
    for example in examples:
        assert set(codes_of(example.lang, example.source)) == expected, example.source


def test_the_generated_examples_produce_their_codes(tmp_path: Path) -> None:
    assert set(_too_large()) == {"RG111"}
    many = _too_many_syntax_errors()
    assert many[-1] == "RG112" and many.count("RG112") == 1
    assert set(_unreadable(tmp_path)) == {"RG118"}
    assert "RG168" in _dot_too_deep()
    assert "RG168" in _dot_too_many_edges()


def test_rgc_explain_prints_the_page() -> None:
    result = CliRunner().invoke(main, ["explain", "RG201"])
    assert result.exit_code == 0
    assert result.output.startswith("# RG201: ")
    assert "## Fix" in result.output


def test_a_code_may_be_given_without_its_prefix_or_in_lower_case() -> None:
    assert page("201") == page("rg201") == page("RG201")


def test_an_unknown_code_is_a_usage_error_naming_near_codes() -> None:
    result = CliRunner().invoke(main, ["explain", "RG2O1"])
    assert result.exit_code == 2
    assert "no diagnostic code 'RG2O1'" in result.output and "RG201" in result.output


def test_rgc_explain_list_names_every_code() -> None:
    result = CliRunner().invoke(main, ["explain", "--list"])
    assert result.exit_code == 0
    listed = [line.split()[0] for line in result.output.splitlines()]
    assert listed == sorted(PAGES)


def test_the_pages_are_found_when_installed_as_a_package() -> None:
    # importlib.resources, not a path next to the source: what an installed wheel offers
    out = subprocess.run(
        [sys.executable, "-c", "from rgdsl.lang.explain import page; print(page('RG325').title)"],
        capture_output=True,
        text=True,
        check=True,
    )
    assert out.stdout.strip() == PAGES["RG325"].title
