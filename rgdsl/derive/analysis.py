"""Static analyses of a compiled grammar: what can never happen, and what cannot build a robot.

They live beside :class:`~rgdsl.derive.grammar.Grammar` rather than in the ``.rg`` front end
because they need nothing but the compiled grammar: a ``.rg`` file (:mod:`rgdsl.lang.compile`)
and an imported DOT file (:mod:`rgdsl.lang.dot.importer`) get the same findings. The front end
may pass what only it knows (the names a file declares and uses, and where).

The grammar is treated like a context-free grammar over its nonterminal symbols (almost every
RoboGrammar rule rewrites one nonterminal node or edge, plus context), in the style of Bison's
``reduce.c``. Terms:

productive
    A nonterminal is productive when some rule that requires it on its left-hand side is
    productive; a rule is productive when every nonterminal it leaves in the graph (created or
    retyped labels, kept nodes and preserved edges still carrying a required symbol, anonymous
    connectors) is productive. Terminals are productive. Least fixpoint. Anonymous connector
    edges count as one pseudo-symbol, consumed by rules that delete an edge pattern without a
    symbol (``end_limb``).
reachable
    From the start symbol: a rule is reachable when every symbol its left-hand side requires is
    reachable; what it produces then becomes reachable. Least fixpoint.

Findings (codes in ``docs/diagnostics.md``): RG320 unproductive nonterminal, RG321 unreachable
symbol, RG322 unreachable rule, RG323 rule that can never match, RG324 duplicate rule,
RG325 unused symbol, RG326 unused type, and the tree-building findings RG327 (a node gets
edges from two different parents), RG328 (an edge into a kept node whose own parent edge the
rule does not consume) and RG329 (a rule creates a directed cycle); RG330 warns of a link
the body-mass normalisation will rewrite (radius 0.045 m, but not the original's body
segment). All are warnings: the original accepts such rules (its builder, like rgdsl's,
unfolds a DAG by duplicating shared subtrees), so an
imported grammar still compiles; ``rgc check --strict`` fails on them.

The robot builder unfolds the design graph into a kinematic tree, one copy of a node per edge
path into it. A mirrored pair (parallel edges from one parent) is the intended use of that; a
node with edges from two *different* parents gets duplicated under both, and a cycle cannot be
unfolded at all.
"""

from __future__ import annotations

import math
from dataclasses import replace

from rgdsl.derive.attrs import LinkAttrs, is_body_radius
from rgdsl.derive.grammar import Grammar
from rgdsl.derive.rule import Rule
from rgdsl.diag import Diagnostic, Severity, Span

__all__ = ["CONNECTOR", "analyse", "consumed", "produced", "required"]

#: Pseudo-symbol for anonymous connector edges (``EdgeLabel(None)``).
CONNECTOR = "<connector>"


def _warn(code: str, message: str, span: Span | None, help: str | None = None) -> Diagnostic:
    return Diagnostic(code, Severity.WARNING, message, span, help=help)


def required(rule: Rule) -> set[str]:
    """Symbols the left-hand side requires (nodes and edges with a symbol)."""
    out = {n.symbol for n in rule.lhs_nodes if n.symbol is not None}
    out |= {e.symbol for e in rule.lhs_edges if e.symbol is not None}
    return out


def consumed(rule: Rule) -> set[str]:
    """Symbols the rule can remove: required ones, plus connectors for symbol-less deletions."""
    out = required(rule)
    preserved = {e.name for e in rule.rhs_edges if e.name is not None}
    if any(e.symbol is None and e.name not in preserved for e in rule.lhs_edges):
        out.add(CONNECTOR)
    return out


def produced(rule: Rule) -> set[str]:
    """Symbols present in the graph after the rule, among those it touches."""
    out: set[str] = set()
    for n in rule.rhs_nodes:
        if n.label is not None:
            out.add(n.label.symbol)
        elif n.lhs_index is not None:
            sym = rule.lhs_nodes[n.lhs_index].symbol
            if sym is not None:
                out.add(sym)
    names = {e.name: e for e in rule.lhs_edges if e.name is not None}
    for e in rule.rhs_edges:
        if e.label is not None:
            out.add(e.label.symbol if e.label.symbol is not None else CONNECTOR)
        elif e.name in names and names[e.name].symbol is not None:
            out.add(names[e.name].symbol)  # type: ignore[arg-type]
    return out


