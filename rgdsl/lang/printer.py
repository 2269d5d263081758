"""Print a compiled :class:`Grammar` back as canonical, readable ``.rg`` source.

This is how a grammar imported from the original's DOT files (or built in Python) becomes a
``.rg`` file a person can read and edit: ``rgc import-dot`` is the DOT importer followed by
:func:`grammar_to_rg`. The text follows ``docs/language.md`` and compiles back to a grammar
equal to the input (the round trip is tested on every shipped original grammar).

What the printer decides, and why
---------------------------------
- Symbols are declared in the grammar's own order (consecutive symbols of one kind share a
  line), so the recompiled symbol table is the same tuple.
- Terminal labels become component types, one per distinct ``(symbol, attributes)``. A type
  the grammar already names (``type_name`` of a label compiled from ``.rg``) keeps its name;
  otherwise the name comes from where the attributes first appear: ``make_X`` refinements give
  ``X``, a created node or the edge into it gives the node's name (``limb_mount``,
  ``limb_mount_joint``; nodes ``arm_l`` and ``arm_r`` of one type give ``arm``), a rule that
  makes one kind of link gives its own name (``make_X``: ``X``), a ``body`` finished in place
  among other links gives ``body_link``, anything else ``X_NODE``. Only non-default
  attributes are printed (a joint's ``type`` always is), with units (``m``, ``deg``,
  ``kg/m``, ``N*m``).
- A rule that is exactly the expansion of the one-line refinement sugar prints as
  ``rule r: A => B``; every other rule prints as ``rule r { lhs {...} rhs {...} }`` with every
  node declared, in order, before the edges.
- Two consecutive created edges between the same nodes with the same label, the second
  mirrored, print as one ``mirrored`` edge; a lone mirrored edge as ``{ mirror: true }``.
- Numbers print exactly: the shortest ``repr`` (``3`` for ``3.0``). Angles print in degrees
  rounded to 12 significant digits when that converts back to the very same radians,
  otherwise in ``rad``.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable
from dataclasses import dataclass

from rgdsl.derive.attrs import JointAttrs, LinkAttrs
from rgdsl.derive.grammar import Grammar, Symbol
from rgdsl.derive.rule import EdgeLabel, NodeLabel, RhsEdge, RhsNode, Rule
from rgdsl.diag import Diagnostic, GrammarError, Severity
from rgdsl.lang.syntax import keywords
from rgdsl.lang.values import JOINT_ATTRS, LINK_ATTRS, WRITTEN_UNITS, AttrSpec

__all__ = ["format_angle", "format_number", "grammar_to_rg"]

_IDENT = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_INDENT = "  "


def format_number(value: float) -> str:
    """Shortest text that reads back as exactly ``value`` (``3`` for 3.0, ``0.15``, ``1e-05``)."""
    text = repr(float(value))
    if text.endswith(".0"):
        text = text[:-2]
    return text


def format_angle(radians: float) -> str:
    """An angle with its unit: whole-looking degrees when exact, else radians.

    Degrees are used only if they convert back (with :func:`math.radians`, as both the ``.rg``
    compiler and the DOT importer convert them) to the very same float.

    Examples
    --------
    >>> format_angle(math.pi / 2), format_angle(-math.radians(60)), format_angle(0.1)
    ('90 deg', '-60 deg', '0.1 rad')
    """
    deg = float(f"{math.degrees(radians):.12g}")
    if math.radians(deg) == radians:
        return f"{format_number(deg)} deg"
    return f"{format_number(radians)} rad"


def _vec(values: Iterable[float]) -> str:
    return "[" + ", ".join(format_number(v) for v in values) + "]"


def _quantity(name: str, spec: AttrSpec, value: float) -> str:
    """``name: value unit``, in the attribute's written unit (:data:`WRITTEN_UNITS`)."""
    unit = f" {WRITTEN_UNITS[spec.dimension]}" if spec.dimension else ""
    return f"{name}: {format_number(value)}{unit}"


