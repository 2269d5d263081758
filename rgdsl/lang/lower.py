"""Syntax tree → compiled :class:`~rgdsl.derive.grammar.Grammar`, collecting every error.

Lowering resolves names (symbols, component types, rule-local node names), converts values to
SI (:mod:`rgdsl.lang.values`) and builds the frozen rule records of :mod:`rgdsl.derive.rule`.
It never stops at the first problem: each bad declaration or statement adds a diagnostic and
is skipped, and the grammar is returned only when no error was found.

Canonical form (shared with the DOT importer, so both give ``==`` grammars)
--------------------------------------------------------------------------
- ``symbols``: in :func:`~rgdsl.derive.grammar.canonical_symbols` order (nonterminal nodes,
  nonterminal edges, terminal nodes, terminal edges, each sorted by name).
- LHS nodes in order of first appearance in the ``lhs`` block (edge endpoints included);
  RHS nodes: kept nodes first, in LHS order, then created nodes in order of first appearance
  in the ``rhs`` block. Edge indices refer to those orders; edges keep statement order.
- ``n: SYMBOL`` on the right gives ``NodeLabel(SYMBOL)`` (a terminal symbol: default
  attributes); ``n: TYPE`` the type's full label; a bare ``n`` leaves a kept node's label
  (``None``); ``n { ... }`` without a target sets ``RhsNode.overrides``.
- ``a -> b: T mirrored`` is two consecutive edges, the second with ``mirror=True``; an edge
  without a target is the anonymous connector ``EdgeLabel(None)``.
- All numbers are floats in SI units; a rotation by 0 has the default axis ``(0, 0, 1)``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from rgdsl.derive.grammar import ComponentType, Grammar, canonical_symbols
from rgdsl.derive.rule import Rule
from rgdsl.diag import Diagnostic, Span
from rgdsl.lang import ast
from rgdsl.lang.lower_env import LowerEnv
from rgdsl.lang.lower_rule import lower_refine, lower_rule_block

__all__ = [
    "DEFAULT_MAX_STEPS",
    "LANGUAGE_VERSIONS",
    "MAX_STEPS_LIMIT",
    "LowerResult",
    "lower",
    "resolve_types",
]

DEFAULT_MAX_STEPS = 40
#: The largest ``max_steps`` a grammar may declare (RG127). The paper derives 40 steps; the
#: limit bounds the work a derivation or a count is allowed to plan for.
MAX_STEPS_LIMIT = 10_000
LANGUAGE_VERSIONS = ("1",)


@dataclass
class LowerResult:
    """What lowering produced: the grammar (``None`` on error) and what the analyses need."""

    grammar: Grammar | None
    diagnostics: list[Diagnostic]
    used_symbols: set[str] = field(default_factory=set)
    used_types: set[str] = field(default_factory=set)
    symbol_spans: dict[str, Span | None] = field(default_factory=dict)
    type_spans: dict[str, Span | None] = field(default_factory=dict)


def _shown(text: str, limit: int = 24) -> str:
    """``text`` as quoted in a message: a 5,000-digit number is not repeated in full."""
    return text if len(text) <= limit else f"{text[: limit - 8]}...{text[-5:]} ({len(text)} chars)"


def _value_span(span: Span | None, text: str) -> Span | None:
    """The span of the last token ``text`` of a statement spanning ``span`` (for the caret)."""
    if span is None or span.end_line is None or span.end_column is None:
        return span
    start = span.end_column - len(text)
    if start < 1:
        return span
    return Span(span.path, span.end_line, start, span.end_line, span.end_column)


def _header(env: LowerEnv) -> tuple[str | None, str | None, int, str]:
    """Name, start symbol, step limit and language version from the header statements."""
    items = env.module.items
    version = "1"
    pragmas = [i for i in items if isinstance(i, ast.Pragma)]
    if not pragmas:
        env.error(
            "RG120",
            "missing version pragma: a .rg file starts with `rg 1`",
            items[0].span if items else Span(env.path, 1, 1),
            "add `rg 1` as the first line",
        )
    else:
        first = pragmas[0]
        if items[0] is not first:
            env.error(
                "RG121",
                "the version pragma must be the first statement of the file",
                first.span,
                "move `rg 1` to the top",
            )
        for extra in pragmas[1:]:
            env.error("RG125", "the version pragma is given twice", extra.span)
        if first.version not in LANGUAGE_VERSIONS:
            env.error(
                "RG122",
                f"unsupported language version '{_shown(first.version)}'",
                first.span,
                f"this rgdsl reads version {', '.join(LANGUAGE_VERSIONS)}",
            )
        version = first.version
    name = _single(env, items, ast.GrammarDecl, "grammar", "RG123", "`grammar NAME`")
    start = _single(env, items, ast.StartDecl, "start", "RG124", "`start SYMBOL`")
    steps = _single(env, items, ast.MaxStepsDecl, "max_steps", None, "")
    max_steps = DEFAULT_MAX_STEPS
    if isinstance(steps, ast.MaxStepsDecl):
        text = steps.text
        where = _value_span(steps.span, text)
        digits = text
        if not digits.isdigit() or not digits.strip("0"):
            env.error(
                "RG126",
                f"max_steps must be a positive whole number, not {_shown(text)}",
                where,
                "e.g. `max_steps 40`",
            )
        elif len(digits.lstrip("0")) > len(str(MAX_STEPS_LIMIT)) or int(digits) > (MAX_STEPS_LIMIT):
            # the length test comes first: int() of thousands of digits is refused by Python
            env.error(
                "RG127",
                f"max_steps {_shown(text)} is above the limit of {MAX_STEPS_LIMIT} steps",
                where,
                f"use at most `max_steps {MAX_STEPS_LIMIT}` (the paper's grammars use 40)",
            )
        else:
            max_steps = int(digits)
    return (
        name.name.text if isinstance(name, ast.GrammarDecl) else None,
        start.symbol.text if isinstance(start, ast.StartDecl) else None,
        max_steps,
        version,
    )


def _single(
    env: LowerEnv, items: tuple[ast.Item, ...], cls: type, word: str, code: str | None, form: str
) -> ast.Item | None:
    found = [i for i in items if isinstance(i, cls)]
    if not found:
        if code is not None:
            env.error(code, f"missing {form} statement", Span(env.path, 1, 1), f"add {form}")
        return None
    for extra in found[1:]:
        env.error(
            "RG125",
            f"'{word}' is given twice",
            extra.span,
            f"first given at {found[0].span}" if found[0].span else None,
        )
    return found[0]


def lower(module: ast.Module, *, path: str = "<string>", text: str | None = None) -> LowerResult:
    """Compile a parsed module; the grammar is ``None`` when any error was found.

    Parameters
    ----------
    module:
        The syntax tree from :func:`rgdsl.lang.parse.parse_text`.
    path, text:
        Recorded on the grammar (``source_path``/``source_text``) for messages and provenance.
    """
    env = LowerEnv(module, path)
    name, start, max_steps, version = _header(env)
    env.declare()
    for type_name in env.type_decls:
        env.component(type_name)
    start_decl = next((i for i in module.items if isinstance(i, ast.StartDecl)), None)
    env.start_symbol(start, start_decl)
    rules: list[Rule] = []
    seen: set[str] = set()
    ok = True
    for item in module.items:
        if isinstance(item, ast.RuleBlock):
            rule = lower_rule_block(env, item)
        elif isinstance(item, ast.RuleRefine):
            rule = lower_refine(env, item)
        else:
            continue
        if rule is None:
            ok = False
        elif rule.name not in seen:
            seen.add(rule.name)
            rules.append(rule)
    result = LowerResult(
        None,
        env.diags,
        used_symbols=env.used_symbols,
        used_types=env.used_types,
        symbol_spans={s.name: s.span for s in env.symbols.values()},
        type_spans={t: d.name.span for t, d in env.type_decls.items()},
    )
    if not ok or any(d.is_error for d in env.diags) or name is None or start is None:
        return result
    result.grammar = Grammar(
        name=name,
        start=start,
        max_steps=max_steps,
        symbols=canonical_symbols(list(env.symbols.values())),
        rules=tuple(rules),
        types=tuple(t for t in env.types.values() if t is not None),
        version=version,
        source_path=path,
        source_text=text,
    )
    return result


def resolve_types(module: ast.Module, *, path: str = "<string>") -> dict[str, ComponentType | None]:
    """Every component type of ``module`` resolved through its ``from`` chain (``None`` for a
    type that has errors), even when other parts of the file do not compile.

    Editors need a type's effective attributes while the rest of the grammar is broken, which
    :func:`lower` cannot give since it returns no grammar then.
    """
    env = LowerEnv(module, path)
    env.declare()
    return {name: env.component(name) for name in env.type_decls}
