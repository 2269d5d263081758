"""``rgc report``: one self-contained HTML page of a results store (:mod:`rgdsl.report`).

The page embeds every picture, so it can be mailed or archived and opens offline. Its
time-lapses re-evaluate the pictured designs (the store keeps rewards, not controls): with the
paper profile that is about a minute per gait, so ``--gaits 0`` writes a report without
simulating anything.
"""

from __future__ import annotations

from pathlib import Path

import click


@click.command("report")
@click.argument("store_path", metavar="STORE", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    default=Path("report.html"),
    show_default=True,
    help="The HTML file to write.",
)
@click.option(
    "-k",
    "--top",
    type=click.IntRange(0, 100),
    default=5,
    show_default=True,
    help="Top designs shown, each with a still of its start pose.",
)
@click.option(
    "--gaits",
    type=click.IntRange(0, 100),
    default=3,
    show_default=True,
    help="Of those, how many get a time-lapse of their gait (each is re-evaluated once per "
    "terrain; 0: simulate nothing).",
)
@click.option(
    "--frames",
    type=click.IntRange(1, 32),
    default=6,
    show_default=True,
    help="Instants in each time-lapse.",
)
@click.option(
    "--no-render",
    is_flag=True,
    help="Leave out every MuJoCo picture (stills and time-lapses); plots and tables remain.",
)
def report(
    store_path: Path, output: Path, top: int, gaits: int, frames: int, no_render: bool
) -> None:
    """Write one self-contained HTML report (plots, tables, renders, gaits) of STORE."""
    from rgdsl.cli.paths import atomic_output, check_output

    from rgdsl.report import PictureSize, ReportOptions, build_report
    from rgdsl.report.contents import read_run

    check_output(output, "-o", suffixes=(".html", ".htm"))
    read_run(store_path)  # a store with nothing to report is refused before any work
    render = not no_render and top > 0
    if render:
        from rgdsl.mjcf.render import RenderUnavailable, select_gl_backend

        try:
            select_gl_backend()
        except RenderUnavailable as err:
            click.echo(f"note: {err} The report is written without pictures.", err=True)
            render = False
    options = ReportOptions(
        top=top, gaits=min(gaits, top), pictures=PictureSize(frames=frames), render=render
    )
    text = build_report(
        store_path, options, progress=lambda message: click.echo(message + "...", err=True)
    )
    with atomic_output(output, "-o") as temp:
        Path(temp).write_text(text, encoding="utf-8")
    click.echo(f"wrote {output} ({len(text.encode()) / 1024:,.0f} KiB)")
