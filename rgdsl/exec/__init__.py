"""rgdsl.exec: evaluate designs (robot → MJCF → controller → result).

Write ``from rgdsl.exec import evaluate``; this package never imports the CLI.
"""

from __future__ import annotations

from rgdsl.exec.evaluate import EvalResult, evaluate, load_result

__all__ = ["EvalResult", "evaluate", "load_result"]
