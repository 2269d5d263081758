"""Ranges of the numeric options several commands share, refused by click before any work,
and the options that more than one command declares alike.

A value outside them is a usage error (exit 2) naming the option and the range, e.g.
``rgc derive --seed -5`` or ``rgc search --depth 100000000``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

import click

from rgdsl.lang.lower import MAX_STEPS_LIMIT
from rgdsl.mjcf.actuators import ACTUATOR_MODELS
from rgdsl.mjcf.contact import CONTACT_MODELS

__all__ = [
    "MAX_SEED",
    "MAX_STEPS_LIMIT",
    "SEED",
    "STEPS",
    "WORKERS",
    "actuator_option",
    "compose",
    "contact_option",
    "execution_options",
    "profile_option",
    "seed_option",
    "sets_option",
    "terrain_option",
    "threads_option",
]

F = TypeVar("F", bound=Callable[..., Any])

#: Seeds are stored with every result and seed each MPPI update (seed + sample): 31 bits keep
#: them exact everywhere (SQLite, JSON, numpy, the original's C++ ints).
MAX_SEED = 2**31 - 1

#: A seed: 0 to 2,147,483,647.
SEED = click.IntRange(0, MAX_SEED)

#: A number of derivation steps (or rules per design): 1 to the grammar language's own
#: ``max_steps`` limit, since no grammar can allow more.
STEPS = click.IntRange(1, MAX_STEPS_LIMIT)

#: Threads or worker processes: 1 to 1,024. Each is an OS thread or process; far more than
#: the machine has cores only slows the work down, and thousands exhaust the process table.
WORKERS = click.IntRange(1, 1024)


#: ``--actuator``: the joint motor model of an evaluation (part of a result and of a search
#: store's identity), declared once for ``rgc eval`` and ``rgc search``.
actuator_option = click.option(
    "--actuator",
    type=click.Choice(list(ACTUATOR_MODELS)),
    default="bullet",
    show_default=True,
    help="Joint motors: bullet (the original's motor law), servo (fixed-gain servo), "
    "constraint or clutch (the law as a constraint solved with the contacts; "
    "docs/fidelity.md).",
)


#: ``--contact``: the contact model of an evaluation (part of a result and of a search store's
#: identity), declared once for ``rgc eval``, ``rgc search`` and ``rgc export``.
contact_option = click.option(
    "--contact",
    type=click.Choice(list(CONTACT_MODELS)),
    default="mujoco",
    show_default=True,
    help="Contacts: mujoco (MuJoCo's soft contacts, pyramidal cone), elliptic (Coulomb circle "
    "+ noslip: closer to Bullet on ice, 1.5-10x dearer), hard or hard-noslip (Bullet's "
    "contact law; docs/fidelity.md).",
)


def seed_option(help: str | None = None) -> Callable[[F], F]:
    """``--seed``: 0 to :data:`MAX_SEED`, default 0; what it seeds is the command's ``help``."""
    return click.option("--seed", type=SEED, default=0, show_default=True, help=help)


def profile_option(help: str) -> Callable[[F], F]:
    """``--profile``: an MPPI profile by name, the choices read from the profiles table
    (:data:`rgdsl.control.profiles.PROFILES`), so a new profile is offered everywhere."""
    from rgdsl.control.profiles import PROFILES

    return click.option(
        "--profile",
        type=click.Choice(list(PROFILES)),
        default="paper",
        show_default=True,
        help=help,
    )


#: ``--set FIELD=VALUE``: an MPPI config field (:mod:`rgdsl.app.assignments`), repeatable.
sets_option = click.option(
    "--set",
    "sets",
    multiple=True,
    metavar="FIELD=VALUE",
    help="Override an MPPI config field, e.g. --set horizon=32 (repeatable).",
)

#: ``--terrain``: a shipped terrain name or a terrain .toml path.
terrain_option = click.option(
    "--terrain", default="flat", show_default=True, help="Terrain name or file."
)


def threads_option(help: str, limit: click.IntRange = WORKERS) -> Callable[[F], F]:
    """``--threads``: MuJoCo threads per evaluation. ``-j`` always counts jobs (evaluations
    at once, in worker processes), never threads. ``rgc search`` checks its own limit (jobs ×
    threads against the machine's cores, with the fix), so it passes a looser ``limit``."""
    return click.option("--threads", type=limit, default=None, help=help)


def compose(*decorators: Callable[[F], F]) -> Callable[[F], F]:
    """One decorator applying ``decorators`` in the order they are listed (as if stacked)."""

    def apply(f: F) -> F:
        for decorator in reversed(decorators):
            f = decorator(f)
        return f

    return apply


#: Where and how a search's evaluations run: ``--executor``, ``--threads``, ``--retries``,
#: ``--eval-timeout`` and ``--async`` (their meaning: :mod:`rgdsl.app.search_job`).
execution_options = compose(
    click.option(
        "--executor",
        default="process",
        show_default=True,
        help="Where evaluations run: an rgdsl.executors plug-in (process, ray, ...). "
        "With ray and RAY_ADDRESS set, evaluations go to that Ray cluster.",
    ),
    threads_option(
        "MuJoCo threads per evaluation (default: cores // -j locally, 1 on Ray); "
        "-j × --threads may not exceed this machine's cores with --executor process.",
        limit=click.IntRange(min=1),
    ),
    click.option(
        "--retries",
        type=click.IntRange(min=0),
        default=2,
        show_default=True,
        help="Run an evaluation whose worker died (killed, out of memory, segfault, lost node) "
        "again up to this many times before recording it as failed.",
    ),
    click.option(
        "--eval-timeout",
        type=click.FloatRange(min=0, min_open=True),
        default=None,
        metavar="SECONDS",
        help="Record an evaluation taking longer as failed (timed out) and replace its worker "
        "(default: no limit).",
    ),
    click.option(
        "--async",
        "asynchronous",
        is_flag=True,
        help="Propose a new design as soon as any evaluation finishes instead of waiting for "
        "the whole batch (keeps every worker busy; see docs/search.md on reproducibility).",
    ),
)
