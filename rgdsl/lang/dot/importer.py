"""Import the original RoboGrammar's DOT grammar files into a compiled :class:`Grammar`.

The original (allanzhao/RoboGrammar) writes a grammar as a sequence of ``digraph NAME {...}``
blocks, one rule each, with subgraphs ``L`` (the pattern) and ``R`` (the replacement).
This module reads that dialect (docs/compatibility.md §1.1) with a small hand-written lexer
(:mod:`~rgdsl.lang.dot.lex`) and recursive-descent parser (:mod:`~rgdsl.lang.dot.parse`), so
every problem is reported at its own ``path:line:col``, and maps each digraph onto
:class:`~rgdsl.derive.rule.Rule` exactly as the original builds rules (§1.2, §1.3;
:mod:`~rgdsl.lang.dot.values`, :mod:`~rgdsl.lang.dot.build`). Importing ``grammar_apr30.dot``
with ``name="standard"`` yields a grammar equal to the compiled ``grammars/standard.rg``.

Unlike the original, which silently stops at the first digraph that fails to parse (so trailing
junk or a truncated block shortens the rule list without a word), a malformed file is an error
here, located at the offending token; the parser then resynchronises at the next ``digraph`` so
every independent problem of the file is reported at once.

Mapping (the conventions the ``.rg`` compiler shares)
-----------------------------------------------------
- Symbols: every non-empty node ``label``/``require_label`` is a nonterminal node symbol and
  every non-empty edge ``label``/``require_label`` a nonterminal edge symbol; ``link`` (node)
  and ``joint`` (edge) are the terminal symbols. They are listed in
  :func:`~rgdsl.derive.grammar.canonical_symbols` order, as the ``.rg`` compiler lists them,
  so equal grammars have equal symbol tuples whatever the source.
- A node whose merged attributes have a ``shape`` is a terminal link,
  ``NodeLabel("link", LinkAttrs(...))``; otherwise ``NodeLabel(label)``. An edge with a
  ``type`` other than ``none`` is a terminal joint, ``EdgeLabel("joint", JointAttrs(...))``;
  otherwise ``EdgeLabel(label or None)`` (``None``: an anonymous connector edge).
- ``axis_angle="x y z deg"`` becomes ``rotation_axis``/``rotation_angle`` (radians; an angle of
  0 is canonicalised to the default axis ``(0, 0, 1)``), ``joint_axis`` becomes ``axis``,
  ``control_mode`` becomes ``control``, ``limits="lo hi"`` (degrees) becomes radians with the
  default ``(0, 0)`` mapped to ``None`` (unlimited). ``scale`` is accepted and dropped, as the
  original never applies it (a warning when it is not 1).
- Edge ``id``s become edge names: an id on both sides makes a preserved edge; an L id without
  an R partner stays on the pattern edge (its host edges are deleted); an R id without an L
  partner is dropped, since a ``.rg`` right-hand name always means "preserve" (RG166).
- LHS nodes are the nodes of ``L`` in the digraph's node order (first appearance); RHS nodes
  are listed canonically: kept nodes (in both ``L`` and ``R``) first, in LHS order, then
  created nodes in node order. Edges keep statement order.
- A kept node whose merged attributes have a ``require_label`` or a ``shape`` is retyped to its
  full label (the terminal link, or ``NodeLabel(label)``); otherwise it is left unchanged.

  The original instead copies only the *non-default* attributes of the rule's node onto the
  host node (and, with a ``require_label``, its label). The two agree whenever the host node is
  a nonterminal with default attributes, which is the case for every kept node that gets
  attributes in the shipped grammars (it always carries a ``require_label`` matching a
  nonterminal symbol). Where a kept node gets attributes without a ``require_label`` the host
  could be anything, so the importer warns (RG162).

Diagnostics (codes RG150-RG169 are reserved for DOT import)
-----------------------------------------------------------
======  ========  =================================================================
code    severity  meaning
======  ========  =================================================================
RG150   error     DOT syntax error (unexpected token, unterminated string or comment)
RG151   error     unsupported DOT feature (ports, HTML strings, ``+`` concatenation)
RG152   error     the file holds no digraph
RG153   error     two digraphs (rules) have the same name
RG154   error     a digraph has no name (a rule needs one)
RG155   error     a digraph lacks subgraph ``L`` or ``R``
RG156   error     a node or an edge belongs to neither ``L`` nor ``R``
RG157   error     an edge belongs to both ``L`` and ``R``
RG158   error     an edge ``id`` is used twice within ``L`` or within ``R``
RG159   warning   unknown attribute key (the original ignores it; so does the import)
RG160   error     an attribute value of the wrong form (bad number, wrong number of
                  components, unknown ``shape``/``type``/``control_mode``, with a hint),
                  or outside what ``.rg`` accepts (negative length, zero radius or
                  axis, colour component outside [0, 1], lower limit above upper)
RG161   error     a node the rule creates or retypes would end up with an empty label
                  and no shape, which no ``.rg`` grammar can express
RG162   warning   a kept node gets attributes without a ``require_label``: the
                  original merges them into whatever host node matched
RG163   warning   an attribute is accepted but has no effect (label on a terminal
                  link or joint, ``scale``, attributes of a preserved R edge)
RG164   error     no start symbol can be found (or the given one is not a node label)
RG165   error     a label clashes with another symbol (``link``/``joint``, or an edge
                  label that is also a node label)
RG166   warning   an edge ``id`` in ``L`` (or ``R``) has no partner on the other side
RG167   error     subgraph ``L`` is empty (the rule would match nothing)
RG168   error     a limit of the importer is exceeded: subgraphs nested more than
                  ``MAX_DOT_DEPTH`` deep, edge statements that make more than
                  ``MAX_DOT_EDGES`` edges, or a grammar that prints to more ``.rg``
                  than a ``.rg`` file may hold (2 MiB)
RG169   error     a label, rule name or edge id that cannot be written in ``.rg``
                  (not an identifier ``[A-Za-z_][A-Za-z0-9_]*``, or a keyword)
======  ========  =================================================================

A file is read like a ``.rg`` file (RG118 unreadable, RG110 not UTF-8, RG111 larger than
``MAX_DOT_BYTES``), so every problem, these included, names the file, line and column.

Unknown keys are a warning, not an error, because the original accepts (and ignores) them and
files written for it may carry annotations; a likely typo gets a "did you mean" hint.
"""