def _link_items(attrs: LinkAttrs) -> list[str]:
    d = LinkAttrs()
    items = []
    if attrs.shape != d.shape:
        items.append(f"shape: {attrs.shape}")
    for name in ("length", "radius", "density", "friction"):
        value = getattr(attrs, name)
        if value != getattr(d, name):
            items.append(_quantity(name, LINK_ATTRS[name], value))
    if attrs.color != d.color:
        items.append(f"color: {_vec(attrs.color)}")
    if attrs.base != d.base:
        items.append(f"base: {'true' if attrs.base else 'false'}")
    return items or [f"shape: {attrs.shape}"]


def _joint_items(attrs: JointAttrs) -> list[str]:
    d = JointAttrs()
    items = [f"type: {attrs.type}"]
    if attrs.offset != d.offset:
        items.append(f"offset: {format_number(attrs.offset)}")
    if attrs.rotation_angle != 0.0:
        items.append(
            f"rotation: {format_angle(attrs.rotation_angle)} about {_vec(attrs.rotation_axis)}"
        )
    if attrs.axis != d.axis:
        items.append(f"axis: {_vec(attrs.axis)}")
    for name in ("kp", "kd", "torque"):
        value = getattr(attrs, name)
        if value != getattr(d, name):
            items.append(_quantity(name, JOINT_ATTRS[name], value))
    if attrs.control != d.control:
        items.append(f"control: {attrs.control}")
    if attrs.limits is not None:
        lo, hi = attrs.limits
        items.append(f"limits: [{format_angle(lo)}, {format_angle(hi)}]")
    if attrs.color != d.color:
        items.append(f"color: {_vec(attrs.color)}")
    return items


def _override_items(overrides: tuple[tuple[str, object], ...]) -> list[str]:
    """Per-node link overrides, ``(field, SI value)`` pairs, as ``.rg`` attribute items."""
    items = []
    for key, value in overrides:
        if key == "color":
            items.append(f"color: {_vec(value)}")  # type: ignore[arg-type]
        elif key == "base":
            items.append(f"base: {'true' if value else 'false'}")
        elif key == "shape":
            items.append(f"shape: {value}")
        else:
            items.append(_quantity(key, LINK_ATTRS[key], value))  # type: ignore[arg-type]
    return items


def _fail(message: str) -> GrammarError:
    return GrammarError(message, [Diagnostic("RG169", Severity.ERROR, message)])


def _check_ident(name: str, what: str) -> str:
    if not _IDENT.match(name) or name in keywords():
        raise _fail(
            f"cannot print {what} {name!r} as .rg: it is not an identifier "
            f"([A-Za-z_][A-Za-z0-9_]*) or it is a keyword; rename it before printing"
        )
    return name


@dataclass(frozen=True)
class _TypeKey:
    """What makes a printed component type: its terminal attributes, plus the author's name.

    ``declared`` is the label's ``type_name`` when the grammar declares that type with exactly
    these attributes (a grammar compiled from ``.rg``), so two identically-valued types the
    author named apart stay apart; otherwise ``None``, and equal attributes share one type.
    """

    kind: str  # "link" or "joint"
    symbol: str
    attrs: LinkAttrs | JointAttrs
    declared: str | None = None


