"""What ``rgc eval``'s progress bar says before and during the control steps."""

from __future__ import annotations

import io

from rgdsl.cli.progress_columns import ControlStepsColumn
from rich.console import Console
from rich.progress import Progress


def _shown(total: int | None, done: int) -> str:
    console = Console(file=io.StringIO(), width=80, force_terminal=False)
    with Progress(ControlStepsColumn(), console=console, auto_refresh=False) as bar:
        task = bar.add_task("eval", total=total)
        bar.update(task, completed=done)
        return str(ControlStepsColumn().render(bar.tasks[task]))


def test_before_the_first_control_step_it_says_warming_up() -> None:
    assert _shown(None, 0) == "warming up"


def test_during_the_episode_it_counts_control_steps() -> None:
    assert _shown(128, 12) == "12/128 control steps"