def _productive(grammar: Grammar) -> set[str]:
    """Least fixpoint: a rule whose products are all productive makes what it consumes so.

    Worklist form (each rule waits on a count of its unproductive products), linear in the
    grammar's size; repeated passes over all rules were quadratic in the number of rules.
    """
    good = {s.name for s in grammar.symbols if s.terminal}
    consumes = [consumed(rule) for rule in grammar.rules]
    waiting: list[int] = []
    by_product: dict[str, list[int]] = {}
    for i, rule in enumerate(grammar.rules):
        missing = produced(rule) - good
        waiting.append(len(missing))
        for sym in missing:
            by_product.setdefault(sym, []).append(i)
    ready = [i for i, count in enumerate(waiting) if count == 0]
    while ready:
        for sym in consumes[ready.pop()] - good:
            good.add(sym)
            for j in by_product.get(sym, ()):
                waiting[j] -= 1
                if waiting[j] == 0:
                    ready.append(j)
    return good


def _reachable(grammar: Grammar) -> tuple[set[str], set[int]]:
    """Least fixpoint: a rule whose requirements are all reachable makes its products so.

    Worklist form, linear in the grammar's size (see :func:`_productive`).
    """
    symbols = {grammar.start}
    rules: set[int] = set()
    produces = [produced(rule) for rule in grammar.rules]
    waiting: list[int] = []
    by_requirement: dict[str, list[int]] = {}
    for i, rule in enumerate(grammar.rules):
        missing = required(rule) - symbols
        waiting.append(len(missing))
        for sym in missing:
            by_requirement.setdefault(sym, []).append(i)
    ready = [i for i, count in enumerate(waiting) if count == 0]
    while ready:
        i = ready.pop()
        rules.add(i)
        for sym in produces[i] - symbols:
            symbols.add(sym)
            for j in by_requirement.get(sym, ()):
                waiting[j] -= 1
                if waiting[j] == 0:
                    ready.append(j)
    return symbols, rules


def _has_cycle(succ: dict[int, set[int]]) -> bool:
    """Does the directed graph ``succ`` have a cycle? (Iterative DFS: a rule may have a
    chain of thousands of nodes, deeper than Python's recursion limit.)"""
    state: dict[int, int] = {}  # 1: on the DFS stack, 2: done
    for root in succ:
        if root in state:
            continue
        state[root] = 1
        stack = [(root, iter(succ.get(root, ())))]
        while stack:
            v, successors = stack[-1]
            for w in successors:
                if state.get(w) == 1:
                    return True
                if w not in state:
                    state[w] = 1
                    stack.append((w, iter(succ.get(w, ()))))
                    break
            else:
                state[v] = 2
                stack.pop()
    return False


def _tree_checks(rule: Rule, out: list[Diagnostic]) -> None:
    """RG327/RG328/RG329: can the rule's result still unfold into a tree?"""
    parents: dict[int, set[int]] = {}
    for e in rule.rhs_edges:
        parents.setdefault(e.target, set()).add(e.source)
    for target, sources in parents.items():
        if len(sources) > 1:
            node = rule.rhs_nodes[target]
            names = ", ".join(sorted(rule.rhs_nodes[s].name for s in sources))
            out.append(
                _warn(
                    "RG327",
                    f"rule '{rule.name}': node '{node.name}' gets edges from several parents "
                    f"({names}); the robot builder would build one copy of it under each",
                    node.span or rule.span,
                    "connect the node to one parent (parallel edges from it, such as a "
                    "mirrored pair, are fine)",
                )
            )
    lhs_in = {e.target for e in rule.lhs_edges}
    for e in rule.rhs_edges:
        node = rule.rhs_nodes[e.target]
        if node.lhs_index is not None and node.lhs_index not in lhs_in and e.label is not None:
            out.append(
                _warn(
                    "RG328",
                    f"rule '{rule.name}': the new edge {rule.rhs_nodes[e.source].name} -> "
                    f"{node.name} goes into a kept node whose own parent edge the rule does not "
                    "match, so the node may end up with two parents",
                    e.span or rule.span,
                    f"match its parent edge on the left (`p -> {node.name}`) and move or delete it",
                )
            )
    # directed cycle among the right-hand edges
    succ: dict[int, set[int]] = {}
    for e in rule.rhs_edges:
        succ.setdefault(e.source, set()).add(e.target)
    if _has_cycle(succ):
        out.append(
            _warn(
                "RG329",
                f"rule '{rule.name}': the right-hand edges form a directed cycle, "
                "which cannot be unfolded into a robot",
                rule.span,
                "remove an edge of the cycle",
            )
        )


