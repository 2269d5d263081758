"""Design files: a derivation and the design graph it yields, as versioned JSON.

The format is documented in ``docs/design-file.md``. A design file is self-describing (the
graph section carries every attribute, so a reader needs no grammar to look at it) and
replayable (the derivation section, together with the grammar's name and content hash,
re-derives it exactly). Loading against a grammar replays the derivation and checks that it
yields the recorded design, so a hand-edited or stale file is caught.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import networkx as nx

from rgdsl.derive.attrs import JointAttrs, LinkAttrs
from rgdsl.derive.derivation import Derivation, Step, replay
from rgdsl.derive.design import from_records, is_complete, ordered_edges
from rgdsl.derive.design_check import Invalid, check_content, json_depth
from rgdsl.derive.grammar import Grammar
from rgdsl.derive.hashing import canonical_hash
from rgdsl.derive.limits import MAX_DESIGN_FILE_BYTES, MAX_JSON_DEPTH
from rgdsl.derive.rule import EdgeLabel, NodeLabel
from rgdsl.diag import DeriveError, DesignFileError

__all__ = [
    "FORMAT",
    "READABLE_VERSIONS",
    "VERSION",
    "Design",
    "GrammarSource",
    "design_to_dict",
    "graph_from_dict",
    "graph_to_dict",
    "load_design",
    "save_design",
    "source_of",
]

FORMAT = "rgdsl-design"
#: Version 2 added ``grammar.source`` (where the grammar was read from); 1 still reads.
VERSION = 2
READABLE_VERSIONS = (1, 2)


@dataclass(frozen=True)
class GrammarSource:
    """Where the grammar of a design was read from when the design was written.

    ``path`` is absolute; ``sha256`` is the digest of the file's text as read, so a reader can
    tell the very file from a later edit of it before compiling anything. A design derived
    from one's own grammar can then be replayed without naming it again.
    """

    path: str
    sha256: str


@dataclass(frozen=True)
class Design:
    """A loaded design file (``grammar_source`` is ``None`` in version 1 files)."""

    path: str
    derivation: Derivation
    graph: nx.MultiDiGraph
    complete: bool
    design_hash: str
    grammar_source: GrammarSource | None = None


def source_of(grammar: Grammar) -> GrammarSource | None:
    """The grammar's file and text digest, when it was read from a file."""
    if grammar.source_path is None or grammar.source_text is None:
        return None
    digest = hashlib.sha256(grammar.source_text.encode("utf-8")).hexdigest()
    return GrammarSource(str(Path(grammar.source_path).resolve()), digest)


def _plain(x: Any) -> Any:
    if isinstance(x, tuple):
        return [_plain(v) for v in x]
    return x


def graph_to_dict(G: nx.MultiDiGraph) -> dict:
    """The ``"graph"`` section: nodes in node order, edges in edge order, all attributes."""
    nodes = []
    for v in range(len(G)):
        data = G.nodes[v]
        label: NodeLabel = data["label"]
        entry: dict[str, Any] = {"id": v, "name": data.get("name", ""), "symbol": label.symbol}
        if label.type_name is not None:
            entry["type"] = label.type_name
        entry["link"] = None if label.link is None else _plain(asdict(label.link))
        for key in ("rule", "step"):
            if key in data:
                entry[key] = data[key]
        nodes.append(entry)
    edges = []
    for u, v, k, label in ordered_edges(G):
        entry = {"key": k, "source": u, "target": v, "symbol": label.symbol}
        if label.type_name is not None:
            entry["type"] = label.type_name
        entry["mirror"] = label.mirror
        entry["joint"] = None if label.joint is None else _plain(asdict(label.joint))
        data = G.edges[u, v, k]
        for key in ("rule", "step"):
            if key in data:
                entry[key] = data[key]
        edges.append(entry)
    return {"nodes": nodes, "edges": edges}