class _Printer:
    def __init__(self, grammar: Grammar) -> None:
        self.g = grammar
        self.taken: set[str] = set(keywords()) | {s.name for s in grammar.symbols}
        self.types: dict[_TypeKey, str] = {}
        self.terminal_counts = {
            kind: sum(1 for s in grammar.symbols if s.kind == kind and s.terminal)
            for kind in ("node", "edge")
        }
        self.declared = {s.name for s in grammar.symbols}
        self.declared_types = {t.name: t for t in grammar.types}
        # declared type names are reserved up front, so a synthesised name never takes one
        self.taken |= set(self.declared_types)
        self.candidates: dict[_TypeKey, list[tuple[int, str]]] = {}
        self._name_types()
        self._assign_names()

    # component types -------------------------------------------------------------------------
    def _unique(self, base: str) -> str:
        base = _clean_ident(base)
        name, n = base, 2
        while name in self.taken:
            name, n = f"{base}_{n}", n + 1
        self.taken.add(name)
        return name

    def _key(self, kind: str, label: NodeLabel | EdgeLabel) -> _TypeKey:
        attrs = label.link if isinstance(label, NodeLabel) else label.joint
        assert attrs is not None and label.symbol is not None
        declared = self.declared_types.get(label.type_name or "")
        name = None
        if declared is not None and (declared.symbol, declared.attrs) == (label.symbol, attrs):
            name = declared.name
        return _TypeKey(kind, label.symbol, attrs, name)

    def _add_type(self, key: _TypeKey, primary: str, secondary: str) -> None:
        """Record candidate names for ``key``; names are given out in :meth:`_assign_names`.

        Every use's ``primary`` name ranks before any ``secondary`` (``RULE_NODE``) one.
        """
        self.candidates.setdefault(key, []).extend(((0, primary), (1, secondary)))

    def _assign_names(self) -> None:
        """Each type, in order of first use, takes its first candidate that is still free.

        So a type first seen under a name that is already taken (``limb_mount_joint`` for a
        second kind of mount joint) is named after a later use (``fixed_body_joint``) rather
        than numbered, and is numbered only when every candidate is taken.
        """
        for key, names in self.candidates.items():
            if key.declared is not None:
                self.types[key] = key.declared
                continue
            cleaned = [_clean_ident(n) for _, n in sorted(names, key=lambda c: c[0])]
            free = [n for n in cleaned if n not in self.taken]
            self.types[key] = self._unique(free[0] if free else cleaned[0])

    def _is_free(self, name: str) -> bool:
        """Whether a rule-local node name can name a type: an identifier that is no symbol."""
        return bool(_IDENT.match(name)) and name not in self.declared and name not in keywords()

    def _name_types(self) -> None:
        for rule in self.g.rules:
            short = rule.name[5:] if rule.name.startswith("make_") else rule.name
            refinement = rule.refinement is not None
            links = {n.label.link for n in rule.rhs_nodes if n.label and n.label.link}
            # created nodes sharing one type (limb_mount_l, limb_mount_r) share a name too
            created: dict[_TypeKey, list[str]] = {}
            for node in rule.rhs_nodes:
                if node.label and node.label.link and node.lhs_index is None:
                    if self._is_free(node.name):
                        created.setdefault(self._key("link", node.label), []).append(node.name)
            into: dict[_TypeKey, list[str]] = {}
            for edge in rule.rhs_edges:
                dst = rule.rhs_nodes[edge.target]
                if edge.label and edge.label.joint and edge.label.symbol is not None:
                    if dst.lhs_index is None and self._is_free(dst.name):
                        into.setdefault(self._key("joint", edge.label), []).append(dst.name)
            for node in rule.rhs_nodes:
                label = node.label
                if label is None or label.link is None:
                    continue
                key = self._key("link", label)
                if refinement:
                    fallback = short
                elif node.lhs_index is None and self._is_free(node.name):
                    fallback = _shared_name(created[key])
                elif len(links) == 1:  # the rule makes one kind of link: name it after the rule
                    fallback = short
                elif (symbol := _kept_symbol(rule, node)) and not symbol.endswith("link"):
                    fallback = f"{symbol}_link"  # a `body` finished in place: `body_link`
                else:
                    fallback = f"{short}_{node.name}"
                self._add_type(self._key("link", label), fallback, f"{short}_{node.name}")
            for edge in rule.rhs_edges:
                elabel = edge.label
                if elabel is None or elabel.joint is None or elabel.symbol is None:
                    continue
                dst = rule.rhs_nodes[edge.target]
                if refinement:
                    fallback = short
                elif dst.lhs_index is None and self._is_free(dst.name):
                    fallback = f"{_shared_name(into[self._key('joint', elabel)])}_joint"
                else:
                    fallback = f"{short}_joint"
                self._add_type(self._key("joint", elabel), fallback, f"{short}_joint")

    def node_target(self, label: NodeLabel) -> str:
        if label.link is None:
            return _check_ident(label.symbol, "node symbol")
        return self.types[self._key("link", label)]

    def edge_target(self, label: EdgeLabel) -> str | None:
        if label.symbol is None:
            if label.joint is not None:
                raise _fail(
                    "cannot print an edge with joint attributes but no symbol as .rg: a "
                    "joint needs a terminal edge symbol"
                )
            return None
        if label.joint is None:
            return _check_ident(label.symbol, "edge symbol")
        return self.types[self._key("joint", label)]

    # sections --------------------------------------------------------------------------------
    def header(self, comment: str | None) -> list[str]:
        lines = [f"rg {self.g.version}"]
        if comment:
            lines += [f"# {c}".rstrip() for c in comment.splitlines()]
        lines += [
            "",
            f"grammar {_check_ident(self.g.name, 'grammar name')}",
            f"start {_check_ident(self.g.start, 'start symbol')}",
            f"max_steps {self.g.max_steps}",
        ]
        return lines

    def symbols(self) -> list[str]:
        lines: list[str] = []
        run: list[Symbol] = []

        def flush() -> None:
            if run:
                prefix = ("terminal " if run[0].terminal else "") + run[0].kind
                names = ", ".join(s.name for s in run)
                lines.append(f"{prefix} {names}")
                run.clear()

        for s in self.g.symbols:
            terminal_ok = s.terminal and s.name in ("link", "joint")
            if not terminal_ok:
                _check_ident(s.name, f"{s.kind} symbol")
            if run and (run[0].kind, run[0].terminal) != (s.kind, s.terminal):
                flush()
            run.append(s)
        flush()
        return lines

    def component_types(self) -> list[str]:
        lines = []
        ordered = sorted(self.types.items(), key=lambda item: item[0].kind != "link")
        for key, name in ordered:
            kind = "node" if key.kind == "link" else "edge"
            sym = "" if self.terminal_counts[kind] == 1 else f": {key.symbol}"
            items = (
                _link_items(key.attrs)  # type: ignore[arg-type]
                if key.kind == "link"
                else _joint_items(key.attrs)  # type: ignore[arg-type]
            )
            lines.append(f"{key.kind} {name}{sym} {{ {', '.join(items)} }}")
        return lines

    def rule(self, rule: Rule) -> list[str]:
        _check_ident(rule.name, "rule name")
        ref = rule.refinement
        if ref is not None:
            source, label = ref
            target = (
                self.node_target(label)  # type: ignore[arg-type]
                if isinstance(label, NodeLabel)
                else self.edge_target(label)
            )
            return [f"rule {rule.name}: {source} => {target}"]

        lhs_names, rhs_names = _local_names(rule)
        lhs = [
            n if p.symbol is None else f"{n}: {p.symbol}"
            for n, p in zip(lhs_names, rule.lhs_nodes, strict=True)
        ]
        for e in rule.lhs_edges:
            text = f"{lhs_names[e.source]} -> {lhs_names[e.target]}"
            if e.symbol is not None:
                text += f": {_check_ident(e.symbol, 'edge symbol')}"
            if e.name is not None:
                text += f" as {_check_ident(e.name, 'edge name')}"
            lhs.append(text)

        rhs = []
        for name, node in zip(rhs_names, rule.rhs_nodes, strict=True):
            text = name
            if node.label is not None:
                text += f": {self.node_target(node.label)}"
            if node.overrides:
                text += f" {{ {', '.join(_override_items(node.overrides))} }}"
            rhs.append(text)
        edges = list(rule.rhs_edges)
        i = 0
        while i < len(edges):
            e = edges[i]
            text = f"{rhs_names[e.source]} -> {rhs_names[e.target]}"
            if e.label is None:
                text += f" as {_check_ident(e.name or '', 'preserved edge name')}"
                rhs.append(text)
                i += 1
                continue
            target = self.edge_target(e.label)
            if target is not None:
                text += f": {target}"
            if i + 1 < len(edges) and _is_mirror_pair(e, edges[i + 1]):
                text += " mirrored"
                i += 2
            else:
                if e.label.mirror:
                    text += " { mirror: true }"
                i += 1
            if e.name is not None:
                text += f" as {_check_ident(e.name, 'edge name')}"
            rhs.append(text)
        return [
            f"rule {rule.name} {{",
            *_block("lhs", lhs),
            *_block("rhs", rhs),
            "}",
        ]