def analyse(
    grammar: Grammar,
    *,
    used_symbols: set[str] | None = None,
    used_types: set[str] | None = None,
    type_spans: dict[str, Span | None] | None = None,
) -> list[Diagnostic]:
    """Warnings about ``grammar``, in source order per analysis.

    ``used_symbols`` and ``used_types`` are the names the source mentions anywhere (a ``.rg``
    file may declare a symbol or type it never uses, RG325/RG326); ``None`` means the
    grammar's own rules are all there is, as for an imported DOT file, whose symbols exist
    only by use and which has no types. ``type_spans`` locates a type's declaration where it
    differs from ``ComponentType.span``.
    """
    out: list[Diagnostic] = []
    for rule in grammar.rules:
        _tree_checks(rule, out)
    mentioned: set[str] = {grammar.start}
    for rule in grammar.rules:
        mentioned |= required(rule) | produced(rule)
    if used_symbols is not None:
        mentioned |= used_symbols
    _unused_checks(grammar, mentioned, used_types, type_spans or {}, out)
    _productivity_checks(grammar, mentioned, out)
    _reachability_checks(grammar, mentioned, out)
    _duplicate_checks(grammar, out)
    _mass_rule_checks(grammar, out)
    return out


def _unused_checks(
    grammar: Grammar,
    mentioned: set[str],
    used_types: set[str] | None,
    type_spans: dict[str, Span | None],
    out: list[Diagnostic],
) -> None:
    """RG325/RG326: symbols and types declared but never used."""
    for s in grammar.symbols:
        if s.name not in mentioned:
            out.append(
                _warn(
                    "RG325",
                    f"symbol '{s.name}' is declared but never used",
                    s.span,
                    "remove it, or use it in a rule",
                )
            )
    if used_types is not None:
        for t in grammar.types:
            if t.name not in used_types:
                span = type_spans.get(t.name, t.span)
                out.append(
                    _warn("RG326", f"type '{t.name}' is declared but never used", span, None)
                )


def _productivity_checks(grammar: Grammar, mentioned: set[str], out: list[Diagnostic]) -> None:
    """RG320: nonterminals that no sequence of rules can turn into terminals."""
    nonterminals = {s.name for s in grammar.symbols if not s.terminal}
    spans = {s.name: s.span for s in grammar.symbols}
    good = _productive(grammar)
    for s in grammar.symbols:
        if s.name in nonterminals and s.name in mentioned and s.name not in good:
            start = " (the start symbol: no complete design can be derived)"
            out.append(
                _warn(
                    "RG320",
                    f"nonterminal '{s.name}' is unproductive: no sequence of rules can "
                    f"turn it into terminals{start if s.name == grammar.start else ''}",
                    spans.get(s.name),
                    f"add a rule that rewrites '{s.name}' into terminal or productive symbols",
                )
            )


