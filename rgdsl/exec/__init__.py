"""rgdsl.exec: evaluate designs (robot → MJCF → controller → result).

Write ``from rgdsl.exec import evaluate``; this package never imports the CLI.
"""

from __future__ import annotations

from rgdsl.exec.evaluate import EvalResult, build_model, evaluate, load_result, resolve_config

__all__ = ["EvalResult", "build_model", "evaluate", "load_result", "resolve_config"]