def _kept_symbol(rule: Rule, node: RhsNode) -> str | None:
    """The symbol a kept node's pattern requires (``None`` for created or unlabelled nodes)."""
    if node.lhs_index is None:
        return None
    return rule.lhs_nodes[node.lhs_index].symbol


def _shared_name(names: list[str]) -> str:
    """One name for several: their common prefix without a trailing ``_`` if it is a word.

    ``["limb_mount_l", "limb_mount_r"]`` gives ``limb_mount``; unrelated names give the first.
    """
    if len(set(names)) == 1:
        return names[0]
    first, last = min(names), max(names)  # the common prefix of all is that of these two
    n = next((i for i, (a, b) in enumerate(zip(first, last, strict=False)) if a != b), len(first))
    prefix = first[:n].rstrip("_")
    return prefix if len(prefix) >= 2 and _IDENT.match(prefix) else names[0]


def _clean_ident(name: str) -> str:
    """``name`` made an identifier (bad characters become ``_``; a leading digit gets ``t_``)."""
    name = re.sub(r"[^A-Za-z0-9_]", "_", name) or "t"
    return name if re.match(r"[A-Za-z_]", name) else f"t_{name}"


def _block(keyword: str, statements: list[str]) -> list[str]:
    if len(statements) <= 1:
        return [f"{_INDENT}{keyword} {{ {' '.join(statements)} }}".replace("{  }", "{ }")]
    return [f"{_INDENT}{keyword} {{", *(f"{_INDENT * 2}{s}" for s in statements), f"{_INDENT}}}"]