def _reachability_checks(grammar: Grammar, mentioned: set[str], out: list[Diagnostic]) -> None:
    """RG323 rules that can never match, RG322 unreachable rules, RG321 unreachable symbols."""
    everywhere: set[str] = {grammar.start}
    for rule in grammar.rules:
        everywhere |= produced(rule)
    reach_symbols, reach_rules = _reachable(grammar)
    for i, rule in enumerate(grammar.rules):
        missing = sorted(required(rule) - everywhere)
        if missing:
            out.append(
                _warn(
                    "RG323",
                    f"rule '{rule.name}' can never match: no rule produces "
                    + ", ".join(f"'{m}'" for m in missing),
                    rule.span,
                    "produce the symbol in some rule's right-hand side, or remove the rule",
                )
            )
        elif i not in reach_rules:
            out.append(
                _warn(
                    "RG322",
                    f"rule '{rule.name}' is unreachable from the start symbol '{grammar.start}'",
                    rule.span,
                    None,
                )
            )
    for s in grammar.symbols:
        if s.name in mentioned and s.name not in reach_symbols and not s.terminal:
            out.append(
                _warn(
                    "RG321",
                    f"symbol '{s.name}' is unreachable from the start symbol '{grammar.start}'",
                    s.span,
                    None,
                )
            )


def _duplicate_checks(grammar: Grammar, out: list[Diagnostic]) -> None:
    """RG324: a rule identical to an earlier one but for its name."""
    seen: dict[Rule, Rule] = {}
    for rule in grammar.rules:
        key = replace(rule, name="")
        if key in seen:
            first = seen[key]
            out.append(
                _warn(
                    "RG324",
                    f"rule '{rule.name}' is identical to rule '{first.name}'",
                    rule.span,
                    f"remove one of them (the first is at {first.span})" if first.span else None,
                )
            )
        else:
            seen[key] = rule


#: The original's body segment (length m, density kg/m): the part the body-mass normalisation
#: was made for, so a grammar that uses it as is gets no RG330 (the shipped ones do).
STANDARD_BODY_SEGMENT = (0.15, 3.0)


def _is_standard_segment(attrs: LinkAttrs) -> bool:
    length, density = STANDARD_BODY_SEGMENT
    return math.isclose(attrs.length, length) and math.isclose(attrs.density, density)


def _mass_warning(what: str, attrs: LinkAttrs, span: Span | None) -> Diagnostic:
    return _warn(
        "RG330",
        f"{what} has radius 0.045 m, so the body-mass normalisation rewrites its density: "
        f"all links of that radius in a design together weigh {attrs.mass:g} kg (the last "
        f"one's {attrs.length:g} m x {attrs.density:g} kg/m), whatever their number, instead "
        f"of {attrs.mass:g} kg each",
        span,
        "this is the original RoboGrammar's rule (docs/language.md, 'Mass'); to keep "
        "length x density, give the link another radius, e.g. 0.044 m",
    )


def _mass_rule_checks(grammar: Grammar, out: list[Diagnostic]) -> None:
    """RG330: a link of the body radius that is not the original's body segment.

    Checked on component types and on right-hand labels whose attributes differ from their
    type's (inline ``{ ... }``); a kept node whose ``radius`` is overridden to 0.045 m too.
    """
    types = {t.name: t for t in grammar.types if t.kind == "node"}
    for t in types.values():
        attrs = t.attrs
        if isinstance(attrs, LinkAttrs) and is_body_radius(attrs.radius):
            if not _is_standard_segment(attrs):
                out.append(_mass_warning(f"link type '{t.name}'", attrs, t.span))
    for rule in grammar.rules:
        for node in rule.rhs_nodes:
            attrs = node.label.link if node.label is not None else None
            own = types.get(node.label.type_name or "") if node.label is not None else None
            if attrs is not None and own is not None and own.attrs == attrs:
                attrs = None  # the type itself, already checked
            if attrs is not None and node.overrides:
                attrs = attrs.with_values(**dict(node.overrides))
            radius = dict(node.overrides).get("radius")
            if attrs is None and radius is not None and is_body_radius(radius):
                attrs = LinkAttrs().with_values(**dict(node.overrides))
            if attrs is None or not is_body_radius(attrs.radius) or _is_standard_segment(attrs):
                continue
            out.append(
                _mass_warning(
                    f"rule '{rule.name}': link '{node.name}'", attrs, node.span or rule.span
                )
            )
