"""Progress-bar columns shared by commands that report MPPI control steps."""

from __future__ import annotations

from rich.progress import ProgressColumn, Task
from rich.text import Text


class ControlStepsColumn(ProgressColumn):
    """``12/128 control steps``, or ``warming up`` before the first step reports a total.

    MPPI's warm-up (the first, large batch of samples) runs before any control step, so the
    total is unknown then; printing it raw showed ``0/None control steps``.
    """

    def render(self, task: Task) -> Text:
        if task.total is None:
            return Text("warming up")
        return Text(f"{int(task.completed)}/{int(task.total)} control steps")
