"""Friendly syntax errors: lark exceptions → :class:`~rgdsl.diag.Diagnostic` with a stable code.

The :data:`SYNTAX_ERRORS` catalogue pairs each message with malformed examples. lark's
``UnexpectedInput.match_examples`` re-parses the examples and picks the entry whose parser
state matches the real error's (the technique lark uses for its own grammar language). The
examples double as tests: ``tests/lang/test_syntax_errors.py`` checks that each one produces
its own code. Errors outside the catalogue get a generic message listing the expected tokens
by their user-facing spelling (never lark's internal terminal names).
"""

from __future__ import annotations

from dataclasses import dataclass

from lark import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken

from rgdsl.diag import Diagnostic, Severity, Span
from rgdsl.lang.syntax import get_parser, keyword_terminals, keywords

__all__ = ["SYNTAX_ERRORS", "SyntaxErrorEntry", "describe_syntax_error", "token_description"]


@dataclass(frozen=True)
class SyntaxErrorEntry:
    code: str
    message: str
    help: str
    examples: tuple[str, ...]


SYNTAX_ERRORS: tuple[SyntaxErrorEntry, ...] = (
    SyntaxErrorEntry(
        "RG103",
        "missing ',' between attributes",
        "separate attributes with commas: `{ length: 0.1 m, radius: 0.02 m }`",
        (
            "link a { length: 1 m radius: 1 m }",
            "link a { friction: 1 radius: 1 m }",
            "link a { shape: capsule base: true }",
            "link a { base: true shape: capsule }",
            "link a { color: [1, 0, 0] base: true }",
            "joint j { rotation: 90 deg about [0, 1, 0] axis: [1, 0, 0] }",
        ),
    ),
    SyntaxErrorEntry(
        "RG104",
        "expected ':' after the attribute name",
        "attributes are written `name: value`",
        ("link a { length 1 m }", "link a { radius }", "link a { shape capsule }"),
    ),
    SyntaxErrorEntry(
        "RG105",
        "a rule block holds an `lhs { ... }` block followed by an `rhs { ... }` block",
        "write `rule NAME { lhs { PATTERN } rhs { REPLACEMENT } }`",
        (
            "rule r { rhs { a } }",
            "rule r { a: b }",
            "rule r { lhs { a: b } }",
            "rule r { lhs { a: b } lhs { a } }",
            "rule r { lhs { a: b } rhs { a } rhs { } }",
        ),
    ),
    SyntaxErrorEntry(
        "RG106",
        "missing value after ':'",
        "give the attribute a value, e.g. `length: 0.1 m` or `axis: [1, 0, 0]`",
        ("link a { length: }", "link a { length: , radius: 1 m }"),
    ),
    SyntaxErrorEntry(
        "RG107",
        "expected '{' or ':' after the rule name",
        "a rule is `rule NAME { lhs { ... } rhs { ... } }` or `rule NAME: SYMBOL => TARGET`",
        ("rule r lhs { }", "rule r -> x", "rule r"),
    ),
    SyntaxErrorEntry(
        "RG109",
        "missing '}'",
        "every '{' needs a matching '}'",
        (
            "link a { length: 1 m",
            "rule r { lhs { a: b } rhs { a: b }",
            "rule r { lhs { a: b } rhs { a: b",
            "rule r { lhs { a: b",
        ),
    ),
    SyntaxErrorEntry(
        "RG113",
        "a refinement is written `rule NAME: SYMBOL => TARGET`",
        "use `=>` between the symbol and its target, e.g. `rule r: body => body_segment`",
        ("rule r: a b", "rule r: a -> b", "rule r: a =>", "rule r: a"),
    ),
    SyntaxErrorEntry(
        "RG114",
        "edge modifiers come in the order `: TYPE { ... } mirrored as NAME`",
        "write e.g. `a -> b: mount_joint mirrored`",
        (
            "rule r { lhs { a: b } rhs { a -> c mirrored: t } }",
            "rule r { lhs { a: b } rhs { a -> c as e: t } }",
            "rule r { lhs { a: b } rhs { a -> c mirrored { } } }",
        ),
    ),
    SyntaxErrorEntry(
        "RG115",
        "missing ',' between symbol names",
        "declare several symbols as `node a, b, c`",
        ("node a b", "edge a b", "terminal node a b", "node a, b c"),
    ),
    SyntaxErrorEntry(
        "RG116",
        "a rotation is written `ANGLE about [x, y, z]`",
        "e.g. `rotation: 90 deg about [0, 1, 0]`",
        ("joint j { rotation: 90 deg [0, 1, 0] }", "joint j { rotation: 90 deg about }"),
    ),
    SyntaxErrorEntry(
        "RG117",
        "expected a number",
        "e.g. `rg 1` or `max_steps 40`",
        ("max_steps x", "rg x", "max_steps", "rg"),
    ),
)

_CATALOGUE = {e.code: e for e in SYNTAX_ERRORS}

