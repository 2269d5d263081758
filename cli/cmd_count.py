"""``rgc count``: how many distinct complete designs a grammar derives within N steps.

The count is exact (designs identified up to labelled isomorphism) and computed by dynamic
programming over distinct derivation states (:func:`rgdsl.derive.count.count_designs`), not by
walking derivations. ``--enumerate`` also walks every derivation one by one (the naive
reference, exponential: small N only), lists the designs and checks that both agree.
"""

from __future__ import annotations

import click

from rgdsl.diag import DeriveError

__all__ = ["count"]


@click.command("count")
@click.argument("grammar")
@click.option("--max-steps", type=int, required=True, help="Step budget N.")
@click.option(
    "--first-match",
    is_flag=True,
    help="Only each rule's first applicable match (the original search's actions).",
)
@click.option(
    "--enumerate",
    "enumerate_",
    is_flag=True,
    help="List the designs and cross-check against naive enumeration (small N).",
)
@click.option(
    "--max-states",
    type=int,
    default=500_000,
    show_default=True,
    help="Give up beyond this many distinct states (each costs ~1-2 ms).",
)
def count(
    grammar: str, max_steps: int, first_match: bool, enumerate_: bool, max_states: int
) -> None:
    """Count the distinct complete designs GRAMMAR derives in at most --max-steps steps."""
    from rgdsl.cli.cmd_derive import load_grammar_arg

    from rgdsl.derive.count import count_designs, iter_derivations
    from rgdsl.derive.design import is_complete
    from rgdsl.derive.hashing import canonical_hash

    g = load_grammar_arg(grammar)
    mode = "first" if first_match else "all"
    result = count_designs(
        g, max_steps, mode=mode, keep_derivations=enumerate_, max_states=max_states
    )
    by = ", ".join(f"{k}: {n}" for k, n in sorted(result.by_steps.items())) or "none"
    click.echo(
        f"{result.count} distinct complete designs of {g.name!r} within {max_steps} "
        f"steps ({'first match only' if first_match else 'all matches'})"
    )
    click.echo(f"by minimal steps: {by}")
    click.echo(f"{result.states} distinct states explored")
    if not enumerate_:
        return
    naive: set[str] = set()
    walked = 0
    for _, G in iter_derivations(g, max_steps, mode=mode):
        walked += 1
        if is_complete(G):
            naive.add(canonical_hash(G))
    for h, steps in sorted(result.designs.items(), key=lambda kv: (len(kv[1] or ()), kv[0])):
        rules = " ".join(s.rule + ("" if s.match == 0 else f"@{s.match}") for s in steps or ())
        click.echo(f"{h[:16]}  {len(steps or ())} steps: {rules}")
    click.echo(f"naive enumeration: {walked} derivations, {len(naive)} distinct complete designs")
    if naive != set(result.designs):
        raise DeriveError(
            f"count mismatch: dynamic programming found {result.count} designs, naive "
            f"enumeration {len(naive)}; this is a bug in rgdsl, please report it"
        )
    click.echo("cross-check: OK")
