"""`rgc report`: what the page says about a store, that it needs nothing outside itself, and the
one-paragraph refusals of stores with nothing to report. (Pictures and the browser:
test_report_browser.py.)"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from click.testing import CliRunner
from report_stores import handmade, record, searched
from rgdsl.cli.main import main

from rgdsl.report import ReportOptions, build_report
from rgdsl.report.contents import read_run, terrain_rows, top_designs
from rgdsl.store import TrainingRecord

NO_PICTURES = ReportOptions(gaits=0, render=False)


def rgc(*args: str):
    return CliRunner().invoke(main, list(args), catch_exceptions=False)


@pytest.fixture(scope="module")
def random_store(tmp_path_factory) -> Path:
    return searched(tmp_path_factory.mktemp("report") / "random.sqlite", iterations=4)


# -- refusals ---------------------------------------------------------------------------------


def test_a_missing_store_is_one_paragraph_and_exit_1(tmp_path: Path) -> None:
    result = rgc("report", str(tmp_path / "none.sqlite"), "-o", str(tmp_path / "r.html"))
    assert result.exit_code == 1 and "no such results store" in result.output
    assert "Traceback" not in result.output and not (tmp_path / "r.html").exists()


@pytest.mark.parametrize("content", [b"hello, not a database\n", bytes(range(256)) * 16])
def test_a_file_that_is_not_a_store_is_refused(tmp_path: Path, content: bytes) -> None:
    bad = tmp_path / "bad.sqlite"
    bad.write_bytes(content)
    result = rgc("report", str(bad), "-o", str(tmp_path / "r.html"))
    assert result.exit_code == 1 and "not a readable results store" in result.output
    assert result.output.count("\n") == 1 and not (tmp_path / "r.html").exists()


def test_a_store_without_evaluations_is_refused_with_what_to_do(tmp_path: Path) -> None:
    empty = handmade(tmp_path / "empty.sqlite", [])
    result = rgc("report", str(empty), "-o", str(tmp_path / "r.html"))
    assert result.exit_code == 1
    assert "has no evaluations yet, so there is nothing to report" in result.output
    assert "rgc search" in result.output and not (tmp_path / "r.html").exists()


def test_an_output_that_is_not_html_is_refused_before_reading(tmp_path: Path) -> None:
    result = rgc("report", str(tmp_path / "none.sqlite"), "-o", str(tmp_path / "r.png"))
    assert result.exit_code == 1 and ".html" in result.output


# -- what the page says -------------------------------------------------------------------------


def test_the_page_states_the_configuration_and_grammar_hash(random_store: Path) -> None:
    run = read_run(random_store)
    page = build_report(random_store, NO_PICTURES)
    assert run.meta.grammar_hash in page
    for heading in ("Configuration", "Reward curve", "Per-terrain results", "Top designs"):
        assert f"<h2>{heading}</h2>" in page
    assert "<th>evaluator profile</th><td>tiny</td>" in page
    assert "<th>contact</th><td>mujoco</td>" in page


def test_the_top_designs_show_their_derivation_as_rule_names_in_order(random_store) -> None:
    run = read_run(random_store)
    best = top_designs(run, 1)[0]
    page = build_report(random_store, NO_PICTURES)
    listed = "".join(f"<li>{name}</li>" for name in best.rule_names)
    assert listed in page and f"reward {best.reward:.4f}" in page


def test_designs_rank_once_each_by_their_best_reward_ties_by_first_found(tmp_path) -> None:
    store = handmade(
        tmp_path / "s.sqlite",
        [
            record(0, 4.2, design="a"),
            record(1, 4.9, design="b"),
            record(2, 5.1, design="a"),
            record(3, 4.9, design="c"),
            record(4, None, design="d"),
        ],
    )
    ranked = top_designs(read_run(store), 10)
    assert [(r.design_hash, r.reward) for r in ranked] == [("a", 5.1), ("b", 4.9), ("c", 4.9)]


def test_the_terrain_table_counts_valid_results_and_their_statistics(tmp_path) -> None:
    store = handmade(
        tmp_path / "s.sqlite", [record(0, 4.0), record(1, 5.0), record(2, None), record(3, 6.0)]
    )
    (row,) = terrain_rows(read_run(store))
    assert (row.terrain, row.evaluations, row.valid) == ("flat", 4, 3)
    assert (row.best, row.mean, row.median) == (6.0, 5.0, 5.0)


def test_invalid_reasons_are_counted_by_kind_not_by_their_link_details(tmp_path) -> None:
    store = handmade(tmp_path / "s.sqlite", [record(0, None), record(1, None), record(2, 4.0)])
    page = build_report(store, NO_PICTURES)
    assert '<td>the design collides with itself</td><td class="num">2</td>' in page


def test_ghs_learning_curves_appear_only_for_a_store_with_training_rows(tmp_path) -> None:
    plain = handmade(tmp_path / "plain.sqlite", [record(0, 4.0)])
    trained = handmade(
        tmp_path / "ghs.sqlite",
        [record(0, 4.0), record(1, 4.3)],
        [TrainingRecord(0, 0.5, 0.2, 0.9), TrainingRecord(1, 0.3, 0.1, 0.8)],
        backend="ghs",
    )
    assert "GHS learning curves" not in build_report(plain, NO_PICTURES)
    page = build_report(trained, NO_PICTURES)
    assert '<section id="learning"><h2>GHS learning curves</h2><figure><img src="data:' in page


def test_stored_text_is_escaped_so_a_store_cannot_inject_markup(tmp_path: Path) -> None:
    hostile = "<script>alert(1)</script>"
    store = handmade(
        tmp_path / "s.sqlite", [record(0, 4.5, rules=(hostile, "x\"onload='y'"))], terrain=hostile
    )
    page = build_report(store, NO_PICTURES)
    assert "<script" not in page.lower() and "&lt;script&gt;alert(1)&lt;/script&gt;" in page
    assert "x&quot;onload=&#x27;y&#x27;" in page


def test_a_store_imported_from_csv_logs_says_why_it_has_no_timelapses(tmp_path) -> None:
    store = handmade(tmp_path / "s.sqlite", [record(0, 4.5)], grammar_hash="f" * 64)
    page = build_report(store, ReportOptions(gaits=1))
    assert "does not record how its designs were evaluated" in page
    assert "cannot rebuild grammar" in page  # and the stored hash matches no grammar


def test_the_page_refers_to_nothing_outside_itself(random_store: Path) -> None:
    page = build_report(random_store, NO_PICTURES)
    references = re.findall(r"""(?:src|href)\s*=\s*["']([^"']*)""", page)
    assert references and all(r.startswith(("data:", "#")) for r in references)
    assert "<script" not in page and "@import" not in page and "url(" not in page
    assert "http://" not in page and "https://" not in page


def test_the_command_writes_the_page(random_store: Path, tmp_path: Path) -> None:
    out = tmp_path / "report.html"
    result = rgc("report", str(random_store), "-o", str(out), "--no-render", "--gaits", "0")
    assert result.exit_code == 0, result.output
    assert out.read_text(encoding="utf-8").startswith("<!DOCTYPE html>")
    assert f"wrote {out}" in result.output


# -- several terrains ---------------------------------------------------------------------------

TWO_TERRAINS = [
    ("a", {"flat": 5.0, "ridged": 4.0}),
    ("b", {"flat": 4.0, "ridged": 5.0}),
    ("c", {"flat": 3.0, "ridged": 3.0}),  # dominated by both
    ("d", {"flat": 6.0, "ridged": None}),  # invalid on ridged: on no front of the pair
]


def test_each_terrain_has_its_row_and_the_combined_score_its_own(tmp_path: Path) -> None:
    from report_stores import multi_terrain

    run = read_run(multi_terrain(tmp_path / "m.sqlite", TWO_TERRAINS))
    rows = {row.terrain: row for row in terrain_rows(run)}
    assert list(rows) == ["flat", "ridged", "combined (mean)"]
    assert (rows["flat"].valid, rows["flat"].best) == (4, 6.0)
    assert (rows["ridged"].evaluations, rows["ridged"].valid, rows["ridged"].best) == (4, 3, 5.0)
    assert (rows["combined (mean)"].valid, rows["combined (mean)"].best) == (3, 4.5)


def test_a_design_shows_its_reward_on_every_terrain(tmp_path: Path) -> None:
    from report_stores import multi_terrain

    page = build_report(multi_terrain(tmp_path / "m.sqlite", TWO_TERRAINS), NO_PICTURES)
    assert "score 4.5000 (flat 5.0000, ridged 4.0000)" in page


def test_the_pareto_section_lists_each_front_with_rewards_and_rule_names(tmp_path) -> None:
    from report_stores import multi_terrain

    page = build_report(multi_terrain(tmp_path / "m.sqlite", TWO_TERRAINS), NO_PICTURES)
    section = page[page.index('<section id="pareto">') :]
    section = section[: section.index("</section>")]
    assert "<h3>Front on flat and ridged: 2 of 3 designs valid on both</h3>" in section
    assert '<td>a</td><td class="num">5.0000</td><td class="num">4.0000</td>' in section
    assert "<td>b</td>" in section and "<td>c</td>" not in section and "<td>d</td>" not in section
    assert '<figure><img src="data:image/png;base64,' in section  # the plot, without thumbnails


def test_a_single_terrain_store_has_no_pareto_section(random_store: Path) -> None:
    assert 'id="pareto"' not in build_report(random_store, NO_PICTURES)


def test_a_multi_terrain_configuration_names_its_terrains_settings(tmp_path: Path) -> None:
    from report_stores import multi_terrain

    page = build_report(multi_terrain(tmp_path / "m.sqlite", TWO_TERRAINS), NO_PICTURES)
    assert "<th>evaluator profile</th><td>tiny</td>" in page
    assert "<th>combined score</th><td>mean</td>" in page
    assert "<th>terrain</th><td>flat,ridged</td>" in page


def test_a_multi_terrain_reward_curve_adds_each_terrains_best_so_far(tmp_path: Path) -> None:
    from report_stores import multi_terrain

    single = build_report(handmade(tmp_path / "s.sqlite", [record(0, 4.0)]), NO_PICTURES)
    multi = build_report(multi_terrain(tmp_path / "m.sqlite", TWO_TERRAINS), NO_PICTURES)
    assert "best reward so far on each terrain alone" in multi
    assert "on each terrain alone" not in single


def test_the_grammar_source_the_store_kept_is_on_the_page(random_store: Path) -> None:
    import html

    run = read_run(random_store)
    page = build_report(random_store, NO_PICTURES)
    assert run.meta.grammar_text and html.escape(run.meta.grammar_text) in page


def test_a_terrain_added_later_shows_designs_it_has_not_reached_as_missing(tmp_path) -> None:
    from report_stores import identity

    from rgdsl.store import Store, TerrainResult, evaluator_key

    store = handmade(
        tmp_path / "s.sqlite", [record(0, 4.5, design="a"), record(1, 4.2, design="b")]
    )
    wall = {**identity(), "terrain": "wall"}
    with Store.open(store, write=True) as writing:  # as `rgc eval-store --terrain wall` does
        writing.register_evaluator("wall", wall)
        writing.add_terrain_result(TerrainResult("b", "wall", evaluator_key(wall), 1, 3.9))
    page = build_report(store, NO_PICTURES)
    assert "score 4.5000 (flat 4.5000, wall —)" in page
    assert "score 4.2000 (flat 4.2000, wall 3.9000)" in page