_FRIENDLY = {
    "NAME": "a name",
    "NUMBER": "a number",
    "COLON": "':'",
    "COMMA": "','",
    "LBRACE": "'{'",
    "RBRACE": "'}'",
    "LBRACKET": "'['",
    "RBRACKET": "']'",
    "ARROW": "'->'",
    "REFINE": "'=>'",
    "SLASH": "'/'",
    "STAR": "'*'",
    "$END": "end of file",
}

_CHAR_HELP = {
    "=": "attributes are written `name: value`, with a colon",
    ";": "statements need no ';': put them on separate lines",
    '"': "there are no strings in .rg: write names bare",
    "'": "there are no strings in .rg: write names bare",
    "(": "vectors are written in square brackets: `[x, y, z]`",
    "-": "edges are written `a -> b`; negative numbers as `-0.5`",
    ".": "numbers are written `0.5` or `.5`",
}


def token_description(type_: str) -> str:
    """User-facing spelling of a terminal name (``'rule'``, ``a name``, ``'{'``...)."""
    if type_ in _FRIENDLY:
        return _FRIENDLY[type_]
    words = keyword_terminals()
    if type_ in words:
        return f"'{words[type_]}'"
    return type_.lower()


def _expected(names: set[str] | frozenset[str] | None) -> str:
    shown = sorted({token_description(n) for n in names or () if not n.startswith("__")})
    if not shown:
        return ""
    if len(shown) > 8:
        shown = [*shown[:8], "..."]
    return "expected " + ", ".join(shown)


_EXAMPLE_ERRORS: dict[str, UnexpectedInput] = {}


def _parse_example(text: str) -> object:
    """Parse a catalogue example, remembering its (deterministic) error: classification
    then costs no parsing after the first time."""
    err = _EXAMPLE_ERRORS.get(text)
    if err is not None:
        raise err.with_traceback(None)
    try:
        return get_parser().parse(text)
    except UnexpectedInput as e:
        _EXAMPLE_ERRORS[text] = e
        raise


def classify(err: UnexpectedInput) -> str | None:
    """The catalogue code whose examples fail in the same parser state as ``err``."""
    if not isinstance(err, (UnexpectedToken, UnexpectedEOF)):
        return None
    try:
        return err.match_examples(
            _parse_example,
            {e.code: list(e.examples) for e in SYNTAX_ERRORS},
            use_accepts=True,
        )
    except Exception:  # pragma: no cover - a broken catalogue must not hide the real error
        return None


@dataclass(frozen=True)
class _Place:
    """Where a syntax error is reported: in the whole file, for a chunk at line0:col0."""

    path: str
    line: int
    col: int
    line0: int
    col0: int
    at_end: bool
    cut_by: str | None

    def span(self, width: int | None = None) -> Span:
        if width is None:
            return Span(self.path, self.line, self.col)
        return Span(self.path, self.line, self.col, self.line, self.col + width)


def describe_syntax_error(
    err: UnexpectedInput,
    text: str,
    *,
    path: str,
    line0: int = 1,
    col0: int = 1,
    cut_by: str | None = None,
) -> Diagnostic:
    """A diagnostic for ``err``, raised while parsing ``text`` (a chunk starting at line0:col0).

    ``cut_by`` is the keyword that starts the next chunk, when there is one: an error at the
    chunk's end is then reported at that keyword, as an unfinished statement. The steps: place
    the error in the file, then the first description that fits: an unexpected character, a
    keyword where a name was due at a cut, a catalogued mistake, an unfinished statement, an
    unexpected token.
    """
    place = _place(err, text, path, line0, col0, cut_by)
    if isinstance(err, UnexpectedCharacters):
        return _unexpected_character(err, place)
    expects = set(getattr(err, "accepts", None) or getattr(err, "expected", None) or ())
    expected = _expected(expects)
    if place.at_end and cut_by and expects == {"NAME"} and cut_by in keywords():
        return _keyword_as_name(cut_by, place.span(len(cut_by)))
    code = classify(err)
    if code is not None:
        return _catalogued(code, err, text, place, expected)
    if place.at_end:
        return _unfinished(place, expected)
    return _unexpected_token(err, place, expects, expected)


def _place(
    err: UnexpectedInput, text: str, path: str, line0: int, col0: int, cut_by: str | None
) -> _Place:
    """The error's position in the whole file; lark's end-of-input errors go to the end."""
    at_end = isinstance(err, UnexpectedEOF) or (
        isinstance(err, UnexpectedToken) and err.token.type == "$END"
    )
    if at_end or err.line is None or err.line < 1:
        line, col = _end_position(text)
    else:
        line, col = err.line, err.column
    if line == 1:
        col += col0 - 1
    line += line0 - 1
    return _Place(path, line, col, line0, col0, at_end, cut_by)


def _token_span(err: UnexpectedInput, place: _Place) -> Span:
    """The offending token's first line, or the bare position at the end of input."""
    token = getattr(err, "token", None)
    if token is not None and not place.at_end and str(token):
        return place.span(len(str(token).split("\n")[0]))
    return place.span()


