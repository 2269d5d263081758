"""rgdsl.derive: compiled grammars, design graphs, matching, rewriting and derivations.

Depends on networkx only (no parser, no robot): rules can be built directly in Python.
"""

from __future__ import annotations

from rgdsl.derive.apply import apply_rule, rewrite
from rgdsl.derive.attrs import JointAttrs, LinkAttrs
from rgdsl.derive.bounds import CompletionBound
from rgdsl.derive.count import CountResult, count_designs
from rgdsl.derive.derivation import (
    Derivation,
    Step,
    derive,
    iter_derivation,
    iter_next_states,
    random_derivation,
    replay,
    replay_indices,
)
from rgdsl.derive.design import initial_graph, is_complete, nonterminals, ordered_edges
from rgdsl.derive.designfile import Design, load_design, save_design
from rgdsl.derive.grammar import ComponentType, Grammar, Symbol
from rgdsl.derive.hashing import (
    HASH_VERSION,
    INCREMENTAL_LIMIT,
    ExactKeyTable,
    canonical_hash,
    canonical_hash_reusing,
    carried_subtrees,
    hash_is_exact,
    same_design,
)
from rgdsl.derive.match import (
    Match,
    applicable_matches,
    applicable_rules,
    first_applicable_match,
    is_applicable,
    iter_matches,
)
from rgdsl.derive.rule import EdgeLabel, NodeLabel, PatternEdge, PatternNode, RhsEdge, RhsNode, Rule
from rgdsl.diag import DeriveError, NoMatchError

__all__ = [
    "HASH_VERSION",
    "INCREMENTAL_LIMIT",
    "CompletionBound",
    "ComponentType",
    "CountResult",
    "Derivation",
    "DeriveError",
    "Design",
    "EdgeLabel",
    "ExactKeyTable",
    "Grammar",
    "JointAttrs",
    "LinkAttrs",
    "Match",
    "NoMatchError",
    "NodeLabel",
    "PatternEdge",
    "PatternNode",
    "RhsEdge",
    "RhsNode",
    "Rule",
    "Step",
    "Symbol",
    "applicable_matches",
    "applicable_rules",
    "apply_rule",
    "canonical_hash",
    "canonical_hash_reusing",
    "carried_subtrees",
    "count_designs",
    "derive",
    "first_applicable_match",
    "hash_is_exact",
    "initial_graph",
    "is_applicable",
    "is_complete",
    "iter_derivation",
    "iter_matches",
    "iter_next_states",
    "load_design",
    "nonterminals",
    "ordered_edges",
    "random_derivation",
    "replay",
    "replay_indices",
    "rewrite",
    "same_design",
    "save_design",
]