from __future__ import annotations

import re
from pathlib import Path

from rgdsl.derive.analysis import analyse
from rgdsl.derive.grammar import Grammar, Symbol, canonical_symbols
from rgdsl.derive.rule import Rule
from rgdsl.diag import Diagnostic, GrammarError, Span
from rgdsl.lang.dot.build import JOINT_SYMBOL, LINK_SYMBOL, Builder
from rgdsl.lang.dot.lex import diag, lex, quoted
from rgdsl.lang.dot.parse import MAX_DOT_DEPTH, MAX_DOT_EDGES, Parser
from rgdsl.lang.parse import MAX_SOURCE_BYTES, decode_source
from rgdsl.lang.syntax import keywords, name_pattern

__all__ = [
    "DEFAULT_MAX_STEPS",
    "MAX_DOT_BYTES",
    "MAX_DOT_DEPTH",
    "MAX_DOT_EDGES",
    "decode_dot",
    "dot_to_grammar",
    "import_dot",
    "load_dot",
    "printed_size_error",
    "read_dot",
]

#: The original's search depth (``max_rule_seq_len``), used as the grammar's step limit.
DEFAULT_MAX_STEPS = 40
#: Largest DOT file imported (RG111). RoboGrammar's grammars are about 5 KB; the limit keeps
#: the printed ``.rg`` (about as long as the DOT) under the 2 MiB ``.rg`` limit.
MAX_DOT_BYTES = 1024 * 1024


def decode_dot(data: bytes, path: str) -> tuple[str | None, list[Diagnostic]]:
    """Bytes of a DOT file → text, or a located RG110 (not UTF-8) / RG111 (too large)."""
    return decode_source(data, path, limit=MAX_DOT_BYTES, kind="DOT")


def read_dot(path: str | Path) -> tuple[str | None, list[Diagnostic]]:
    """Text of a DOT file, or a located diagnostic (RG118 unreadable, RG110, RG111)."""
    p = Path(path)
    try:
        data = p.read_bytes()
    except OSError as err:
        reason = err.strerror or type(err).__name__
        return None, [diag("RG118", f"cannot read the file: {reason}", Span(str(p), 1, 1), None)]
    return decode_dot(data, str(p))


_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