def _tuples(values: dict, names: tuple[str, ...]) -> dict:
    return {k: (tuple(v) if k in names and v is not None else v) for k, v in values.items()}


def graph_from_dict(data: dict) -> nx.MultiDiGraph:
    """Inverse of :func:`graph_to_dict`, for a section that passed
    :func:`~rgdsl.derive.design_check.check_graph` (otherwise ``KeyError``/``TypeError``)."""
    nodes = []
    for n in data["nodes"]:
        link = None if n["link"] is None else LinkAttrs(**_tuples(n["link"], ("color",)))
        prov = {k: n[k] for k in ("rule", "step") if k in n}
        label = NodeLabel(n["symbol"], link, type_name=n.get("type"))
        nodes.append((label, n.get("name", ""), prov))
    edges = []
    vec = ("rotation_axis", "axis", "limits", "color")
    for e in sorted(data["edges"], key=lambda e: e["key"]):
        joint = None if e["joint"] is None else JointAttrs(**_tuples(e["joint"], vec))
        label = EdgeLabel(e["symbol"], joint, mirror=bool(e["mirror"]), type_name=e.get("type"))
        prov = {k: e[k] for k in ("rule", "step") if k in e}
        edges.append((e["source"], e["target"], {"label": label, **prov}))
    return from_records(nodes, edges)


def design_to_dict(grammar: Grammar, derivation: Derivation, G: nx.MultiDiGraph) -> dict:
    """The whole file's content."""
    section: dict[str, Any] = {"name": derivation.grammar_name, "hash": derivation.grammar_hash}
    source = source_of(grammar)
    if source is not None:
        section["source"] = {"path": source.path, "sha256": source.sha256}
    return {
        "format": FORMAT,
        "version": VERSION,
        "grammar": section,
        "derivation": [{"rule": s.rule, "match": s.match} for s in derivation.steps],
        "complete": is_complete(G),
        "design_hash": canonical_hash(G),
        "graph": graph_to_dict(G),
    }


def save_design(
    path: str | Path,
    grammar: Grammar,
    derivation: Derivation,
    graph: nx.MultiDiGraph | None = None,
) -> dict:
    """Write a design file (replaying the derivation when ``graph`` is not given)."""
    G = replay(grammar, derivation) if graph is None else graph
    content = design_to_dict(grammar, derivation, G)
    Path(path).write_text(json.dumps(content, indent=1) + "\n")
    return content


def _fail(path: str, problem: str, fix: str) -> DesignFileError:
    return DesignFileError(f"{path}: {problem}. {fix}")


def _read(path: str) -> dict:
    try:
        with open(path, "rb") as f:
            raw = f.read(MAX_DESIGN_FILE_BYTES + 1)
    except OSError as err:
        raise _fail(path, f"cannot read the file ({err.strerror})", "Check the path.") from None
    if len(raw) > MAX_DESIGN_FILE_BYTES:
        raise _fail(
            path,
            f"the file is larger than the limit of {MAX_DESIGN_FILE_BYTES // 2**20} MiB for "
            f"design files",
            "A design of 100,000 nodes takes about 85 MB; this is not a design file",
        )
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        line = raw.count(b"\n", 0, err.start) + 1
        raise _fail(
            path,
            f"not UTF-8 text (byte {err.start + 1}, line {line}: {err.reason})",
            "Design files are UTF-8 JSON written by `rgc derive -o FILE`; re-create it",
        ) from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as err:
        raise _fail(
            path,
            f"not JSON (line {err.lineno}, column {err.colno}: {err.msg})",
            "Design files are written by `rgc derive -o FILE`; re-create it",
        ) from None
    except (RecursionError, ValueError) as err:
        what = "nested too deeply" if isinstance(err, RecursionError) else str(err)
        raise _fail(
            path,
            f"not JSON rgdsl can read ({what})",
            "Design files are written by `rgc derive -o FILE`; re-create it",
        ) from None
    if json_depth(data) > MAX_JSON_DEPTH:
        raise _fail(
            path,
            f"its JSON is nested more than {MAX_JSON_DEPTH} levels deep (a design file needs 5)",
            "This is not a design file; pass one written by `rgc derive -o FILE`",
        )
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise _fail(
            path,
            f'not an rgdsl design file (expected "format": {FORMAT!r})',
            "Pass a file written by `rgc derive -o FILE`",
        )
    version = data.get("version")
    if type(version) is not int or version not in READABLE_VERSIONS:
        raise _fail(
            path,
            f"design file version {_shown(version)} is not supported (this rgdsl "
            f"reads versions {', '.join(map(str, READABLE_VERSIONS))})",
            "Re-derive it with this rgdsl, or use the rgdsl version that wrote it",
        )
    try:
        check_content(data)
    except Invalid as bad:
        raise _fail(path, f"{bad.where} {bad.problem}", bad.fix) from None
    return data