def _is_mirror_pair(a: RhsEdge, b: RhsEdge) -> bool:
    return (
        a.label is not None
        and b.label is not None
        and a.name is None
        and b.name is None
        and (a.source, a.target) == (b.source, b.target)
        and not a.label.mirror
        and b.label.mirror
        and a.label.symbol is not None
        and (a.label.symbol, a.label.joint) == (b.label.symbol, b.label.joint)
    )


def _local_names(rule: Rule) -> tuple[list[str], list[str]]:
    """Printable local node names: valid, not keywords, unique; kept nodes share the LHS name."""
    used: set[str] = set()

    def fresh(name: str) -> str:
        base = re.sub(r"[^A-Za-z0-9_]", "_", name) or "n"
        if not re.match(r"[A-Za-z_]", base):
            base = f"n_{base}"
        if base in keywords():
            base = f"{base}_node"
        out, k = base, 2
        while out in used:
            out, k = f"{base}_{k}", k + 1
        used.add(out)
        return out

    lhs = [fresh(n.name) for n in rule.lhs_nodes]
    rhs = [lhs[n.lhs_index] if n.lhs_index is not None else fresh(n.name) for n in rule.rhs_nodes]
    return lhs, rhs


def grammar_to_rg(
    grammar: Grammar, *, comment: str | None = None, rule_indices: bool = False
) -> str:
    """The ``.rg`` source of ``grammar``; ``comment`` (lines) goes under the version pragma.

    With ``rule_indices`` every rule is annotated with its index (``# r10``), the number the
    original's rule sequences use (a one-line rule gets it at the end of the line, a block on
    the line before).

    Raises :class:`GrammarError` (RG169) if a rule, symbol or edge name cannot be written as a
    ``.rg`` identifier.
    """
    p = _Printer(grammar)
    out = p.header(comment)
    out += ["", *p.symbols()]
    types = p.component_types()
    if types:
        out += ["", *types]
    previous_one_line = False
    for index, rule in enumerate(grammar.rules):
        lines = p.rule(rule)
        one_line = len(lines) == 1
        if not (one_line and previous_one_line):
            out.append("")
        if rule_indices:
            if one_line:
                lines = [f"{lines[0]}  # r{index}"]
            else:
                lines = [f"# r{index}", *lines]
        out += lines
        previous_one_line = one_line
    return "\n".join(out) + "\n"
