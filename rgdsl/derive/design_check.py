"""Validation of a design file's JSON content, before any of it is used.

A design file may come from anyone, so nothing in it is trusted: every field is checked for
its type, every link and joint attribute against the same rules a ``.rg`` file is checked
against (:mod:`rgdsl.derive.attr_rules`), and the graph for the shape every grammar derives
(one root, every other node with exactly one parent, no cycle). The first problem is raised as
:class:`Invalid` with its JSON path (``graph.nodes[3].link.radius``), the problem and the fix;
:mod:`rgdsl.derive.designfile` adds the file name.
"""

from __future__ import annotations

from typing import Any

from rgdsl.derive.attr_rules import JOINT_RULES, LINK_RULES, value_problem
from rgdsl.derive.limits import (
    MAX_DERIVATION_STEPS,
    MAX_DESIGN_EDGES,
    MAX_DESIGN_NODES,
    MAX_JSON_DEPTH,
)

__all__ = ["Invalid", "check_content", "json_depth"]

_REDERIVE = "Re-create the file with `rgc derive -o FILE`"


class Invalid(Exception):
    """One problem of a design file: where (a JSON path), what, and how to fix it."""

    def __init__(self, where: str, problem: str, fix: str = _REDERIVE) -> None:
        super().__init__(f"{where}: {problem}")
        self.where = where
        self.problem = problem
        self.fix = fix


def json_depth(value: Any) -> int:
    """Nesting depth of parsed JSON (a scalar is 0), without recursion."""
    deepest = 0
    stack = [(value, 1)]
    while stack:
        item, depth = stack.pop()
        if isinstance(item, dict):
            children = item.values()
        elif isinstance(item, list):
            children = item
        else:
            continue
        deepest = max(deepest, depth)
        if depth > MAX_JSON_DEPTH:
            return depth
        stack.extend((c, depth + 1) for c in children)
    return deepest


def _type_name(x: Any) -> str:
    if x is None:
        return "null"
    if isinstance(x, bool):
        return "a boolean"
    if isinstance(x, (int, float)):
        return "a number"
    if isinstance(x, str):
        return "a string"
    if isinstance(x, list):
        return "a list"
    return "an object"


def _object(x: Any, where: str) -> dict:
    if not isinstance(x, dict):
        raise Invalid(where, f"must be an object, not {_type_name(x)}")
    return x


def _list(x: Any, where: str, limit: int) -> list:
    if not isinstance(x, list):
        raise Invalid(where, f"must be a list, not {_type_name(x)}")
    if len(x) > limit:
        raise Invalid(
            where,
            f"has {len(x)} entries, more than the limit of {limit}",
            "rgdsl does not read designs this large (docs/design-file.md, Limits)",
        )
    return x


def _string(x: Any, where: str) -> str:
    if not isinstance(x, str):
        raise Invalid(where, f"must be a string, not {_type_name(x)}")
    return x


def _index(x: Any, where: str, *, minimum: int = 0) -> int:
    if isinstance(x, bool) or not isinstance(x, int):
        raise Invalid(where, f"must be a whole number, not {_type_name(x)} ({_shown(x)})")
    if x < minimum:
        raise Invalid(where, f"must be at least {minimum}, not {x}")
    return x


def _bool(x: Any, where: str) -> bool:
    if not isinstance(x, bool):
        raise Invalid(where, f"must be true or false, not {_type_name(x)} ({_shown(x)})")
    return x


def _shown(x: Any) -> str:
    text = repr(x)
    return text if len(text) <= 40 else text[:30] + "..."


def _keys(obj: dict, where: str, required: tuple[str, ...], optional: tuple[str, ...]) -> None:
    for key in required:
        if key not in obj:
            raise Invalid(where, f"lacks the required field {key!r}")
    allowed = set(required) | set(optional)
    for key in obj:
        if key not in allowed:
            raise Invalid(
                f"{where}.{key}",
                f"is not a field of this object (fields: {', '.join(sorted(allowed))})",
            )


def _attrs(x: Any, where: str, rules: dict) -> None:
    if x is None:
        return
    obj = _object(x, where)
    _keys(obj, where, tuple(rules), ())
    for name, rule in rules.items():
        problem = value_problem(rule, obj[name])
        if problem is not None:
            raise Invalid(
                f"{where}.{name}",
                f"{problem}",
                "Design files hold the values a grammar gave; re-derive the design rather "
                "than editing them (the rules are those of .rg attributes, in SI units)",
            )


def _provenance(obj: dict, where: str) -> None:
    if "rule" in obj:
        _string(obj["rule"], f"{where}.rule")
    if "step" in obj:
        _index(obj["step"], f"{where}.step", minimum=1)


