"""``rgc count``: how many distinct complete designs a grammar derives within N steps.

The count is exact (designs identified up to labelled isomorphism, each credited with its
minimal derivation length). Two methods:

- ``dp`` (default): generating polynomials over derivation trees
  (:func:`rgdsl.derive.count_dp.count_designs_dp`), no design is built; 40 steps of the
  standard grammar take well under a second. It first cross-checks itself against the state
  search for small budgets (``--verify-steps``). A grammar outside its class (see
  docs/count.md) falls back to the state search with a note saying why.
- ``states``: breadth-first search over distinct partial designs
  (:func:`rgdsl.derive.count.count_designs`), the reference; practical to ~10–12 steps. It is
  the only method for ``--first-match``.

The policy (which method, the fallback, the cross-checks) is :mod:`rgdsl.app.counting`.

``--enumerate`` also walks every derivation one by one (the naive reference, exponential: small
N only), lists the designs and checks that all methods agree.
"""

from __future__ import annotations

import time

import click
from rgdsl.cli.options import MAX_STEPS_LIMIT, STEPS

__all__ = ["count"]


def _fmt(counts: dict[int, int]) -> str:
    return ", ".join(f"{k}: {n}" for k, n in sorted(counts.items())) or "none"


@click.command("count")
@click.argument("grammar")
@click.option("--max-steps", type=STEPS, required=True, help="Step budget N.")
@click.option(
    "--method",
    type=click.Choice(["dp", "states"]),
    default=None,
    help="dp: generating polynomials (default; falls back to states outside its class); "
    "states: search over distinct partial designs (small N).",
)
@click.option(
    "--first-match",
    is_flag=True,
    help="Only each rule's first applicable match (the original search's actions; states only).",
)
@click.option(
    "--enumerate",
    "enumerate_",
    is_flag=True,
    help="List the designs and cross-check against naive enumeration (small N).",
)
@click.option(
    "--verify-steps",
    type=click.IntRange(0, MAX_STEPS_LIMIT),
    default=7,
    show_default=True,
    help="dp: first cross-check against the state search up to this many steps (0: skip).",
)
@click.option(
    "--max-states",
    type=click.IntRange(min=1),
    default=100_000,
    show_default=True,
    help="states: give up beyond this many distinct states (each costs ~1-2 ms).",
)
@click.option(
    "--max-memory",
    type=click.IntRange(min=1),
    default=2048,
    show_default=True,
    help="states: give up before the held partial designs take more MiB than this.",
)
def count(
    grammar: str,
    max_steps: int,
    method: str | None,
    first_match: bool,
    enumerate_: bool,
    verify_steps: int,
    max_states: int,
    max_memory: int,
) -> None:
    """Count the distinct complete designs GRAMMAR derives in at most --max-steps steps."""
    from rgdsl.app.counting import count as count_designs
    from rgdsl.app.counting import naive_check
    from rgdsl.app.grammars import load_grammar_arg

    g = load_grammar_arg(grammar)
    scope = "first match only" if first_match else "all matches"
    started = time.monotonic()

    def progress(depth: int, states: int) -> None:  # a long count says that it is moving
        if time.monotonic() - started > 2.0:
            click.echo(f"step {depth}/{max_steps}: {states} distinct states", err=True)

    def note(reason: str) -> None:
        click.echo(f"note: {reason}; counting with the state search instead", err=True)

    report = count_designs(
        g,
        max_steps,
        method=method,  # type: ignore[arg-type]
        first_match=first_match,
        enumerate=enumerate_,
        verify_steps=verify_steps,
        max_states=max_states,
        max_memory=max_memory * 2**20,
        progress=progress,
        note=note,
    )
    click.echo(
        f"{report.count} distinct complete designs of {g.name!r} within {max_steps} steps ({scope})"
    )
    click.echo(f"by minimal steps: {_fmt(report.by_steps)}")
    if report.dp is not None:
        click.echo(f"by links: {_fmt(report.dp.by_links)}")
        checked = _cross_check_note(report.dp.verified_up_to, report.dp.by_steps)
        click.echo(f"generating polynomials over {report.dp.hole_types} hole types; {checked}")
    if report.states is None:
        return
    click.echo(f"{report.states.states} distinct states explored")
    if not enumerate_:
        return
    naive = naive_check(g, report)
    designs = report.states.designs
    for h, steps in sorted(designs.items(), key=lambda kv: (len(kv[1] or ()), kv[0])):
        rules = " ".join(s.rule + ("" if s.match == 0 else f"@{s.match}") for s in steps or ())
        click.echo(f"{h[:16]}  {len(steps or ())} steps: {rules}")
    click.echo(
        f"naive enumeration: {naive.walked} derivations, {naive.designs} distinct complete "
        f"designs (told apart by isomorphism)"
    )
    click.echo("cross-check: OK")


def _cross_check_note(verified_up_to: int, by_steps: dict[int, int]) -> str:
    """What the cross-check compared. A check below the shortest design's length compared
    two empty counts, and "cross-checked up to 7 steps" then claimed more than it showed."""
    if verified_up_to < 0:
        return "not cross-checked"
    shortest = min(by_steps, default=None)
    if shortest is None or shortest > verified_up_to:
        needs = (
            f"the shortest design needs {shortest} steps"
            if shortest is not None
            else "there is no complete design within the budget"
        )
        more = f" (pass --verify-steps {shortest} to check it)" if shortest is not None else ""
        return (
            f"the cross-check against the state search (up to {verified_up_to} steps) compared "
            f"nothing: {needs}{more}"
        )
    checked = sum(c for k, c in by_steps.items() if k <= verified_up_to)
    return (
        f"cross-checked against the state search up to {verified_up_to} steps "
        f"({checked} design{'' if checked == 1 else 's'})"
    )