def _shown(x: object) -> str:
    text = repr(x)
    return text if len(text) <= 40 else text[:30] + "..."


def _derivation(path: str, data: dict) -> Derivation:
    g = data["grammar"]
    steps = tuple(Step(s["rule"], s["match"]) for s in data["derivation"])
    return Derivation(g["name"], g["hash"], steps)


def load_design(
    path: str | Path,
    grammar: Grammar | None = None,
    *,
    require_complete: bool = False,
    force: bool = False,
) -> Design:
    """Read a design file.

    Parameters
    ----------
    path
        The file.
    grammar
        When given, the file must belong to it (same name and content hash, unless ``force``)
        and its derivation is replayed; the replayed design must be the recorded one.
        Without it the graph section is read as stored.
    require_complete
        Refuse a partial design (one with nonterminals left).
    force
        Accept a grammar whose content hash differs (the derivation must still replay).

    Raises
    ------
    DesignFileError
        Unreadable, not JSON, wrong format or version, another grammar, replay failure, or a
        partial design where a complete one is required. The message names the file and fix.
    """
    p = str(path)
    data = _read(p)
    derivation = _derivation(p, data)
    if grammar is not None:
        if derivation.grammar_name != grammar.name:
            raise _fail(
                p,
                f"it was derived with grammar {derivation.grammar_name!r}, not {grammar.name!r}",
                f"Use grammar {derivation.grammar_name!r}",
            )
        if derivation.grammar_hash != grammar.content_hash and not force:
            raise _fail(
                p,
                f"grammar {grammar.name!r} changed since the design was derived (content hash "
                f"{grammar.content_hash[:12]} != recorded {derivation.grammar_hash[:12]})",
                "Re-derive the design, or pass --force to replay its derivation anyway",
            )
        try:
            G = replay(grammar, derivation, force=True)
        except DeriveError as err:
            raise _fail(
                p,
                f"its derivation does not replay ({err})",
                "Re-derive the design with this grammar",
            ) from None
        design_hash = canonical_hash(G)
        if not force and design_hash != data.get("design_hash"):
            raise _fail(
                p,
                "its derivation yields a different design than the recorded one",
                "The file was edited; re-derive it",
            )
    else:
        G = graph_from_dict(data["graph"])
        design_hash = canonical_hash(G)
        if design_hash != data.get("design_hash"):
            raise _fail(
                p,
                "its graph section does not match its recorded design_hash",
                "The file was edited; re-derive it with `rgc derive -o FILE`",
            )
    complete = is_complete(G)
    if require_complete and not complete:
        raise _fail(
            p,
            "the design is partial (it still has nonterminals), but a complete design is needed",
            "Derive it further until `rgc derive` reports it complete",
        )
    source = data["grammar"].get("source")
    grammar_source = GrammarSource(source["path"], source["sha256"]) if source else None
    return Design(p, derivation, G, complete, design_hash, grammar_source)
