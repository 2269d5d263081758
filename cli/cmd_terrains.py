"""``rgc terrains``: list the shipped terrains with a one-line description each."""

from __future__ import annotations

import click


@click.command("terrains")
@click.option("--paths", is_flag=True, help="Also print each terrain file's path.")
def terrains(paths: bool) -> None:
    """List shipped terrains. Use one with `--terrain NAME`, or pass a path to your own .toml."""
    from rgdsl.resources import resolve
    from rgdsl.terrain import list_terrains

    entries = list_terrains()
    width = max(len(name) for name, _ in entries)
    for name, description in entries:
        line = f"{name:<{width}}  {description}"
        if paths:
            line += f"  [{resolve('terrains', name)}]"
        click.echo(line)
