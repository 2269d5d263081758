"""Graph Heuristic Search (the paper's Algorithm 2) with the original's DiffPool GNN.

``GHSSearch`` and ``GHSConfig`` import torch when first touched; :mod:`.features` is numpy
only, so design spaces can compute GNN inputs without torch.
"""

from __future__ import annotations

from typing import Any

__all__ = ["GHSConfig", "GHSSearch"]


def __getattr__(name: str) -> Any:
    if name in __all__:
        from rgdsl.search.ghs import ghs

        return getattr(ghs, name)
    raise AttributeError(name)
