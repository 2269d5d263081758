"""``rgc eval``: evaluate one design with RoboGrammar's MPC procedure and report its reward.

The design is a design file (``rgc derive -o design.json``) or a grammar plus a derivation
(``--rules`` names or the original's ``--indices``). The evaluation runs with a progress bar
on stderr, then prints the reward, validity, sim steps per second and wall time. ``-o``
writes the full result (every constant, the applied controls) as JSON for ``rgc render
--controls``. An invalid design (self-collision, divergence, an exploit above the bound) is
a result, reported with its reason; problems with the inputs are errors (exit 1).
"""

from __future__ import annotations

from pathlib import Path

import click
from rgdsl.cli.options import (
    WORKERS,
    actuator_option,
    contact_option,
    profile_option,
    seed_option,
    sets_option,
    terrain_option,
    threads_option,
)

from rgdsl.diag import ConfigError


@click.command("eval")
@click.argument("design")
@click.option("--rules", default=None, help="Derivation as rule names: a,b,c.")
@click.option("--indices", default=None, help="Derivation as the original's rule indices.")
@terrain_option
@seed_option("Controller seed.")
@threads_option("MuJoCo threads (default: every CPU); the result does not depend on it.")
@click.option(
    "-j",
    "old_threads",
    type=WORKERS,
    default=None,
    hidden=True,
    help="Old spelling of --threads (-j counts jobs, as in rgc search).",
)
@profile_option(
    "paper: the original's constants; quick: ~10x cheaper screening; tiny: smoke tests."
)
@sets_option
@actuator_option
@contact_option
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Write the full result (constants, controls) as JSON, for `rgc render --controls`.",
)
@click.option(
    "--video",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Replay the episode to a .gif (or .mp4 with imageio-ffmpeg installed).",
)
def eval_cmd(
    design: str,
    rules: str | None,
    indices: str | None,
    terrain: str,
    seed: int,
    threads: int | None,
    old_threads: int | None,
    profile: str,
    sets: tuple[str, ...],
    actuator: str,
    contact: str,
    output: Path | None,
    video: Path | None,
) -> None:
    """Evaluate DESIGN (a design file, or a grammar with --rules/--indices)."""
    from rgdsl.cli.paths import atomic_output, check_output, write_text
    from rgdsl.cli.progress_columns import ControlStepsColumn
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from rgdsl.app.assignments import parse_assignments
    from rgdsl.app.designs import design_arg
    from rgdsl.app.replays import REWARD_SCALE, forward_speed_of, write_video_of
    from rgdsl.exec import evaluate

    overrides = parse_assignments(sets, "--set")
    if old_threads is not None:
        if threads is not None:
            raise ConfigError("give the MuJoCo threads once, with --threads (-j is its old name).")
        click.echo(
            "note: -j in rgc eval is the old name of --threads (MuJoCo threads); -j counts "
            "jobs (evaluations at once), as in rgc search. Use --threads.",
            err=True,
        )
        threads = old_threads
    if output is not None:  # before the evaluation, so a bad path loses no result
        check_output(output, "-o")
    if video is not None:
        check_output(video, "--video", suffixes=(".gif", ".mp4"))
    if video is not None:  # the GL backend must be chosen before mujoco is imported
        from rgdsl.mjcf.render import select_gl_backend

        select_gl_backend()
    named = design_arg(design, rules, indices)
    graph, label = named.graph, named.label
    console = Console(stderr=True)
    with Progress(
        TextColumn("evaluating"),
        BarColumn(),
        ControlStepsColumn(),
        TimeElapsedColumn(),
        console=console,
        transient=True,
    ) as bar:
        task = bar.add_task("eval", total=None)

        def progress(done: int, total: int) -> None:
            bar.update(task, completed=done, total=total)

        result = evaluate(
            graph,
            terrain=terrain,
            profile=profile,
            overrides=overrides,
            seed=seed,
            nthread=threads,
            progress=progress,
            label=label,
            actuator=actuator,
            contact=contact,
        )
    if result.valid:
        click.echo(f"reward      {result.reward:.4f}  (valid)")
        speed = forward_speed_of(graph, terrain, result)
        click.echo(f"speed       {speed:+.3f} m/s forward  ({REWARD_SCALE})")
    else:
        click.echo(f"reward      invalid: {result.reason}")
    click.echo(f"terrain     {result.terrain}  profile {profile}  seed {seed}")
    click.echo(f"physics     actuator {actuator}  contact {contact}")
    nthread = result.config.get("nthread")
    click.echo(f"sim steps   {result.sim_steps:,}  ({result.steps_per_second:,.0f} steps/s)")
    click.echo(f"wall time   {result.wall_time:.2f} s on {nthread} thread(s)")
    if result.diverged_samples:
        click.echo(f"note        {result.diverged_samples} rollout(s) diverged and got weight 0")
    if output is not None:
        write_text(output, result.to_json(), "-o")
        click.echo(f"wrote {output}")
    if video is not None:
        with atomic_output(video, "--video") as temp:
            write_video_of(graph, terrain, result, temp)
        click.echo(f"wrote {video}")
