"""Ranges of the numeric options several commands share, refused by click before any work,
and the options that more than one command declares alike.

A value outside them is a usage error (exit 2) naming the option and the range, e.g.
``rgc derive --seed -5`` or ``rgc search --depth 100000000``.
"""

from __future__ import annotations

import click

from rgdsl.lang.lower import MAX_STEPS_LIMIT

__all__ = ["MAX_SEED", "MAX_STEPS_LIMIT", "SEED", "STEPS", "WORKERS", "actuator_option"]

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
    type=click.Choice(["bullet", "servo"]),
    default="bullet",
    show_default=True,
    help="Joint motors: bullet (the original's motor law) or servo (fixed-gain servo).",
)
