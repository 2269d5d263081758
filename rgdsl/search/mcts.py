"""Monte Carlo tree search with UCT-RAVE on the *maximum* reward (docs/compatibility.md §6.3).

Terms
-----
node
    Statistics for one design, keyed by its exact design hash, so every rule sequence that
    reaches the same design shares one node (transpositions). Unlike the original's
    order-independent C++ hash, the key never merges two different designs (§6.4).
Q, AMAF
    Per action: visit count, reward sum and reward **max**; AMAF counts every iteration that
    took the action at the node *or later* in the playout (all-moves-as-first).
UCT score of a tried action
    ``(1 - β)·Q_max + β·AMAF_max + sqrt(2 ln N_s / N_{s,a})`` with ``β = sqrt(k / (3 N_s + k))``,
    ``k = amaf_threshold = 10``. Untried actions score +∞ and ties go to the lowest rule index
    (Python's ``max``), so expansion order is deterministic.

One iteration: select from the root while the state is in the tree (the available actions are
the applicable rules minus those leading to a blocked node); add the first state not in the
tree; from it run playouts (the first action by UCT, the rest uniformly random) until one gives
a valid result, or block the node after ``max_tries`` failures and select again; back the
result up through every playout state in the tree but the last.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from rgdsl.search import checkpoint as ck
from rgdsl.search.base import Outcome, Proposal, SearchBackend
from rgdsl.search.space import DesignState
from rgdsl.settings import bounded, check_bounds

__all__ = ["MCTSConfig", "MCTSSearch", "TreeNode"]


@dataclass(frozen=True)
class MCTSConfig:
    """``max_tries``: failed playouts before a node is blocked (the code's 1000, the paper's
    100); ``amaf_threshold``: the RAVE constant k in β."""

    max_tries: int = bounded(1000, 1)
    amaf_threshold: float = bounded(10.0, 0.0)

    def __post_init__(self) -> None:
        check_bounds(self, "MCTS setting")


@dataclass
class TreeNode:
    """Statistics of one design (see the module docstring)."""

    visit_count: int = 0
    result_sum: float = 0.0
    result_max: float = -math.inf
    action_visits: dict[int, int] = field(default_factory=dict)
    action_sums: dict[int, float] = field(default_factory=dict)
    action_maxes: dict[int, float] = field(default_factory=dict)
    amaf_visits: dict[int, int] = field(default_factory=dict)
    amaf_sums: dict[int, float] = field(default_factory=dict)
    amaf_maxes: dict[int, float] = field(default_factory=dict)
    blocked: bool = False


def _bump(
    visits: dict[int, int],
    sums: dict[int, float],
    maxes: dict[int, float],
    action: int,
    result: float,
) -> None:
    visits[action] = visits.get(action, 0) + 1
    sums[action] = sums.get(action, 0.0) + result
    maxes[action] = max(maxes.get(action, -math.inf), result)


class MCTSSearch(SearchBackend):
    """UCT-RAVE with transpositions, rejection sampling and blocking (module docstring)."""

    name = "mcts"
    Config = MCTSConfig
    default_checkpoint_every = 10  # the tree grows; saving it every iteration is O(n^2)

    def __init__(self, space: Any, config: MCTSConfig | None = None, *, seed: int = 0):
        super().__init__(space, config, seed=seed)
        self.nodes: dict[str, TreeNode] = {}
        self.nblocked = 0
        self.leaf: list[DesignState] | None = None  # selection path, root first
        self.leaf_actions: list[int] = []
        self.leaf_serial = 0
        self.tries = 0
        #: virtual losses of the proposals out: node key -> action -> count (empty whenever
        #: nothing is in flight, so never part of a checkpoint)
        self.virtual: dict[str, dict[int, int]] = {}

    # -- policy -------------------------------------------------------------------------

    def uct_score(
        self, node: TreeNode, action: int, virtual: dict[int, int] | None = None
    ) -> float:
        """The module's score, with ``virtual`` losses: playouts through this action still
        out on workers count as visits that scored nothing yet, so N designs proposed before
        any comes back spread over the actions instead of all taking the best one. An action
        with only virtual visits ranks below every other (it is being tried already)."""
        n_sa = node.action_visits.get(action, 0)
        v_sa = virtual.get(action, 0) if virtual else 0
        if n_sa == 0:
            return -math.inf if v_sa else math.inf
        k = self.config.amaf_threshold
        n_s = node.visit_count + (sum(virtual.values()) if virtual else 0)
        beta = math.sqrt(k / (3 * n_s + k))
        q = (1 - beta) * node.action_maxes[action] + beta * node.amaf_maxes.get(action, -math.inf)
        return q + math.sqrt(2 * math.log(n_s) / (n_sa + v_sa))

    def select_action(self, state: DesignState) -> tuple[int, DesignState] | None:
        """The action to take at ``state`` and the state it leads to, or None if none is left."""
        actions = self.space.actions(state)
        nexts: dict[int, DesignState] = {}
        if self.nblocked:
            for a in actions:
                nexts[a] = self.space.step(state, a)
            actions = [
                a
                for a in actions
                if not (nexts[a].key in self.nodes and self.nodes[nexts[a].key].blocked)
            ]
        if not actions:
            return None
        node = self.nodes.get(state.key)
        if node is not None:
            virtual = self.virtual.get(state.key)
            action = max(actions, key=lambda a: self.uct_score(node, a, virtual))
        else:
            action = actions[int(self.rng.integers(len(actions)))]
        nxt = nexts.get(action)
        return action, (nxt if nxt is not None else self.space.step(state, action))

    # -- one iteration, as a state machine over propose/observe -------------------------

    def _select_and_expand(self) -> None:
        state = self.space.initial()
        path, actions = [state], []
        while state.key in self.nodes:
            choice = self.select_action(state)
            if choice is None:
                break
            action, state = choice
            path.append(state)
            actions.append(action)
        self.nodes.setdefault(state.key, TreeNode())
        self.leaf, self.leaf_actions, self.tries = path, actions, 0
        self.leaf_serial += 1

    def _fail(self) -> bool:
        """Count a failed playout; block the leaf after max_tries. False if the root is blocked."""
        self.tries += 1
        if self.tries < self.config.max_tries:
            return True
        assert self.leaf is not None
        node = self.nodes[self.leaf[-1].key]
        node.blocked = True
        self.nblocked += 1
        self.leaf = None
        return len(self.leaf_actions) > 0

    def propose(self) -> Proposal | None:
        while True:
            if self.leaf is None:
                if self.nodes.get(self.space.initial().key, TreeNode()).blocked:
                    return None
                self._select_and_expand()
            assert self.leaf is not None
            states, actions = list(self.leaf), list(self.leaf_actions)
            while (choice := self.select_action(states[-1])) is not None:
                actions.append(choice[0])
                states.append(choice[1])
            if self.space.is_complete(states[-1]):
                losses = [
                    (s.key, a) for s, a in zip(states, actions, strict=False) if s.key in self.nodes
                ]
                for key, a in losses:
                    counts = self.virtual.setdefault(key, {})
                    counts[a] = counts.get(a, 0) + 1
                info = {
                    "_keys": [s.key for s in states],
                    "_actions": actions,
                    "_leaf": self.leaf_serial,
                    "_virtual": losses,
                }
                return Proposal(states[-1], self.iterations_done, info)
            if not self._fail():
                return None

    def observe(self, proposal: Proposal, outcome: Outcome) -> None:
        for key, a in proposal.info.get("_virtual", ()):
            counts = self.virtual[key]
            counts[a] -= 1
            if not counts[a]:
                del counts[a]
                if not counts:
                    del self.virtual[key]
        if proposal.iteration != self.iterations_done:
            return  # a batch-mate of an iteration that has already ended
        if not outcome.valid:
            if proposal.info["_leaf"] == self.leaf_serial and self.leaf is not None:
                self._fail()
            return
        self._backpropagate(proposal.info["_keys"], proposal.info["_actions"], outcome.reward)
        self.iterations_done += 1
        self.leaf = None

    def _backpropagate(self, keys: list[str], actions: list[int], result: float) -> None:
        for i, key in enumerate(keys[:-1]):
            node = self.nodes.get(key)
            if node is None:
                continue
            node.visit_count += 1
            node.result_sum += result
            node.result_max = max(node.result_max, result)
            _bump(node.action_visits, node.action_sums, node.action_maxes, actions[i], result)
            for a in set(actions[i:]):
                _bump(node.amaf_visits, node.amaf_sums, node.amaf_maxes, a, result)

    # -- checkpoint ---------------------------------------------------------------------

    def get_state(self) -> dict[str, Any]:
        return {
            "nodes": {key: _node_data(node) for key, node in self.nodes.items()},
            "nblocked": self.nblocked,
            "leaf": None if self.leaf is None else [list(s.rules) for s in self.leaf],
            "leaf_actions": list(self.leaf_actions),
            "leaf_serial": self.leaf_serial,
            "tries": self.tries,
        }

    def set_state(self, state: dict[str, Any]) -> None:
        from rgdsl.diag import DeriveError
        from rgdsl.search.space import replay

        nrules = len(self.space.rule_names)
        raw_nodes = ck.as_dict(ck.field(state, "nodes", "state"), "state.nodes")
        nodes = {
            key: _node_from(value, f"state.nodes[{key!r}]", nrules)
            for key, value in raw_nodes.items()
        }
        paths = ck.field(state, "leaf", "state")
        leaf = None
        if paths is not None:
            leaf = []
            for i, rules in enumerate(ck.as_list(paths, "state.leaf")):
                where = f"state.leaf[{i}]"
                indices = [
                    ck.as_int(r, f"{where}[{j}]", low=0, high=nrules)
                    for j, r in enumerate(ck.as_list(rules, where))
                ]
                try:
                    leaf.append(replay(self.space, indices))
                except DeriveError as err:
                    raise ck.CheckpointError(f"{where}: {err}") from None
        actions = [
            ck.as_int(a, f"state.leaf_actions[{i}]", low=0, high=nrules)
            for i, a in enumerate(
                ck.as_list(ck.field(state, "leaf_actions", "state"), "state.leaf_actions")
            )
        ]
        counts = {
            name: ck.as_int(ck.field(state, name, "state"), f"state.{name}", low=0)
            for name in ("nblocked", "leaf_serial", "tries")
        }
        self.nodes = nodes
        self.leaf, self.leaf_actions = leaf, actions
        self.nblocked, self.leaf_serial, self.tries = (
            counts["nblocked"],
            counts["leaf_serial"],
            counts["tries"],
        )


def _node_data(node: TreeNode) -> list[Any]:
    """``[visits, sum, max, blocked, [[a, n, sum, max]...], [[a, n, sum, max]...] (AMAF)]``:
    the three per-action dicts of each kind always share their keys (:func:`_bump`)."""
    return [
        node.visit_count,
        node.result_sum,
        node.result_max,
        node.blocked,
        [[a, n, node.action_sums[a], node.action_maxes[a]] for a, n in node.action_visits.items()],
        [[a, n, node.amaf_sums[a], node.amaf_maxes[a]] for a, n in node.amaf_visits.items()],
    ]


def _node_from(value: Any, where: str, nrules: int) -> TreeNode:
    visits, total, best, blocked, acts, amaf = ck.as_list(value, where, length=6)
    node = TreeNode(
        visit_count=ck.as_int(visits, f"{where}[0]", low=0),
        result_sum=ck.as_float(total, f"{where}[1]", nonfinite=True),
        result_max=ck.as_float(best, f"{where}[2]", nonfinite=True),
        blocked=ck.as_bool(blocked, f"{where}[3]"),
    )
    for column, rows, (n_of, sum_of, max_of) in (
        (4, acts, (node.action_visits, node.action_sums, node.action_maxes)),
        (5, amaf, (node.amaf_visits, node.amaf_sums, node.amaf_maxes)),
    ):
        for i, row in enumerate(ck.as_list(rows, f"{where}[{column}]")):
            at = f"{where}[{column}][{i}]"
            a, n, total, best = ck.as_list(row, at, length=4)
            action = ck.as_int(a, f"{at}[0]", low=0, high=nrules)
            n_of[action] = ck.as_int(n, f"{at}[1]", low=1)
            sum_of[action] = ck.as_float(total, f"{at}[2]", nonfinite=True)
            max_of[action] = ck.as_float(best, f"{at}[3]", nonfinite=True)
    return node
