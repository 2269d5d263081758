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

``--enumerate`` also walks every derivation one by one (the naive reference, exponential: small
N only), lists the designs and checks that all methods agree.
"""

from __future__ import annotations

import time

import click
from rgdsl.cli.options import MAX_STEPS_LIMIT, STEPS

from rgdsl.diag import ConfigError, DeriveError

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
    from rgdsl.app.grammars import load_grammar_arg
    from rgdsl.derive.count import count_designs
    from rgdsl.derive.count_dp import NotDecomposableError, count_designs_dp

    if first_match and method == "dp":
        raise ConfigError(
            "--method dp counts the grammar's language (all matches); --first-match needs "
            "--method states"
        )
    g = load_grammar_arg(grammar)
    mode = "first" if first_match else "all"
    scope = "first match only" if first_match else "all matches"
    dp = None
    if not first_match and method != "states":
        try:
            dp = count_designs_dp(g, max_steps, verify_steps=verify_steps)
        except NotDecomposableError as exc:
            click.echo(f"note: {exc}; counting with the state search instead", err=True)
    if dp is not None:
        click.echo(
            f"{dp.count} distinct complete designs of {g.name!r} within {max_steps} steps ({scope})"
        )
        click.echo(f"by minimal steps: {_fmt(dp.by_steps)}")
        click.echo(f"by links: {_fmt(dp.by_links)}")
        checked = _cross_check_note(dp.verified_up_to, dp.by_steps)
        click.echo(f"generating polynomials over {dp.hole_types} hole types; {checked}")
        if not enumerate_:
            return

    started = time.monotonic()

    def progress(depth: int, states: int) -> None:  # a long count says that it is moving
        if time.monotonic() - started > 2.0:
            click.echo(f"step {depth}/{max_steps}: {states} distinct states", err=True)

    result = count_designs(
        g,
        max_steps,
        mode=mode,
        keep_derivations=enumerate_,
        max_states=max_states,
        max_memory=max_memory * 2**20,
        progress=progress,
    )
    if dp is None:
        click.echo(
            f"{result.count} distinct complete designs of {g.name!r} within {max_steps} "
            f"steps ({scope})"
        )
        click.echo(f"by minimal steps: {_fmt(result.by_steps)}")
    click.echo(f"{result.states} distinct states explored")
    if dp is not None and dp.by_steps != result.by_steps:
        raise DeriveError(
            f"count mismatch: generating polynomials give {_fmt(dp.by_steps)} designs by "
            f"minimal steps, the state search {_fmt(result.by_steps)}; this is a bug in rgdsl, "
            "please report it"
        )
    if not enumerate_:
        return
    _enumerate(g, max_steps, mode, result)


def _enumerate(g: object, max_steps: int, mode: str, result: object) -> None:
    """List the designs of ``result`` and check them against the naive derivation walk."""
    from rgdsl.derive.count import iter_derivations
    from rgdsl.derive.design import is_complete
    from rgdsl.derive.hashing import canonical_hash

    naive: set[str] = set()
    walked = 0
    for _, G in iter_derivations(g, max_steps, mode=mode):  # type: ignore[arg-type]
        walked += 1
        if is_complete(G):
            naive.add(canonical_hash(G))
    designs = result.designs  # type: ignore[attr-defined]
    for h, steps in sorted(designs.items(), key=lambda kv: (len(kv[1] or ()), kv[0])):
        rules = " ".join(s.rule + ("" if s.match == 0 else f"@{s.match}") for s in steps or ())
        click.echo(f"{h[:16]}  {len(steps or ())} steps: {rules}")
    click.echo(f"naive enumeration: {walked} derivations, {len(naive)} distinct complete designs")
    if naive != set(designs):
        raise DeriveError(
            f"count mismatch: the state search found {len(designs)} designs, naive "
            f"enumeration {len(naive)}; this is a bug in rgdsl, please report it"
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
