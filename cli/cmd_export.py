"""``rgc export``: a design file → MJCF (robot at its start pose, on a terrain or alone).

The XML loads in MuJoCo (``MjModel.from_xml_string``) and in dm_control (``mjcf``,
``mujoco.Physics``). A design that collides with itself at its start pose is refused (exit 1)
unless ``--allow-invalid``: the original never simulates such designs.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import click
from rgdsl.cli.options import contact_option


def _write_provenance(path: Path, robot: Any, graph: Any) -> None:
    from dataclasses import asdict

    from rgdsl.cli.paths import write_text

    from rgdsl.mjcf import provenance

    mapping = {name: asdict(origin) for name, origin in provenance(robot, graph).items()}
    write_text(path, json.dumps(mapping, indent=1, sort_keys=True) + "\n", "--provenance")


@click.command("export")
@click.argument("design", type=click.Path(exists=True, dir_okay=False, path_type=Path))
@click.option(
    "--terrain",
    "terrain_name",
    default="flat",
    show_default=True,
    help="Shipped terrain name (see `rgc terrains`) or a terrain .toml path.",
)
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Write the MJCF here instead of stdout.",
)
@click.option("--robot-only", is_flag=True, help="Emit the robot without terrain.")
@click.option(
    "--placement",
    type=click.Choice(["bullet", "tight"]),
    default="bullet",
    show_default=True,
    help="Start-pose bounding box: the original's loose capsule AABB, or exact extents.",
)
@click.option("--allow-invalid", is_flag=True, help="Export even if the design self-collides.")
@contact_option
@click.option(
    "--provenance",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Also write a JSON map: MJCF element name -> link, design node, rule and step.",
)
def export(
    design: Path,
    terrain_name: str,
    output: Path | None,
    robot_only: bool,
    placement: str,
    allow_invalid: bool,
    contact: str,
    provenance: Path | None,
) -> None:
    """Export DESIGN (a design .json from `rgc derive`) as MuJoCo MJCF."""
    from rgdsl.cli.paths import check_output, write_text

    from rgdsl.exec.mujoco_log import silence_mujoco_warnings
    from rgdsl.mjcf.compile import check_design
    from rgdsl.mjcf.contact import ContactConfig
    from rgdsl.mjcf.emit import to_xml_string
    from rgdsl.robot.load import robot_and_graph
    from rgdsl.terrain import load_terrain

    for path, option in ((output, "-o"), (provenance, "--provenance")):
        if path is not None:
            check_output(path, option)
    silence_mujoco_warnings()  # no MUJOCO_LOG.TXT in the working directory
    robot, graph = robot_and_graph(design)
    terrain = None if robot_only else load_terrain(terrain_name)
    if not allow_invalid:
        invalid = check_design(robot, graph=graph)
        if invalid is not None:
            raise invalid
    xml = to_xml_string(
        robot,
        terrain,
        contact=ContactConfig.of(contact),
        placement=placement,  # type: ignore[arg-type]
    )
    if provenance is not None:
        _write_provenance(provenance, robot, graph)
    if output is None:
        click.echo(xml, nl=False)
    else:
        write_text(output, xml, "-o")
        click.echo(f"wrote {output} ({len(robot.links)} links, {robot.dof} actuators)", err=True)