def _unexpected_character(err: UnexpectedCharacters, place: _Place) -> Diagnostic:
    """RG101, with a hint for the characters people type out of habit (``=``, ``;``, quotes)."""
    char = err.char
    shown = repr(char) if char.isprintable() else f"U+{ord(char):04X}"
    return Diagnostic(
        "RG101",
        Severity.ERROR,
        f"unexpected character {shown}",
        place.span(1),
        help=_CHAR_HELP.get(char, _expected(err.allowed) or None),
    )


def _keyword_as_name(word: str, span: Span) -> Diagnostic:
    """RG108: a reserved word where a name is due."""
    return Diagnostic(
        "RG108",
        Severity.ERROR,
        f"'{word}' is a keyword and cannot be used as a name",
        span,
        help=f"choose another name, e.g. '{word}_'",
    )


def _catalogued(
    code: str, err: UnexpectedInput, text: str, place: _Place, expected: str
) -> Diagnostic:
    """A mistake of the catalogue (the parser state of one of its examples), with notes."""
    entry = _CATALOGUE[code]
    notes = [expected] if expected else []
    if code == "RG109":
        # "expected '{', '}', a name" at the next block's keyword hid which brace was open
        opened = _unclosed_note(text, place)
        if opened is not None:
            notes = [opened]
    if place.at_end and place.cut_by:
        notes.append(
            f"the statement is cut short by '{place.cut_by}'; it starts at line {place.line0}"
        )
    return Diagnostic(
        code,
        Severity.ERROR,
        entry.message,
        _token_span(err, place),
        help=entry.help,
        notes=tuple(notes),
    )


def _unclosed_note(text: str, place: _Place) -> str | None:
    """Which brace is still open where the chunk ends (RG109), in file coordinates."""
    local_line = place.line - place.line0 + 1
    local_col = place.col - (place.col0 - 1 if local_line == 1 else 0)
    opened = _unclosed_brace(text, _offset(text, local_line, local_col))
    if opened is None:
        return None
    o_line, o_col, opener = opened
    o_line += place.line0 - 1
    if o_line == place.line0:
        o_col += place.col0 - 1
    what = f"'{opener} {{'" if opener else "'{'"
    return (
        f"the {what} opened at line {o_line}, column {o_col} is not closed before "
        f"this; add '}}' where that block ends"
    )


def _unfinished(place: _Place, expected: str) -> Diagnostic:
    """RG102: the input (or the chunk, cut by the next statement's keyword) ends too early."""
    message = (
        f"unexpected '{place.cut_by}': the statement before it (from line {place.line0}) is "
        "unfinished"
        if place.cut_by
        else "unexpected end of file: the last statement is unfinished"
    )
    return Diagnostic("RG102", Severity.ERROR, message, place.span(), help=expected or None)


def _unexpected_token(
    err: UnexpectedInput, place: _Place, expects: set[str], expected: str
) -> Diagnostic:
    """RG108 for a keyword where a name is due, else RG100 naming the token."""
    tok = err.token  # type: ignore[attr-defined]
    end = place.span(len(str(tok)))
    if tok.type in keyword_terminals() and "NAME" in expects:
        return _keyword_as_name(str(tok), end)
    return Diagnostic(
        "RG100",
        Severity.ERROR,
        f"unexpected {token_description(tok.type).removeprefix('a ')} '{tok}'"
        if tok.type in ("NAME", "NUMBER")
        else f"unexpected {token_description(tok.type)}",
        end,
        help=expected or None,
    )


def _end_position(text: str) -> tuple[int, int]:
    """(line, column) of the end of ``text`` (where the next chunk, if any, begins)."""
    offset = len(text)
    line = text.count("\n", 0, offset) + 1
    return line, offset - (text.rfind("\n", 0, offset) + 1) + 1


def _offset(text: str, line: int, col: int) -> int:
    """The offset in ``text`` of 1-based ``line``:``col`` (clamped to the text)."""
    start = 0
    for _ in range(line - 1):
        nl = text.find("\n", start)
        if nl < 0:
            return len(text)
        start = nl + 1
    return min(start + col - 1, len(text))


def _unclosed_brace(text: str, end: int) -> tuple[int, int, str] | None:
    """(line, column, word before it) of the innermost '{' still open at ``end``.

    Comments (``#`` to the end of the line) and quoted strings are skipped, so a brace in them
    does not count.
    """
    stack: list[int] = []
    i = 0
    while i < end:
        ch = text[i]
        if ch == "#":
            nl = text.find("\n", i)
            i = end if nl < 0 else nl
        elif ch == '"':
            close = text.find('"', i + 1)
            i = end if close < 0 else close
        elif ch == "{":
            stack.append(i)
        elif ch == "}" and stack:
            stack.pop()
        i += 1
    if not stack:
        return None
    at = stack[-1]
    line = text.count("\n", 0, at) + 1
    col = at - (text.rfind("\n", 0, at) + 1) + 1
    words = text[:at].split()
    return line, col, words[-1] if words and words[-1].isidentifier() else ""
