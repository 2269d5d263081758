"""Keep MuJoCo from writing ``MUJOCO_LOG.TXT`` into the working directory.

MuJoCo's default warning handler prints each warning and appends it to ``MUJOCO_LOG.TXT`` in
the current directory. MPPI samples that blow up raise "Nan, Inf or huge value in QACC"
warnings from the rollout threads by the hundred; the controller already gives those samples
weight 0, and an episode that diverges comes back invalid with its reason, so the warnings
tell the user nothing and the log is a file written where nobody asked for one.

:func:`silence_mujoco_warnings` installs a no-op handler, once per process and only where no
handler is set, so an application that installed its own keeps it.
"""

from __future__ import annotations

__all__ = ["silence_mujoco_warnings"]


def _ignore(message: str) -> None:
    """MuJoCo's warning callback: the warning is already reflected in the result."""


def silence_mujoco_warnings() -> None:
    """Route MuJoCo's warnings nowhere unless the process already routes them somewhere."""
    import mujoco

    if mujoco.get_mju_user_warning() is None:
        mujoco.set_mju_user_warning(_ignore)
