"""Diagnostic rendering details: carets, tabs, escaping, and output without a source."""

from __future__ import annotations

from rgdsl.diag import Diagnostic, Severity, Span
from rgdsl.diag.render import FileReport, render_github, render_human


def test_caret_underlines_the_span_under_tabs() -> None:
    d = Diagnostic("RG201", Severity.ERROR, "unknown", Span("f.rg", 2, 3, 2, 6), help="h")
    out = render_human([d], {"f.rg": "rg 1\n\t\tabc x\n"})
    lines = out.splitlines()
    assert lines[0] == "error[RG201]: unknown"
    assert lines[1] == "  --> f.rg:2:3"
    assert lines[3] == "2 |         abc x"
    assert lines[4] == "  |         ^^^"
    assert lines[5] == "  = help: h"


def test_diagnostic_without_source_or_span_still_renders() -> None:
    d = Diagnostic("RG118", Severity.ERROR, "cannot read", None)
    assert render_human([d]) == "error[RG118]: cannot read\n"


def test_github_escapes_message_and_properties() -> None:
    d = Diagnostic("RG100", Severity.NOTE, "50% done\nnext", Span("a,b:c.rg", 1, 2))
    line = render_github([FileReport("a,b:c.rg", [d])])
    assert line == "::notice file=a%2Cb%3Ac.rg,line=1,col=2,title=RG100::50%25 done%0Anext\n"


def _errors(path: str, count: int) -> list[Diagnostic]:
    return [
        Diagnostic("RG204", Severity.ERROR, "needs a unit", Span(path, i + 1, 1, i + 1, 5))
        for i in range(count)
    ]


def test_human_output_splits_each_source_once_not_once_per_diagnostic(monkeypatch) -> None:
    """Splitting per diagnostic made a 2 MiB file with 75,000 errors take minutes."""
    from rgdsl.diag import render

    calls: list[int] = []
    real = render._source_lines

    def counting(text: str) -> list[str]:
        calls.append(len(text))
        return real(text)

    monkeypatch.setattr(render, "_source_lines", counting)
    a = "".join(f"line {i}\n" for i in range(500))
    b = "".join(f"other {i}\n" for i in range(300))
    out = render_human(
        [
            FileReport("a.rg", _errors("a.rg", 500), text=a),
            FileReport("b.rg", _errors("b.rg", 300), text=b),
        ]
    )
    assert out.count("error[RG204]") == 800
    assert calls == [len(a), len(b)]
    calls.clear()
    render_human(_errors("a.rg", 500), {"a.rg": a})
    assert calls == [len(a)]


def test_a_long_line_is_shown_as_a_window_around_the_span() -> None:
    line = "x" * 1_000_000 + " bad " + "y" * 1_000_000
    col = 1_000_002
    d = Diagnostic("RG201", Severity.ERROR, "unknown", Span("f.rg", 1, col, 1, col + 3))
    out = render_human([d], {"f.rg": line}).splitlines()
    source, caret = out[3], out[4]
    assert len(source) < 200
    assert source.startswith("1 | ...x") and source.endswith("y...")
    assert source[caret.index("^") : caret.index("^") + 3] == "bad"
    assert caret.count("^") == 3
