"""Plain-text descriptions of what a name means, shared by hover, completion and the outline.

Values are printed in ``.rg`` syntax with their SI units (the compiled values, so ``15 cm``
shows as ``0.15 m``), which is what the grammar really says once ``from`` chains and defaults
are applied.
"""

from __future__ import annotations

from rgdsl.derive.attrs import JointAttrs, LinkAttrs
from rgdsl.lang import ast
from rgdsl.lang.printer import format_angle, format_number
from rgdsl.lang.values import (
    DIMENSION_NAMES,
    EDGE_ONLY_ATTRS,
    JOINT_ATTRS,
    LINK_ATTRS,
    WRITTEN_UNITS,
    AttrSpec,
    units_of,
)
from rgdsl.lsp.positions import LineIndex

__all__ = [
    "attr_schema",
    "attribute_rows",
    "rule_text",
    "spec_text",
    "value_text",
]


def _vec(values: tuple[float, ...]) -> str:
    return "[" + ", ".join(format_number(v) for v in values) + "]"


def value_text(name: str, attrs: LinkAttrs | JointAttrs) -> str:
    """The value of the ``.rg`` attribute ``name`` in ``attrs``, written as ``.rg`` would."""
    if name == "rotation":
        assert isinstance(attrs, JointAttrs)
        if attrs.rotation_angle == 0.0:
            return "none"
        return f"{format_angle(attrs.rotation_angle)} about {_vec(attrs.rotation_axis)}"
    if name == "limits":
        assert isinstance(attrs, JointAttrs)
        if attrs.limits is None:
            return "none (unlimited)"
        return "[" + ", ".join(format_angle(v) for v in attrs.limits) + "]"
    schema = LINK_ATTRS if isinstance(attrs, LinkAttrs) else JOINT_ATTRS
    spec = schema[name]
    value = getattr(attrs, spec.field)
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return value
    if isinstance(value, tuple):
        return _vec(value)
    unit = WRITTEN_UNITS[spec.dimension] if spec.dimension else ""
    return format_number(value) + (f" {unit}" if unit else "")


def spec_text(name: str, spec: AttrSpec) -> str:
    """What an attribute takes, in words: ``a length (m, cm, mm)``, ``one of hinge, fixed``."""
    if spec.kind == "number":
        if spec.dimension:
            units = ", ".join(units_of(spec.dimension))
            text = f"{DIMENSION_NAMES[spec.dimension]} ({units})"
        else:
            text = "a plain number (no unit)"
        if spec.positive:
            text += ", > 0"
        elif spec.minimum is not None:
            text += f", ≥ {format_number(spec.minimum)}"
        return text
    return {
        "enum": "one of " + ", ".join(spec.choices),
        "bool": "true or false",
        "vec3": "a vector [x, y, z] (not zero)",
        "color": "a colour [r, g, b], each in [0, 1]",
        "rotation": "ANGLE about [x, y, z]",
        "angle_pair": "[ANGLE, ANGLE], lower first",
    }[spec.kind]


def attribute_rows(
    kind: str, chain: list[ast.TypeDecl], attrs: LinkAttrs | JointAttrs
) -> list[tuple[str, str, str]]:
    """``(attribute, value, where it comes from)`` for every attribute of a type.

    ``chain`` is the type's declaration followed by its bases (``from``), nearest first; the
    origin is the first of them that writes the attribute, else the default.
    """
    schema = LINK_ATTRS if kind == "link" else JOINT_ATTRS
    rows = []
    for name in schema:
        origin = "default"
        for i, decl in enumerate(chain):
            if any(a.key.text == name for a in decl.attrs.attrs):
                origin = "set here" if i == 0 else f"from {decl.name.text}"
                break
        rows.append((name, value_text(name, attrs), origin))
    return rows


def rule_text(text: str, rule: ast.RuleBlock | ast.RuleRefine, offsets: LineIndex) -> str:
    """``LHS → RHS`` on one line: each side's statements as written, joined by ``;``."""
    if isinstance(rule, ast.RuleRefine):
        return f"{rule.source.text} → {rule.target.text}"

    def side(block: ast.Block) -> str:
        parts = []
        for stmt in block.stmts:
            if stmt.span is None:
                continue
            start, end = offsets.span_offsets(stmt.span)
            parts.append(" ".join(text[start:end].split()))
        return "; ".join(parts) or "(nothing)"

    return f"{side(rule.lhs)} → {side(rule.rhs)}"


def attr_schema(owner: str) -> dict[str, AttrSpec]:
    """Attributes a block takes: ``link``/``joint`` types, right-hand nodes and edges."""
    if owner == "link":
        return LINK_ATTRS
    if owner == "joint":
        return JOINT_ATTRS
    if owner == "edge":
        return {**JOINT_ATTRS, **EDGE_ONLY_ATTRS}
    return LINK_ATTRS
