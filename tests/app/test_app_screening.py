"""Screen then confirm (``rgdsl.app.screening``): which designs get a full evaluation, what
their outcome says, and the settings that are refused before anything is simulated."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from rgdsl.app.evaluator import SimEvaluator
from rgdsl.app.multi_terrain import search_evaluator
from rgdsl.app.screening import Screening, screening_from_options
from rgdsl.diag import ConfigError

#: the original README's FrozenLake design (original-semantics §1.11)
FROZEN_LAKE = [0, 1, 1, 1, 6, 7, 10, 11, 13, 2, 4, 3, 4, 16, 8, 14, 4, 8, 3, 15, 15, 5, 3, 9, 8]
#: small episodes for both fidelities: the quick profile's horizon makes it the dearer one
SMALL = {"episode": "4", "first_samples": "8", "samples": "4"}


@pytest.fixture(scope="module")
def design():
    from rgdsl.derive import replay, replay_indices
    from rgdsl.lang import load_grammar

    grammar = load_grammar("standard")
    return SimpleNamespace(graph=replay(grammar, replay_indices(grammar, FROZEN_LAKE)))


def _sim(profile: str = "quick", screening: Screening | None = None, **over: str):
    return SimEvaluator("flat", profile, {**SMALL, **over}, nthread=1, screening=screening)


def test_a_screen_below_the_bar_screens_the_design_out(design) -> None:
    out = _sim(screening=Screening(profile="tiny", floor=9.9))(design, 3)
    assert out.fidelity == "screen" and out.score is None
    assert out.reward == out.screen_reward and out.reason.startswith("screened out")


def test_a_confirmed_design_scores_exactly_its_full_evaluation(design) -> None:
    full = _sim()(design, 3)
    out = _sim(screening=Screening(profile="tiny", floor=-50.0))(design, 3)
    cheap = _sim("tiny")(design, 3)
    assert full.reward is not None and cheap.reward is not None
    assert out.fidelity == "full" and out.reward == full.reward
    assert out.screen_reward == cheap.reward


def test_an_early_stop_screens_the_design_out_at_its_control_step(design) -> None:
    out = _sim("tiny", Screening(stop_after=2, floor=9.9), episode="6")(design, 3)
    assert out.fidelity == "screen" and out.stopped_at == 2


def test_a_whole_screen_at_the_searchs_profile_is_the_full_result(design) -> None:
    full = _sim("tiny", episode="6")(design, 3)
    out = _sim("tiny", Screening(stop_after=2, floor=-50.0), episode="6")(design, 3)
    assert full.reward is not None
    assert out.fidelity == "full" and out.stopped_at is None and out.reward == full.reward


def test_the_bar_is_the_floor_until_the_best_screen_less_the_margin_is_above_it() -> None:
    s = Screening(profile="quick", floor=4.01, margin=0.2)
    assert s.bar(None) == 4.01 and s.bar(4.1) == 4.01 and s.bar(4.5) == pytest.approx(4.3)


def test_the_best_screen_so_far_is_no_part_of_the_identity() -> None:
    sim = SimEvaluator("flat", "paper", screening=Screening(profile="quick"))
    told = sim.against(4.3)
    assert told.best_screen == 4.3 and told.identity() == sim.identity()


def test_screening_settings_are_part_of_the_identity_and_absent_without_it() -> None:
    plain = SimEvaluator("flat", "paper").identity()
    screened = SimEvaluator("flat", "paper", screening=Screening(profile="quick")).identity()
    assert "screening" not in plain
    assert screened["screening"]["profile"] == "quick"
    assert {k: v for k, v in screened.items() if k != "screening"} == plain


@pytest.mark.parametrize(
    ("profile", "screening", "message"),
    [
        ("quick", Screening(profile="paper"), "costs as much as the final"),
        ("quick", Screening(), "screens nothing"),
        ("quick", Screening(stop_after=48), "1 <= K < 48"),
        ("paper", Screening(profile="quick", floor=10.0), "not below the result bound"),
        ("paper", Screening(profile="quick", margin=-0.1), "below 0"),
        ("paper", Screening(profile="quick", floor=float("nan")), "must be finite"),
    ],
)
def test_settings_that_make_no_sense_are_a_config_error(profile, screening, message) -> None:
    with pytest.raises(ConfigError, match=message):
        SimEvaluator("flat", profile, screening=screening).check()


def test_screening_several_terrains_is_refused() -> None:
    with pytest.raises(ConfigError, match="works on one terrain"):
        search_evaluator(
            "flat,ridged",
            None,
            "paper",
            {},
            nthread=1,
            actuator="bullet",
            screening=Screening(profile="quick"),
        )


def test_a_floor_without_a_screen_is_refused() -> None:
    with pytest.raises(ConfigError, match="--screen-floor"):
        screening_from_options(None, None, 4.1, None)
