"""RG330: ``rgc check`` warns where the body-mass normalisation will rewrite a user's link."""

from __future__ import annotations

from rgdsl.lang.compile import compile_source

HEAD = "rg 1\ngrammar g\nstart s\nnode s\nterminal node link\n"


def _rg330(body: str) -> list[str]:
    grammar, diags = compile_source(HEAD + body, path="g.rg")
    assert grammar is not None, diags
    return [d.message for d in diags if d.code == "RG330"]


def test_a_link_type_of_the_body_radius_is_warned_about_with_its_mass() -> None:
    [message] = _rg330(
        "link segment { length: 0.2 m, radius: 0.045 m, density: 2 kg/m }\nrule r: s => segment\n"
    )
    assert message.startswith("link type 'segment' has radius 0.045 m")
    assert "together weigh 0.4 kg" in message


def test_the_original_body_segment_is_not_warned_about() -> None:
    body = "link seg { length: 0.15 m, radius: 0.045 m, density: 3 kg/m }\nrule r: s => seg\n"
    assert _rg330(body) == []


def test_another_radius_keeps_length_times_density_and_no_warning() -> None:
    body = "link seg { length: 0.2 m, radius: 0.044 m, density: 2 kg/m }\nrule r: s => seg\n"
    assert _rg330(body) == []


def test_an_inline_attribute_that_changes_a_segment_is_warned_about_at_the_rule() -> None:
    body = (
        "link seg { length: 0.15 m, radius: 0.045 m, density: 3 kg/m }\n"
        "rule r {\n  lhs { a: s }\n  rhs { a: seg { length: 0.3 m } }\n}\n"
    )
    [message] = _rg330(body)
    assert message.startswith("rule 'r': link 'a' has radius 0.045 m")


def test_a_radius_override_on_a_kept_link_is_warned_about() -> None:
    body = (
        "link limb { length: 0.1 m, radius: 0.025 m }\nrule make: s => limb\n"
        "rule thicken {\n  lhs { a: link }\n  rhs { a { radius: 0.045 m } }\n}\n"
    )
    [message] = _rg330(body)
    assert message.startswith("rule 'thicken': link 'a'")
