"""Self-collision at the start pose: designs the original rejects are reported, never simulated."""

from __future__ import annotations

import pytest
import robots

from rgdsl.mjcf import InvalidDesign, check_design, check_self_collision, compile_model
from rgdsl.mjcf.names import provenance


def test_a_standard_quadruped_does_not_collide_with_itself(quadruped) -> None:
    assert check_self_collision(quadruped) == []
    assert check_design(quadruped) is None


def test_a_leg_folded_back_into_its_body_is_detected() -> None:
    pairs = check_self_collision(robots.folded_leg())
    assert (1, 3) in pairs  # the folded link passes through the mount it hangs from
    assert all(a < b for a, b in pairs)


def test_parent_and_welded_links_never_count_as_collisions() -> None:
    pairs = check_self_collision(robots.folded_leg())
    # Link 3 lies on top of its parent, link 2; link 1 (mount) overlaps link 0 (its body).
    assert (2, 3) not in pairs and (0, 1) not in pairs


def test_compile_model_refuses_a_self_colliding_design_with_a_reason() -> None:
    with pytest.raises(InvalidDesign, match="collides with itself") as info:
        compile_model(robots.folded_leg())
    assert info.value.pairs == tuple(check_self_collision(robots.folded_leg()))
    assert "link 1 (mount) with link 3 (lower)" in info.value.reason


def test_validation_can_be_skipped_for_inspection() -> None:
    assert compile_model(robots.folded_leg(), validate=False).nbody == 5


def test_provenance_maps_every_element_to_its_link_and_node(quadruped) -> None:
    origin = provenance(quadruped)
    assert origin["geom2"].body == "link0" and origin["geom2"].mirrored
    assert origin["hinge8"].link == 8 and origin["motor8"].symbol == "lower"
    assert origin["link3"].node == quadruped.links[3].node