def _unwritable_names(
    builder: Builder, rules: list[Rule], rule_spans: dict[str, Span]
) -> list[tuple[str, str, Span | None]]:
    """(what, name, where) of every name the ``.rg`` printer could not write (RG169)."""
    bad: list[tuple[str, str, Span | None]] = []

    def check(what: str, name: str, span: Span | None) -> None:
        if not name_pattern().fullmatch(name):  # `link`/`joint` are names where one is due
            bad.append((what, name, span))

    for kind, labels in (("node", builder.node_symbols), ("edge", builder.edge_symbols)):
        for label, span in labels.items():
            check(f"{kind} label", label, span)
    for rule in rules:
        check("rule name", rule.name, rule_spans.get(rule.name, rule.span))
        for e in (*rule.lhs_edges, *rule.rhs_edges):
            if e.name is not None:
                check("edge id", e.name, e.span)
    return bad


def printed_size_error(source: str, path: str) -> Diagnostic | None:
    """RG168 when the ``.rg`` printed from the DOT file at ``path`` exceeds the ``.rg`` limit."""
    size = len(source.encode("utf-8"))
    if size <= MAX_SOURCE_BYTES:
        return None
    return diag(
        "RG168",
        f"the imported grammar prints to {size:,} bytes of .rg, above the limit of "
        f"{MAX_SOURCE_BYTES:,} bytes (2 MiB) of a .rg file; nothing is written",
        Span(path, 1, 1),
        "split the DOT file into smaller grammars",
    )


def _start_symbol(rules: list[Rule]) -> str | None:
    required = [n.symbol for r in rules for n in r.lhs_nodes if n.symbol]
    if "robot" in required:
        return "robot"
    for r in rules:
        if len(r.lhs_nodes) == 1 and not r.lhs_edges and r.lhs_nodes[0].symbol:
            return r.lhs_nodes[0].symbol
    return required[0] if required else None


def _default_name_of(name: str) -> str:
    """A ``.rg`` identifier close to ``name`` (for the hint of RG169)."""
    cleaned = re.sub(r"[^A-Za-z0-9_]", "_", name) or "name"
    cleaned = cleaned if re.match(r"[A-Za-z_]", cleaned) else f"n_{cleaned}"
    return f"{cleaned}_" if cleaned in keywords() else cleaned


def _default_name(path: str) -> str:
    """The file stem as a ``.rg`` identifier (``my-robots.dot`` gives ``my_robots``)."""
    stem = Path(path).stem if not path.startswith("<") else ""
    name = re.sub(r"[^A-Za-z0-9_]", "_", stem)
    if not name:
        return "imported"
    return name if re.match(r"[A-Za-z_]", name) else f"g_{name}"


