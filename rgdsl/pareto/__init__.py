"""rgdsl.pareto: designs that are good on several terrains at once (the paper's §9.2).

:mod:`~rgdsl.pareto.front` computes exact Pareto fronts of reward vectors;
:mod:`~rgdsl.pareto.table` reads a results store's per-terrain rewards as one table and finds the
front of every pair of terrains and of all of them; :mod:`~rgdsl.pareto.plot` draws the pairs
with the front highlighted and its designs as thumbnails.
"""

from __future__ import annotations

from rgdsl.pareto.front import dominates, pareto_front

__all__ = ["dominates", "pareto_front"]