def check_derivation(data: dict) -> None:
    """The ``grammar`` and ``derivation`` sections."""
    grammar = _object(data.get("grammar"), "grammar")
    # ``source`` (version 2): where the grammar was read from; version 1 files lack it
    version = data.get("version")
    optional = ("source",) if type(version) is int and version >= 2 else ()
    _keys(grammar, "grammar", ("name", "hash"), optional)
    _string(grammar["name"], "grammar.name")
    _string(grammar["hash"], "grammar.hash")
    if "source" in grammar:
        source = _object(grammar["source"], "grammar.source")
        _keys(source, "grammar.source", ("path", "sha256"), ())
        _string(source["path"], "grammar.source.path")
        _string(source["sha256"], "grammar.source.sha256")
    steps = _list(data.get("derivation"), "derivation", MAX_DERIVATION_STEPS)
    for i, step in enumerate(steps):
        where = f"derivation[{i}]"
        _keys(_object(step, where), where, ("rule", "match"), ())
        _string(step["rule"], f"{where}.rule")
        _index(step["match"], f"{where}.match")


def check_graph(data: dict) -> None:
    """The ``graph`` section: types, attribute values and the rooted multi-tree shape."""
    graph = _object(data.get("graph"), "graph")
    _keys(graph, "graph", ("nodes", "edges"), ())
    nodes = _list(graph["nodes"], "graph.nodes", MAX_DESIGN_NODES)
    edges = _list(graph["edges"], "graph.edges", MAX_DESIGN_EDGES)
    if not nodes:
        raise Invalid("graph.nodes", "is empty; a design has at least its start node")
    for i, node in enumerate(nodes):
        where = f"graph.nodes[{i}]"
        _keys(
            _object(node, where), where, ("id", "symbol", "link"), ("name", "type", "rule", "step")
        )
        if _index(node["id"], f"{where}.id") != i:
            raise Invalid(f"{where}.id", f"is {node['id']}, but node ids are their positions ({i})")
        _string(node["symbol"], f"{where}.symbol")
        for key in ("name", "type"):
            if key in node:
                _string(node[key], f"{where}.{key}")
        _provenance(node, where)
        _attrs(node["link"], f"{where}.link", LINK_RULES)
    keys_seen: dict[int, int] = {}
    parents: dict[int, int] = {}
    children: dict[int, set[int]] = {}
    for i, edge in enumerate(edges):
        where = f"graph.edges[{i}]"
        _keys(
            _object(edge, where),
            where,
            ("key", "source", "target", "symbol", "mirror", "joint"),
            ("type", "rule", "step"),
        )
        key = _index(edge["key"], f"{where}.key")
        if key >= len(edges) or key in keys_seen:
            raise Invalid(
                f"{where}.key",
                f"is {key}; edge keys are the numbers 0..{len(edges) - 1}, each once",
            )
        keys_seen[key] = i
        source = _index(edge["source"], f"{where}.source")
        target = _index(edge["target"], f"{where}.target")
        for name, v in (("source", source), ("target", target)):
            if v >= len(nodes):
                raise Invalid(f"{where}.{name}", f"is {v}, but the nodes are 0..{len(nodes) - 1}")
        if edge["symbol"] is not None:
            _string(edge["symbol"], f"{where}.symbol")
        if "type" in edge:
            _string(edge["type"], f"{where}.type")
        _bool(edge["mirror"], f"{where}.mirror")
        _provenance(edge, where)
        _attrs(edge["joint"], f"{where}.joint", JOINT_RULES)
        if parents.setdefault(target, source) != source:
            raise Invalid(
                f"{where}.target",
                f"node {target} already has parent {parents[target]}, so a second parent "
                f"{source} makes the design a graph that is not a tree (every grammar derives "
                f"trees)",
            )
        children.setdefault(source, set()).add(target)
    roots = [v for v in range(len(nodes)) if v not in parents]
    if len(roots) != 1:
        raise Invalid(
            "graph.edges",
            f"give the design {len(roots)} roots (nodes without a parent: "
            f"{', '.join(map(str, roots[:5]))}{', ...' if len(roots) > 5 else ''}); a design "
            f"is one tree",
        )
    reached = {roots[0]}
    stack = [roots[0]]
    while stack:
        for c in children.get(stack.pop(), ()):
            if c not in reached:
                reached.add(c)
                stack.append(c)
    if len(reached) != len(nodes):
        missing = min(set(range(len(nodes))) - reached)
        raise Invalid(
            f"graph.nodes[{missing}]",
            "is on a cycle, not reached from the root; a design is one tree",
        )


def check_content(data: Any, *, graph: bool = True) -> None:
    """Every section of a parsed design file (the graph section only when ``graph``)."""
    if not isinstance(data, dict):
        raise Invalid("the top level", f"must be an object, not {_type_name(data)}")
    check_derivation(data)
    for key in ("complete",):
        if key in data:
            _bool(data[key], key)
    if "design_hash" in data:
        _string(data["design_hash"], "design_hash")
    if graph:
        check_graph(data)
