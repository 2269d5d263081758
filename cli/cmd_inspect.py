"""``rgc inspect``: what robot a design file describes.

Prints the link count, joints by type, degrees of freedom and, per link in BFS (= DOF) order,
its parent, joint type, shape, length, radius, mass after the original's body-mass
normalisation and nominal mass (length x density as written, ``*`` where the normalisation
changed it), then the total mass and which links were normalised.
``--json`` prints the same as one JSON object. With ``--grammar`` the file's derivation is
replayed against that grammar and must reproduce the stored design.
"""

from __future__ import annotations

import json
from pathlib import Path

import click

__all__ = ["inspect_cmd"]


@click.command("inspect")
@click.argument("design", type=click.Path(dir_okay=False, path_type=Path))
@click.option("--json", "as_json", is_flag=True, help="Print JSON instead of a table.")
@click.option("--grammar", default=None, help="Replay against this grammar and check the design.")
@click.option("--force", is_flag=True, help="With --grammar: accept a changed grammar hash.")
def inspect_cmd(design: Path, as_json: bool, grammar: str | None, force: bool) -> None:
    """Describe the robot of DESIGN (a design file written by `rgc derive -o`)."""
    from rgdsl.derive.designfile import load_design
    from rgdsl.robot import build_robot
    from rgdsl.robot.report import robot_report

    g = None
    if grammar is not None:
        from rgdsl.app.grammars import load_grammar_arg

        g = load_grammar_arg(grammar)
    loaded = load_design(design, g, force=force)
    report = robot_report(
        build_robot(loaded.graph), build_robot(loaded.graph, normalize_mass=False)
    )
    report = {
        "design": str(design),
        "complete": loaded.complete,
        "design_hash": loaded.design_hash,
        **report,
    }
    if as_json:
        click.echo(json.dumps(report, indent=1))
        return
    click.echo(
        f"{design}: {'complete' if loaded.complete else 'PARTIAL'} design {loaded.design_hash[:16]}"
    )
    joints = ", ".join(f"{n} {t}" for t, n in report["joints"].items())
    click.echo(f"{report['links']} links, {report['dof']} DOF; joints: {joints}")
    click.echo(
        f"{'link':>4} {'parent':>6} {'joint':<6} {'m':1} {'shape':<8} {'length':>7} "
        f"{'radius':>7} {'mass':>7} {'nominal':>8}  symbol"
    )
    for row in report["per_link"]:
        mark = "*" if row["normalised"] else " "
        click.echo(
            f"{row['index']:>4} {row['parent']:>6} {row['joint']:<6} "
            f"{'M' if row['mirrored'] else ' '} {row['shape']:<8} {row['length']:>7.3f} "
            f"{row['radius']:>7.3f} {row['mass']:>7.4f} {row['nominal_mass']:>7.4f}{mark}  "
            f"{row['symbol']}"
        )
    click.echo(f"total mass {report['total_mass']:.4f} kg")
    normalised = [row["index"] for row in report["per_link"] if row["normalised"]]
    if normalised:
        body = sum(row["mass"] for row in report["per_link"] if row["normalised"])
        click.echo(
            f"* body-mass normalisation: links {', '.join(map(str, normalised))} have radius "
            f"0.045 m, so (as in the original RoboGrammar) they share {body:.4f} kg, the "
            f"length x density of the last of them; 'nominal' is length x density as written "
            f"(docs/language.md, 'Mass')."
        )
