"""Design files: round trip, and one clear error per kind of bad file."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from derive_fixtures import FROZEN_LAKE

from rgdsl.derive import canonical_hash, ordered_edges, replay, replay_indices
from rgdsl.derive.designfile import load_design, save_design, source_of
from rgdsl.diag import DesignFileError


@pytest.fixture
def saved(tmp_path: Path, standard) -> Path:
    path = tmp_path / "frozen.json"
    save_design(path, standard, replay_indices(standard, FROZEN_LAKE))
    return path


def test_round_trip_without_grammar_keeps_every_attribute(saved: Path, standard) -> None:
    G = replay(standard, replay_indices(standard, FROZEN_LAKE))
    design = load_design(saved)
    H = design.graph
    assert design.complete and design.design_hash == canonical_hash(G)
    assert [H.nodes[v]["label"] for v in H] == [G.nodes[v]["label"] for v in G]
    assert ordered_edges(H) == ordered_edges(G)
    assert [H.nodes[v].get("step") for v in H] == [G.nodes[v].get("step") for v in G]
    assert [H.edges[u, v, k].get("step") for u, v, k, _ in ordered_edges(H)] == [
        G.edges[u, v, k].get("step") for u, v, k, _ in ordered_edges(G)
    ]


def test_round_trip_with_grammar_replays_the_derivation(saved: Path, standard) -> None:
    design = load_design(saved, standard, require_complete=True)
    assert design.derivation == replay_indices(standard, FROZEN_LAKE)


def test_file_records_format_version_grammar_and_steps(saved: Path, standard) -> None:
    data = json.loads(saved.read_text())
    assert (data["format"], data["version"]) == ("rgdsl-design", 2)
    assert (data["grammar"]["name"], data["grammar"]["hash"]) == ("standard", standard.content_hash)
    source = source_of(standard)  # None for a grammar built in Python, not read from a file
    assert data["grammar"].get("source") == (
        source and {"path": source.path, "sha256": source.sha256}
    )
    assert data["derivation"][0] == {"rule": "make_robot", "match": 0}


def edit(path: Path, **changes) -> Path:
    data = json.loads(path.read_text())
    data.update(changes)
    path.write_text(json.dumps(data))
    return path


def test_not_json_is_refused_with_the_path(tmp_path: Path) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text("{nope")
    with pytest.raises(DesignFileError, match=r"bad\.json: not JSON \(line 1"):
        load_design(bad)


def test_missing_file_is_refused(tmp_path: Path) -> None:
    with pytest.raises(DesignFileError, match="cannot read"):
        load_design(tmp_path / "missing.json")


def test_wrong_format_is_refused(saved: Path) -> None:
    with pytest.raises(DesignFileError, match="not an rgdsl design file"):
        load_design(edit(saved, format="something"))


def test_wrong_version_is_refused(saved: Path) -> None:
    with pytest.raises(DesignFileError, match="version 99 is not supported"):
        load_design(edit(saved, version=99))


def test_another_grammar_name_is_refused(saved: Path, standard) -> None:
    edit(saved, grammar={"name": "wheel", "hash": standard.content_hash})
    with pytest.raises(DesignFileError, match="grammar 'wheel', not 'standard'"):
        load_design(saved, standard)


def test_changed_grammar_is_refused_unless_forced(saved: Path, standard) -> None:
    edit(saved, grammar={"name": "standard", "hash": "f" * 64})
    with pytest.raises(DesignFileError, match=r"changed since.*--force"):
        load_design(saved, standard)
    assert load_design(saved, standard, force=True).complete


def test_partial_design_is_refused_where_complete_is_required(tmp_path, standard) -> None:
    path = tmp_path / "partial.json"
    save_design(path, standard, replay_indices(standard, [0, 1]))
    assert not load_design(path).complete
    with pytest.raises(DesignFileError, match="partial"):
        load_design(path, standard, require_complete=True)


def test_derivation_that_no_longer_replays_is_refused(saved: Path, standard) -> None:
    edit(saved, derivation=[{"rule": "end_limb", "match": 0}])
    with pytest.raises(DesignFileError, match=r"does not replay.*step 1"):
        load_design(saved, standard)


def test_edited_graph_section_is_refused(saved: Path) -> None:
    data = json.loads(saved.read_text())
    data["graph"]["nodes"][0]["link"]["length"] = 9.0
    saved.write_text(json.dumps(data))
    with pytest.raises(DesignFileError, match="design_hash"):
        load_design(saved)
