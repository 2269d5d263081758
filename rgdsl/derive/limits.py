"""The documented limits on derivations and design files, checked before work is done.

Deriving is linear per step in the size of the design (each rule application renumbers the
whole graph, as the original's node order requires), so a derivation of n nodes costs about
n² (2,000 nodes of a supercritical grammar: about 15 s on one core). A grammar with a rule
that makes several children can grow without end; these caps turn "runs for minutes, then
runs out of memory" into an immediate error that names the limit. ``docs/design-file.md``
lists them.
"""

from __future__ import annotations

__all__ = [
    "MAX_DERIVATION_STEPS",
    "MAX_DERIVED_NODES",
    "MAX_DESIGN_EDGES",
    "MAX_DESIGN_FILE_BYTES",
    "MAX_DESIGN_NODES",
    "MAX_JSON_DEPTH",
]

#: Steps of one derivation (replayed, random or rule by rule); the language caps a
#: grammar's ``max_steps`` at the same value (RG127).
MAX_DERIVATION_STEPS = 10_000
#: Nodes a derivation may grow a design to. The paper's designs have a few dozen.
MAX_DERIVED_NODES = 2_000
#: Nodes and edges of a design graph read from a design file (its robot unfolds into at most
#: ``rgdsl.robot.build.MAX_LINKS`` = 100,000 links).
MAX_DESIGN_NODES = 100_000
MAX_DESIGN_EDGES = 200_000
#: Size of a design file: a 100,000-node design is about 85 MB.
MAX_DESIGN_FILE_BYTES = 128 * 1024 * 1024
#: Nesting depth of a design file's JSON (the format itself needs 5).
MAX_JSON_DEPTH = 16
