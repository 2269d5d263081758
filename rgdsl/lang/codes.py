"""Every diagnostic code the ``.rg`` front end emits, with its severity and a one-line summary.

The table feeds SARIF's ``tool.driver.rules`` and is checked against ``docs/diagnostics.md``
by the tests, so a code cannot be emitted without being documented. Codes are stable: a code
is never reused for another meaning. RG150–RG169 belong to the DOT importer.
"""

from __future__ import annotations

from rgdsl.diag import Severity

__all__ = ["CODES", "summary"]

E, W, N = Severity.ERROR, Severity.WARNING, Severity.NOTE

#: code -> (severity, summary)
CODES: dict[str, tuple[Severity, str]] = {
    "RG100": (E, "syntax error: unexpected token"),
    "RG101": (E, "unexpected character"),
    "RG102": (E, "unexpected end of input: a statement is unfinished"),
    "RG103": (E, "missing ',' between attributes"),
    "RG104": (E, "missing ':' after an attribute name"),
    "RG105": (E, "a rule block needs `lhs { }` then `rhs { }`"),
    "RG106": (E, "missing attribute value"),
    "RG107": (E, "expected '{' or ':' after a rule name"),
    "RG108": (E, "a keyword used as a name"),
    "RG109": (E, "missing '}'"),
    "RG110": (E, "the file is not UTF-8 text"),
    "RG111": (E, "the file is too large"),
    "RG112": (N, "too many syntax errors; the rest are not reported"),
    "RG113": (E, "malformed refinement (`rule NAME: SYMBOL => TARGET`)"),
    "RG114": (E, "edge modifiers out of order"),
    "RG115": (E, "missing ',' between symbol names"),
    "RG116": (E, "malformed rotation (`ANGLE about [x, y, z]`)"),
    "RG117": (E, "expected a number"),
    "RG118": (E, "the file cannot be read"),
    "RG120": (E, "missing version pragma `rg 1`"),
    "RG121": (E, "the version pragma is not the first statement"),
    "RG122": (E, "unsupported language version"),
    "RG123": (E, "missing `grammar NAME`"),
    "RG124": (E, "missing `start SYMBOL`"),
    "RG125": (E, "a header statement is given twice"),
    "RG126": (E, "max_steps is not a positive whole number"),
    "RG127": (E, "max_steps is above the limit"),
    "RG201": (E, "unknown symbol or type"),
    "RG202": (E, "unknown attribute"),
    "RG203": (E, "value of the wrong type"),
    "RG204": (E, "dimensional value without a unit"),
    "RG205": (E, "unit of the wrong dimension (or a unit on a plain number)"),
    "RG206": (E, "unknown unit"),
    "RG207": (E, "name declared twice"),
    "RG208": (E, "attribute given twice"),
    "RG209": (E, "a component type's symbol is missing, ambiguous or not terminal"),
    "RG210": (E, "bad base type (`from`): unknown, other kind, or a cycle"),
    "RG212": (E, "the start symbol is not a nonterminal node symbol"),
    "RG213": (E, "a name of the wrong kind (node vs edge, link vs joint)"),
    "RG214": (E, "value out of range"),
    "RG215": (E, "a component type used in a pattern"),
    "RG216": (E, "an empty or inverted joint range"),
    "RG302": (E, "a node described twice on one side of a rule"),
    "RG303": (E, "attributes or `mirrored` on the left-hand side"),
    "RG304": (E, "a created node without a symbol or type"),
    "RG305": (E, "a preserved edge (`as NAME`) with a type, attributes or `mirrored`"),
    "RG306": (E, "`as NAME` on the right without a left-hand edge of that name"),
    "RG307": (E, "an edge name used twice on one side"),
    "RG308": (E, "empty left-hand side"),
    "RG310": (E, "attributes without a terminal type to apply to"),
    "RG311": (E, "`mirrored` together with `mirror: true`"),
    "RG314": (W, "a named left-hand edge that no right-hand edge preserves"),
    "RG320": (W, "unproductive nonterminal"),
    "RG321": (W, "symbol unreachable from the start symbol"),
    "RG322": (W, "rule unreachable from the start symbol"),
    "RG323": (W, "rule that can never match"),
    "RG324": (W, "duplicate rule"),
    "RG325": (W, "unused symbol"),
    "RG326": (W, "unused component type"),
    "RG327": (W, "a node with edges from several parents (not a tree)"),
    "RG328": (W, "an edge into a kept node that may already have a parent"),
    "RG329": (W, "a rule that creates a directed cycle"),
    "RG330": (W, "a link whose density the body-mass normalisation rewrites"),
}


def summary(code: str) -> str:
    """One-line description of ``code`` (``"unknown diagnostic code"`` if unlisted)."""
    return CODES.get(code, (E, "unknown diagnostic code"))[1]
