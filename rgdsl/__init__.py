"""rgdsl: robot design with graph grammars (RoboGrammar's method, on MuJoCo).

The pipeline, one subpackage per stage, data flowing one way:

- :mod:`rgdsl.lang` — the ``.rg`` language: parse, compile, check, format, import DOT
- :mod:`rgdsl.derive` — the compiled grammar, rewriting, derivations, design identity, files
- :mod:`rgdsl.robot` — the kinematic tree a complete design unfolds into
- :mod:`rgdsl.terrain` — declarative terrain files
- :mod:`rgdsl.mjcf` — MuJoCo models (MJCF) of robots on terrains, rendering
- :mod:`rgdsl.control` — MPPI and the paper's reward, on any MuJoCo model
- :mod:`rgdsl.exec` — evaluating a design: robot → MJCF → controller → result
- :mod:`rgdsl.search` / :mod:`rgdsl.store` — design search backends and the results store

Subpackages are imported explicitly (``from rgdsl.lang import load_grammar``) so that a light
use, such as checking a grammar, never loads MuJoCo or torch.
"""

from __future__ import annotations

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("rgdsl")
except PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0.0.0"

__all__ = ["__version__"]