def import_dot(
    text: str, *, path: str = "<string>", name: str | None = None, start: str | None = None
) -> tuple[Grammar | None, list[Diagnostic]]:
    """Import DOT source, collecting every diagnostic; the grammar is ``None`` on any error.

    ``start`` defaults to ``robot`` when a rule requires it (the original always starts from
    one node labelled ``robot``), else to the label required by the first rule whose pattern is
    a single labelled node, else to the first label any pattern requires. This is the checking
    mode (the CLI uses it to print warnings too); :func:`dot_to_grammar` and :func:`load_dot`
    raise instead. An imported grammar gets the analyses a ``.rg`` file gets
    (:func:`rgdsl.derive.analysis.analyse`: RG320-RG330, all warnings), after the import's
    own diagnostics.
    """
    if len(text) > MAX_DOT_BYTES or len(text.encode("utf-8", "replace")) > MAX_DOT_BYTES:
        return None, decode_dot(text.encode("utf-8", "replace"), path)[1]
    diags: list[Diagnostic] = []
    toks = lex(text, path, diags)
    graphs = Parser(toks, path, diags).parse_file()
    if not graphs and not any(d.is_error for d in diags):
        diags.append(
            diag(
                "RG152",
                "no digraph found; a RoboGrammar file is a sequence of "
                "`digraph RULE { subgraph L {...} subgraph R {...} }` blocks",
                Span(path, 1, 1),
            )
        )
    builder = Builder(diags)
    rules: list[Rule] = []
    seen: dict[str, Span] = {}
    for g in graphs:
        if g.name is not None and g.name in seen:
            builder.error(
                "RG153",
                f"rule {quoted(g.name)} is defined twice (first at {seen[g.name]})",
                g.span,
                "rename one of the digraphs",
            )
            continue
        if g.name is not None:
            seen[g.name] = g.span
        builder.collect_symbols(g)
        if g.bad_values:  # already reported; its rule would only add follow-on errors
            continue
        rule = builder.build_rule(g)
        if rule is not None:
            rules.append(rule)
    if any(d.is_error for d in diags):
        return None, diags

    clashes = [
        (label, kind, span)
        for kind, labels in (("node", builder.node_symbols), ("edge", builder.edge_symbols))
        for label, span in labels.items()
        if label in (LINK_SYMBOL, JOINT_SYMBOL)
        or (kind == "edge" and label in builder.node_symbols)
    ]
    for label, kind, span in clashes:
        builder.error(
            "RG165",
            f"{kind} label {quoted(label)} clashes with "
            + ("a terminal symbol" if label in (LINK_SYMBOL, JOINT_SYMBOL) else "a node label")
            + " of the same name; a symbol has one meaning",
            span,
            "rename the label in every rule that uses it",
        )
    if clashes:
        return None, diags
    unwritable = _unwritable_names(builder, rules, seen)
    if name is not None and (not _IDENT.match(name) or name in keywords()):
        unwritable.append(("the grammar name given", name, Span(path, 1, 1)))
    for what, bad_name, span in unwritable:
        builder.error(
            "RG169",
            f"{what} {quoted(bad_name)} cannot be written in .rg: a name there is letters, "
            "digits and '_', not starting with a digit, and not a keyword",
            span,
            f"rename it (e.g. {quoted(_default_name_of(bad_name))}) in every rule that uses it",
        )
    if unwritable:
        return None, diags
    if start is None:
        start = _start_symbol(rules)
    if start is None:
        builder.error(
            "RG164",
            "cannot tell the start symbol: no rule's pattern requires a node label (the "
            "original starts from one node labelled 'robot')",
            rules[0].span,
            "pass the start symbol explicitly (--start / start=...)",
        )
        return None, diags
    if start not in builder.node_symbols:
        builder.error(
            "RG164",
            f"start symbol '{start}' is not a node label of this grammar",
            rules[0].span if rules else Span(path, 1, 1),
            f"choose one of: {', '.join(builder.node_symbols)}",
        )
        return None, diags

    symbols = canonical_symbols(
        [
            *(Symbol(s, "node", False, span) for s, span in builder.node_symbols.items()),
            *(Symbol(s, "edge", False, span) for s, span in builder.edge_symbols.items()),
            Symbol(LINK_SYMBOL, "node", True),
            Symbol(JOINT_SYMBOL, "edge", True),
        ]
    )
    grammar = Grammar(
        name=name if name is not None else _default_name(path),
        start=start,
        max_steps=DEFAULT_MAX_STEPS,
        symbols=symbols,
        rules=tuple(rules),
        source_path=path,
        source_text=text,
    )
    # ``link`` and ``joint`` exist in every DOT grammar without being declared, so neither
    # is "declared but never used" (RG325) in one that happens not to use it.
    return grammar, diags + analyse(grammar, used_symbols={LINK_SYMBOL, JOINT_SYMBOL})


def dot_to_grammar(
    text: str, *, path: str = "<string>", name: str | None = None, start: str | None = None
) -> Grammar:
    """Import DOT source text; raises :class:`GrammarError` listing every error found.

    Examples
    --------
    >>> g = dot_to_grammar('digraph grow { subgraph L { a [require_label="seed"] } '
    ...                    'subgraph R { a [shape=capsule, length=0.2] } }', name="tiny")
    >>> g.start, g.rules[0].rhs_nodes[0].label.link.length
    ('seed', 0.2)
    """
    grammar, diags = import_dot(text, path=path, name=name, start=start)
    if grammar is None:
        errors = [d for d in diags if d.is_error]
        summary = "; ".join(str(d) for d in errors[:3])
        more = f" (and {len(errors) - 3} more)" if len(errors) > 3 else ""
        raise GrammarError(f"{path}: cannot import DOT grammar: {summary}{more}", diagnostics=diags)
    return grammar


def load_dot(path: str | Path, *, name: str | None = None, start: str | None = None) -> Grammar:
    """Import an original RoboGrammar ``.dot`` grammar file (name defaults to the file stem)."""
    text, diags = read_dot(path)
    if text is None:
        raise GrammarError(f"cannot import DOT grammar: {diags[0]}", diagnostics=diags)
    return dot_to_grammar(text, path=str(path), name=name, start=start)
