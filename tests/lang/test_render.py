"""Diagnostic rendering details: carets, tabs, escaping, and output without a source."""

from __future__ import annotations

from rgdsl.diag import Diagnostic, Severity, Span
from rgdsl.lang.render import FileReport, render_github, render_human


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
