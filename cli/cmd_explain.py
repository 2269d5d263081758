"""``rgc explain CODE``: the long explanation of a diagnostic code, like ``rustc --explain``.

Prints what the code means, a minimal example that produces it, and how to fix it (the pages
of :mod:`rgdsl.lang.explain`). ``rgc explain --list`` lists every code with its title. An
unknown code is a usage error (exit 2) that names the nearest known codes.
"""

from __future__ import annotations

import click


def _near(code: str, codes: list[str]) -> list[str]:
    """Codes one character away from ``code`` (with O/o read as 0 and I/l as 1 first)."""
    wanted = code.strip().upper().translate(str.maketrans("OIL", "011"))
    if wanted.isdigit():
        wanted = f"RG{wanted}"
    if wanted in codes:
        return [wanted]
    same_length = [c for c in codes if len(c) == len(wanted)]
    return [c for c in same_length if sum(a != b for a, b in zip(c, wanted, strict=True)) == 1][:5]


@click.command(
    "explain", short_help="Explain a diagnostic CODE: what it means, a bad example and the fix."
)
@click.argument("code", required=False)
@click.option("--list", "list_codes", is_flag=True, help="List every code with its title.")
def explain(code: str | None, list_codes: bool) -> None:
    """Explain diagnostic CODE (e.g. RG201): its meaning, an example and the fix."""
    from rgdsl.lang.explain import all_pages, page

    pages = all_pages()
    if list_codes:
        for p in pages.values():
            click.echo(f"{p.code}  {p.title}")
        return
    if not code:
        raise click.UsageError("give a code, e.g. `rgc explain RG201`, or --list")
    found = page(code)
    if found is None:
        near = _near(code, list(pages))
        hint = f" Did you mean {', '.join(near)}?" if near else ""
        raise click.BadParameter(
            f"no diagnostic code {code!r}.{hint} `rgc explain --list` lists them all.",
            param_hint="CODE",
        )
    click.echo(found.text.rstrip("\n"))
