"""A model MuJoCo refuses is one clear paragraph (what MuJoCo said, where, what to change).

The design language rejects an empty joint range itself, so the refused designs here are real
designs whose joint is set to the range [0, 0] afterwards, as a hand-edited design or a value
the language's checks miss would reach the emitter.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import mujoco
import pytest
from click.testing import CliRunner
from rgdsl.cli.main import main

from rgdsl.diag import MjcfCompileError
from rgdsl.mjcf import compile_model, compile_spec
from rgdsl.robot.model import Robot

#: what MuJoCo 3 says about an empty range, joined into one line
EMPTY_RANGE = "range[0] should be smaller than range[1] in joint; Element name"


def _first_hinge_with_empty_range(robot: Robot) -> Robot:
    links = list(robot.links)
    i = next(i for i, link in enumerate(links) if link.is_hinge)
    links[i] = dataclasses.replace(links[i], joint_limits=(0.0, 0.0))
    return dataclasses.replace(robot, links=tuple(links))


def _assert_one_paragraph(message: str) -> None:
    assert "\n" not in message.strip() and "Traceback" not in message
    assert message.strip().endswith("please report it as an rgdsl bug.")


def test_compile_spec_turns_mujocos_refusal_into_one_paragraph() -> None:
    spec = mujoco.MjSpec()
    body = spec.worldbody.add_body(name="b")
    body.add_geom(size=[0.1, 0, 0])
    body.add_joint(name="stuck", type=mujoco.mjtJoint.mjJNT_HINGE, limited=True, range=[0, 0])
    with pytest.raises(MjcfCompileError) as err:
        compile_spec(spec)
    message = str(err.value)
    assert message.startswith(f"MuJoCo refuses to build this design's model ({EMPTY_RANGE}")
    assert "'stuck'" in message
    assert isinstance(err.value.__cause__, ValueError)  # MuJoCo's own error, kept as the cause
    _assert_one_paragraph(message)


def test_a_robot_mujoco_refuses_names_the_element_and_its_link(frozen_lake_robot) -> None:
    with pytest.raises(MjcfCompileError) as err:
        compile_model(_first_hinge_with_empty_range(frozen_lake_robot))
    message = str(err.value)
    # link 1 is FrozenLake's first hinge (between the first two body segments)
    assert f"({EMPTY_RANGE} 'hinge1', id 1)" in message
    assert "hinge<N>, motor<N> and geom<N> are link N's" in message
    _assert_one_paragraph(message)


def test_rgc_export_of_a_refused_design_is_an_error_not_a_traceback(
    frozen_lake_design: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import rgdsl.derive.designfile as designfile

    real = designfile.load_design

    def refused(*args, **kwargs):  # the design file as read, its first hinge range emptied
        design = real(*args, **kwargs)
        G = design.graph.copy()
        u, v, k, label = next(
            e for e in G.edges(keys=True, data="label") if e[3].joint.type == "hinge"
        )
        joint = dataclasses.replace(label.joint, limits=(0.0, 0.0))
        G.edges[u, v, k]["label"] = dataclasses.replace(label, joint=joint)
        return dataclasses.replace(design, graph=G)

    monkeypatch.setattr(designfile, "load_design", refused)
    out = tmp_path / "robot.xml"
    result = CliRunner().invoke(main, ["export", str(frozen_lake_design), "-o", str(out)])
    assert result.exit_code == 1
    assert result.stderr.startswith("error: MuJoCo refuses to build this design's model (")
    assert EMPTY_RANGE in result.stderr
    _assert_one_paragraph(result.stderr)
    assert not out.exists()
