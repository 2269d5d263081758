"""Graph Heuristic Search: the paper's Algorithm 2 as the original code runs it
(docs/compatibility.md §6.5).

One iteration ``i`` of ``N`` (``num_iterations``):

1. ``ε(i) = ε1 + (ε0 − ε1)·exp(−(i/N)/decay)``, and ``ε_sample(i)`` likewise. With probability
   ``ε_sample`` draw one candidate, otherwise ``K = num_samples`` (the code's form of the
   paper's second ε-greedy step).
2. Each candidate is derived from the initial graph: at every step, with probability ε a uniform
   random applicable rule, otherwise ``argmax_a V(P(s, a))`` over all next states. The K walks
   advance in lockstep, so every greedy step of a round, all next states of all walks, is ONE
   padded batch. A walk that ends incomplete (no action, depth limit) is regenerated.
3. Keep the candidate with the highest predicted ``V`` (one batch) and propose it.
4. The outcome's reward, or ``invalid_reward`` (−2) for an invalid design, updates
   ``V̂[key(s)] = max(V̂[key(s)], r)`` for every state of the candidate's derivation, initial
   graph to final design; unseen states join the FIFO states pool.
5. ``opt_iter`` Adam steps, each on ``min(|pool|, batch_size)`` pool states drawn without
   replacement, minimising the MSE between ``V(s)`` and ``V̂[key(s)]``.

Differences from the original, on purpose:

- A walk never steps to a state that cannot be finished within the depth limit
  (``prune_unfinishable``, by the admissible bound of :mod:`rgdsl.derive.bounds`); the
  original takes such steps and regenerates the walk when it ends incomplete. A value network
  rates partial designs highly (their V̂ is the best of all their descendants), so once ε is
  small the original's greedy walks run to the depth limit and are regenerated over and over:
  on the standard grammar with ε decaying over 60 iterations, the first 40 made 358 failed
  walks for 370 candidates, 1 s of design time per candidate. ``prune_unfinishable=False``
  restores the original.
- States are keyed by the *exact* design hash (the original's hash merges some different
  designs, §6.4).
- A design the evaluator rejects (self-collision) is scored −2 by step 4 rather than
  regenerated before evaluation (the evaluator sits outside search).

With ``-j N`` (:meth:`GHSSearch.plan`), N > 1, one design phase proposes N designs and
one learning phase follows every N outcomes, so the driver's cost per evaluation falls about
N-fold and one driver keeps many workers busy (docs/search.md, "Parallelism and scale-out"):

- Design: ε and ε_sample are those of the phase's first iteration. Each of the N slots draws
  ε_sample as in step 1: an *exploring* slot takes one walk of its own; the *exploiting* slots
  share ``max(K, WALKS_PER_PROPOSAL · m)`` walks (``m`` of them) and take the ``m`` best
  distinct candidates by predicted ``V``. All walks of the phase advance in lockstep (one
  forward pass per round). A design already taken by the phase is not proposed again: its
  slot walks again, up to ``DISTINCT_ROUNDS`` more rounds, then once with ε = 1 (greedy
  walks from one network converge on few designs; a repeat would teach little), and only
  then repeats a design. A proposal's ``epsilon`` is the one its walk used.
  The N designs wait in a queue (checkpointed) and go out as the driver asks for them, so in
  ``--async`` mode a proposal may come from a network up to N outcomes old.
- Learning: every outcome updates V̂ and the pool at once (step 4); step 5's ``opt_iter``
  Adam steps run once every N outcomes, so ``opt_iter`` counts steps per *batch* of N
  evaluations (per iteration only at ``-j 1``). A training record's ``loss`` is the latest
  learning phase's.

``-j 1`` is the algorithm above, unchanged.

Numerics are float32 by default, with Adam's fused kernel: about half the learning phase's
and the network's time of the original's float64 (``torch.set_default_dtype(float64)``),
with the same learning curves over seeds (docs/search.md, "GHS's learning phase");
``dtype="float64"`` is the original's numerics, exactly. The proposals of the two leave each
other within a few iterations, as a near tie between two predicted values falls the other
way. A store started in float64 resumes in float64 (``rgdsl.app.search_job``). torch uses
``num_threads`` threads (the original: 1), which also keeps runs reproducible.
"""

from __future__ import annotations

import gc
import math
from collections import OrderedDict, deque
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any

import numpy as np
import torch

from rgdsl.diag import ConfigError, DeriveError
from rgdsl.search import checkpoint as ck
from rgdsl.search.base import Outcome, Proposal, SearchBackend
from rgdsl.search.ghs.gnn import ValueNet, pad_batch
from rgdsl.search.space import DesignState, replay
from rgdsl.settings import bounded, check_bounds
from rgdsl.store import TrainingRecord

__all__ = ["GHSConfig", "GHSSearch", "epsilon_schedule"]

#: with -j N, the exploiting slots of a design phase share this many walks each (at least K)
WALKS_PER_PROPOSAL = 2
#: with -j N, rounds of walks a slot gets to find a design the phase has not already taken
DISTINCT_ROUNDS = 3
#: at most this many graphs per forward pass (a -j 128 design phase scores ~10^5 at once)
FORWARD_CHUNK = 4096
#: training-pool states whose GNN inputs are kept (about 10 kB each for standard-grammar
#: designs; a 2000-iteration run pools some 60,000), apart from the design phase's cache
POOL_INPUTS = 50_000


@dataclass(frozen=True)
class GHSConfig:
    """Hyperparameters, defaulting to the paper's Table 1 and the code's argument list."""

    num_iterations: int = bounded(2000, 1)
    eps_start: float = bounded(1.0, 0.0, 1.0)
    eps_end: float = bounded(0.1, 0.0, 1.0)
    eps_decay: float = bounded(0.3, 0.0, low_open=True)
    eps_sample_start: float = bounded(1.0, 0.0, 1.0)
    eps_sample_end: float = bounded(0.1, 0.0, 1.0)
    eps_sample_decay: float = bounded(0.3, 0.0, low_open=True)
    num_samples: int = bounded(16, 1)
    opt_iter: int = bounded(25, 0)
    batch_size: int = bounded(32, 1)
    lr: float = bounded(1e-4, 0.0, low_open=True)
    states_pool_capacity: int = bounded(10_000_000, 1)
    max_nodes: int = bounded(80, 1)
    invalid_reward: float = bounded(-2.0)
    max_candidate_tries: int = bounded(1000, 1)
    #: skip next states that cannot be finished within the depth limit (see the module notes)
    prune_unfinishable: bool = True
    #: the network's numerics: "float32" (fast) or "float64" (the original's, exactly)
    dtype: str = "float32"
    num_threads: int = bounded(1, 1)
    #: GNN inputs kept in memory (about 10 kB each for standard-grammar designs)
    feature_cache: int = bounded(20_000, 0)
    #: states whose children are kept (each holds every next design graph)
    transition_cache: int = bounded(1_000, 0)

    def __post_init__(self) -> None:
        check_bounds(self, "GHS setting")


def epsilon_schedule(i: int, n: int, start: float, end: float, decay: float) -> float:
    """``end + (start − end)·exp(−(i/n)/decay)``.

    Examples
    --------
    >>> round(epsilon_schedule(0, 2000, 1.0, 0.1, 0.3), 6)
    1.0
    >>> round(epsilon_schedule(600, 2000, 1.0, 0.1, 0.3), 6)  # i/N = decay: 0.1 + 0.9/e
    0.431091
    """
    return end + (start - end) * math.exp(-(i / n) / decay)


class GHSSearch(SearchBackend):
    """Graph Heuristic Search with the original's DiffPool value network (module docstring)."""

    name = "ghs"
    Config = GHSConfig
    default_checkpoint_every = 10

    def __init__(self, space: Any, config: GHSConfig | None = None, *, seed: int = 0):
        super().__init__(space, config, seed=seed)
        cfg = self.config
        if cfg.dtype not in ("float32", "float64"):
            raise ConfigError(f"GHS dtype must be 'float32' or 'float64', not {cfg.dtype!r}")
        self.dtype = getattr(torch, cfg.dtype)
        torch.set_num_threads(cfg.num_threads)
        with torch.random.fork_rng():
            torch.manual_seed(seed)
            self.model = ValueNet(space.feature_width, max_nodes=cfg.max_nodes).to(self.dtype)
        # float32 runs Adam's fused kernel (one call per step instead of ~10 per parameter;
        # last-bit differences, measured with the dtype); float64 keeps the original's loop
        fused = True if cfg.dtype == "float32" else None
        self.optimizer = torch.optim.Adam(self.model.parameters(), lr=cfg.lr, fused=fused)
        self.vhat: dict[str, float] = {}
        self.pool: deque[tuple[str, tuple[int, ...]]] = deque(maxlen=cfg.states_pool_capacity)
        self._features: OrderedDict[str, tuple[torch.Tensor, torch.Tensor]] = OrderedDict()
        self._transitions: OrderedDict[str, tuple[DesignState, list[DesignState]]] = OrderedDict()
        self._values: dict[str, float] = {}  # V under the current weights (cleared on training)
        # the pool's GNN inputs, adjacency as bool (see _pool_input)
        self._pool_inputs: OrderedDict[str, tuple[torch.Tensor, torch.Tensor]] = OrderedDict()
        self.invalid_candidates = 0
        self._pending = 0
        self.workers = 1  # -j: proposals per design phase, outcomes per learning phase
        self._queue: deque[tuple[DesignState, dict[str, Any]]] = deque()  # designed, not out
        self._unlearned = 0  # outcomes since the last learning phase
        self._last_loss = 0.0

    def plan(self, workers: int) -> None:
        """Design ``workers`` proposals per design phase and learn once per ``workers``
        outcomes (module docstring); ``workers=1`` is the paper's algorithm."""
        if workers < 1:
            raise ConfigError(f"GHS needs at least one worker, not {workers}")
        self.workers = workers

    # -- schedule and value function ----------------------------------------------------

    def epsilons(self, i: int | None = None) -> tuple[float, float]:
        """(ε, ε_sample) at iteration ``i`` (default: the current one)."""
        cfg, i = self.config, self.iterations_done if i is None else i
        n = cfg.num_iterations
        return (
            epsilon_schedule(i, n, cfg.eps_start, cfg.eps_end, cfg.eps_decay),
            epsilon_schedule(i, n, cfg.eps_sample_start, cfg.eps_sample_end, cfg.eps_sample_decay),
        )

    def _feature(self, key: str, state: DesignState | None, rules: tuple[int, ...]) -> Any:
        hit = self._features.get(key)
        if hit is not None:
            self._features.move_to_end(key)
            return hit
        if state is None:
            state = replay(self.space, rules)
        x, adj = self.space.features(state)
        hit = (torch.as_tensor(x, dtype=self.dtype), torch.as_tensor(adj, dtype=self.dtype))
        self._features[key] = hit
        if len(self._features) > self.config.feature_cache:
            self._features.popitem(last=False)
        return hit

    def _keep_features(self, walk: list[DesignState]) -> None:
        """Compute the GNN inputs of a proposal's derivation while its states are at hand:
        its states join the training pool, and a state reached by a random step has none yet,
        so the learning phase would re-derive it from its rules (about 30 times the cost)."""
        for state in walk:
            self._feature(state.key, state, state.rules)

    def _forward(
        self, items: list[tuple[str, DesignState | None, tuple[int, ...]]]
    ) -> torch.Tensor:
        if len(items) > FORWARD_CHUNK:  # bounded memory; only -j N phases get this big
            return torch.cat(
                [
                    self._forward(items[at : at + FORWARD_CHUNK])
                    for at in range(0, len(items), FORWARD_CHUNK)
                ]
            )
        graphs = [self._feature(k, s, r) for k, s, r in items]
        x, adj, mask = pad_batch(graphs, self.dtype)
        return self.model.value(x, adj, mask)

    def predict(self, states: list[DesignState]) -> list[float]:
        """V(s) for each state under the current weights, in one batch (memoised per iteration)."""
        todo = [s for s in dict.fromkeys(s.key for s in states) if s not in self._values]
        if todo:
            by_key = {s.key: s for s in states}
            with torch.no_grad():
                values = self._forward([(k, by_key[k], by_key[k].rules) for k in todo])
            self._values.update(zip(todo, values.tolist(), strict=True))
        return [self._values[s.key] for s in states]

    # -- design phase -------------------------------------------------------------------

    def _candidates(self, eps: float, n: int) -> list[list[DesignState]]:
        """``n`` ε-greedy derivations (all their states), walked in lockstep so that one step's
        greedy choices for every walk are scored in ONE forward pass. A walk that ends
        incomplete starts again, at most ``max_candidate_tries`` times."""
        return [d for d in self._walks(eps, n) if d is not None]

    def _walks(self, eps: float, n: int) -> list[list[DesignState] | None]:
        """:meth:`_candidates` with ``None`` where a walk never finished (walk ``w`` stays at
        position ``w``, so a -j N design phase knows which slot each candidate is for)."""
        cfg, space = self.config, self.space
        walks = [[space.initial()] for _ in range(n)]
        tries = [0] * n
        done: list[list[DesignState] | None] = [None] * n
        active = list(range(n))
        while active:
            greedy: list[tuple[int, list[DesignState]]] = []
            going = []
            for w in active:
                state = walks[w][-1]
                if space.is_complete(state):
                    done[w] = walks[w]
                    continue
                if self.rng.random() < eps:
                    nxt = self._random_child(state)
                    if nxt is not None:
                        walks[w].append(nxt)
                        going.append(w)
                        continue
                else:
                    nexts = self._children(state)
                    if nexts:
                        greedy.append((w, nexts))
                        going.append(w)
                        continue
                self.invalid_candidates += 1  # a dead end: no step can finish this walk
                tries[w] += 1
                if tries[w] < cfg.max_candidate_tries:
                    walks[w] = [space.initial()]
                    going.append(w)
            if greedy:
                values = self.predict([s for _, nexts in greedy for s in nexts])
                at = 0
                for w, nexts in greedy:
                    best = int(np.argmax(values[at : at + len(nexts)]))
                    walks[w].append(nexts[best])
                    at += len(nexts)
            active = going
        return done

    def _finishable(self, state: DesignState) -> bool:
        if not self.config.prune_unfinishable:
            return True
        return state.depth + self.space.min_steps_to_complete(state) <= self.space.max_depth

    def _random_child(self, state: DesignState) -> DesignState | None:
        """A uniformly random next state among the finishable ones, stepping only as many
        actions as it takes to find one (a random step needs no other next state)."""
        actions = self.space.actions(state)
        for j in self.rng.permutation(len(actions)):
            nxt = self.space.step(state, actions[int(j)])
            if self._finishable(nxt):
                return nxt
        return None

    def _children(self, state: DesignState) -> list[DesignState]:
        """Every next state of ``state``, in action order (cached: rewriting is deterministic,
        and a greedy walk that ends incomplete is regenerated along the same path).

        A state reached by other rules (as many) is served from the cache too when its graph
        is the cached one node for node and edge for edge (rule orders that commute often
        build the same graph): its next graphs are then the same, only their rules differ.
        The same *design* with nodes in another order is not enough, since a step applies a
        rule at its first match in node order."""
        hit = self._transitions.get(state.key)
        if hit is not None:
            seen, nexts = hit
            if seen.rules == state.rules:
                self._transitions.move_to_end(state.key)
                return nexts
            if seen.depth == state.depth and _same_graph(seen.graph, state.graph):
                self._transitions.move_to_end(state.key)
                return [DesignState(n.graph, (*state.rules, n.rules[-1]), n.key) for n in nexts]
        nexts = [self.space.step(state, a) for a in self.space.actions(state)]
        nexts = [n for n in nexts if self._finishable(n)]
        self._transitions[state.key] = (state, nexts)
        if len(self._transitions) > self.config.transition_cache:
            self._transitions.popitem(last=False)
        return nexts

    def propose(self) -> Proposal | None:
        """The next proposal: a design phase (module docstring), with Python's cyclic
        garbage collector paused (:func:`_collector_paused`)."""
        with _collector_paused():
            return self._propose()

    def _propose(self) -> Proposal | None:
        # with -j N, N proposals are in flight: they are iterations done, done+1, ...
        if self.workers > 1:
            if not self._queue:
                self._queue.extend(self._design(self.workers))
            if not self._queue:
                return None
            state, info = self._queue.popleft()
            self._pending += 1
            return Proposal(state, self.iterations_done + self._pending - 1, info)
        iteration = self.iterations_done + self._pending
        eps, eps_sample = self.epsilons(iteration)
        n = 1 if self.rng.random() < eps_sample else self.config.num_samples
        candidates = self._candidates(eps, n)
        if not candidates:
            return None
        predicted = self.predict([c[-1] for c in candidates])
        best = int(np.argmax(predicted))
        chosen = candidates[best]
        self._keep_features(chosen)
        info = {
            "epsilon": eps,
            "epsilon_sample": eps_sample,
            "candidates": n,
            "predicted": predicted[best],
            "_trajectory": [(s.key, s.rules) for s in chosen],
        }
        self._pending += 1
        return Proposal(chosen[-1], iteration, info)

    def _design(self, m: int) -> list[tuple[DesignState, dict[str, Any]]]:
        """One design phase for ``m`` proposals (module docstring), in slot order."""
        eps, eps_sample = self.epsilons(self.iterations_done + self._pending)
        exploring = [self.rng.random() < eps_sample for _ in range(m)]
        chosen: dict[int, tuple[list[DesignState], float, int, float]] = {}
        taken: set[str] = set()
        fallback: dict[int, tuple[list[DesignState], float, int, float]] = {}
        for rnd in range(2 + DISTINCT_ROUNDS):
            if rnd == 1 + DISTINCT_ROUNDS:  # greedy walks keep finding taken designs
                eps = 1.0
            explore = [j for j in range(m) if j not in chosen and exploring[j]]
            exploit = [j for j in range(m) if j not in chosen and not exploring[j]]
            if not explore and not exploit:
                break
            shared = max(self.config.num_samples, WALKS_PER_PROPOSAL * len(exploit))
            walks = self._walks(eps, len(explore) + (shared if exploit else 0))
            done = [w for w in walks if w is not None]
            if not done:
                break
            values = dict(
                zip((id(w) for w in done), self.predict([w[-1] for w in done]), strict=True)
            )
            for j, walk in zip(explore, walks, strict=False):
                if walk is None:
                    continue
                fallback.setdefault(j, (walk, values[id(walk)], 1, eps))
                if walk[-1].key not in taken:
                    taken.add(walk[-1].key)
                    chosen[j] = (walk, values[id(walk)], 1, eps)
            pool = [w for w in walks[len(explore) :] if w is not None]
            ranked = sorted(range(len(pool)), key=lambda i: -values[id(pool[i])])  # stable
            free = iter(ranked)
            for j in exploit:
                if pool:
                    best = pool[ranked[0]]
                    fallback.setdefault(j, (best, values[id(best)], shared, eps))
                for i in free:
                    if pool[i][-1].key not in taken:
                        taken.add(pool[i][-1].key)
                        chosen[j] = (pool[i], values[id(pool[i])], shared, eps)
                        break
        chosen = {**{j: c for j, c in fallback.items() if j not in chosen}, **chosen}
        out = []
        for j in sorted(chosen):
            walk, predicted, n, used = chosen[j]
            self._keep_features(walk)
            info = {
                "epsilon": used,
                "epsilon_sample": eps_sample,
                "candidates": n,
                "predicted": predicted,
                "designed_together": m,
                "_trajectory": [(s.key, s.rules) for s in walk],
            }
            out.append((walk[-1], info))
        return out

    # -- evaluation and learning phases -------------------------------------------------

    def observe(self, proposal: Proposal, outcome: Outcome) -> TrainingRecord:
        cfg = self.config
        self._pending = max(0, self._pending - 1)
        reward = outcome.reward if outcome.valid else cfg.invalid_reward
        for key, rules in proposal.info["_trajectory"]:
            if key not in self.vhat:
                if len(self.pool) == self.pool.maxlen:  # the FIFO pool forgets its oldest
                    self._pool_inputs.pop(self.pool[0][0], None)
                self.pool.append((key, rules))
                inputs = self._features.get(key)  # a proposal's derivation is kept there
                if inputs is not None:
                    self._keep_pool_input(key, inputs)
                self.vhat[key] = reward
            else:
                self.vhat[key] = max(self.vhat[key], reward)
        self._unlearned += 1
        if self._unlearned >= self.workers:  # -j N: one learning phase per N outcomes
            self._last_loss = self.train()
            self._unlearned = 0
        self.iterations_done += 1
        return TrainingRecord(
            iteration=proposal.iteration,
            loss=self._last_loss,
            prediction_error=abs(proposal.info["predicted"] - reward),
            epsilon=proposal.info["epsilon"],
        )

    def train(self) -> float:
        """``opt_iter`` Adam steps of MSE on pool minibatches; the mean loss."""
        cfg = self.config
        self._values.clear()
        pool = list(self.pool)
        losses = []
        for _ in range(cfg.opt_iter):
            m = min(len(pool), cfg.batch_size)
            picks = self.rng.choice(len(pool), size=m, replace=False)
            items = [pool[j] for j in picks]
            target = torch.tensor([self.vhat[k] for k, _ in items], dtype=self.dtype)
            x, adj, mask = pad_batch([self._pool_input(k, r) for k, r in items], self.dtype)
            self.optimizer.zero_grad()
            loss = torch.nn.functional.mse_loss(self.model.value(x, adj, mask), target)
            loss.backward()
            self.optimizer.step()
            losses.append(float(loss.detach()))
        return float(np.mean(losses)) if losses else 0.0

    def _pool_input(self, key: str, rules: tuple[int, ...]) -> tuple[torch.Tensor, torch.Tensor]:
        """A pool state's GNN inputs, kept apart from the design phase's cache: one design
        phase scores some 10^4 next states, which pushed the pool's states out of a shared
        cache, so every learning step re-derived most of its batch from the rules (about
        half of a learning phase)."""
        hit = self._pool_inputs.get(key)
        if hit is not None:
            self._pool_inputs.move_to_end(key)
            return hit
        hit = self._features.get(key)
        if hit is None:
            x, adj = self.space.features(replay(self.space, rules))
            hit = (torch.as_tensor(x, dtype=self.dtype), torch.as_tensor(adj, dtype=self.dtype))
        return self._keep_pool_input(key, hit)

    def _keep_pool_input(
        self, key: str, inputs: tuple[torch.Tensor, torch.Tensor]
    ) -> tuple[torch.Tensor, torch.Tensor]:
        """Keep ``inputs`` for a pool state; a 0/1 adjacency as bool (exact, an eighth of the
        memory; padding converts it back)."""
        x, adj = inputs
        if bool(((adj == 0) | (adj == 1)).all()):
            adj = adj != 0
        self._pool_inputs[key] = (x, adj)
        if len(self._pool_inputs) > POOL_INPUTS:
            self._pool_inputs.popitem(last=False)
        return x, adj

    def metrics(self) -> dict[str, float]:
        eps, eps_sample = self.epsilons()
        return {"epsilon": eps, "epsilon_sample": eps_sample, "states": float(len(self.pool))}

    # -- checkpoint ---------------------------------------------------------------------

    def get_state(self) -> dict[str, Any]:
        """Weights and Adam moments as encoded arrays (bit-exact), the rest as JSON."""
        opt = self.optimizer.state_dict()
        return {
            "model": {k: _array(t) for k, t in self.model.state_dict().items()},
            "optimizer": {
                "state": {
                    str(pid): {k: _array(v) if torch.is_tensor(v) else v for k, v in st.items()}
                    for pid, st in opt["state"].items()
                },
                "param_groups": [
                    {k: list(v) if isinstance(v, tuple) else v for k, v in group.items()}
                    for group in opt["param_groups"]
                ],
            },
            "vhat": self.vhat,
            "pool": [[key, list(rules)] for key, rules in self.pool],
            "invalid_candidates": self.invalid_candidates,
            # -j N only (a -j 1 checkpoint has the same fields, always empty and 0)
            "queue": [
                {"rules": list(state.rules), **{k: info[k] for k in _QUEUED}}
                for state, info in self._queue
            ],
            "unlearned": self._unlearned,
            "last_loss": self._last_loss,
        }

    def set_state(self, state: dict[str, Any]) -> None:
        nrules = len(self.space.rule_names)
        weights = _weights(ck.field(state, "model", "state"), self.model.state_dict())
        optimizer = _optimizer_state(
            ck.field(state, "optimizer", "state"),
            self.optimizer.state_dict()["param_groups"],
            list(self.model.parameters()),
        )
        vhat = {
            key: ck.as_float(v, f"state.vhat[{key!r}]", nonfinite=True)
            for key, v in ck.as_dict(ck.field(state, "vhat", "state"), "state.vhat").items()
        }
        pool = []
        for i, item in enumerate(ck.as_list(ck.field(state, "pool", "state"), "state.pool")):
            where = f"state.pool[{i}]"
            key, rules = ck.as_list(item, where, length=2)
            key = ck.as_str(key, f"{where}[0]")
            if key not in vhat:
                raise ck.CheckpointError(f"{where}: state {key!r} has no entry in state.vhat")
            rules = tuple(
                ck.as_int(r, f"{where}[1][{j}]", low=0, high=nrules)
                for j, r in enumerate(ck.as_list(rules, f"{where}[1]"))
            )
            pool.append((key, rules))
        invalid = ck.as_int(
            ck.field(state, "invalid_candidates", "state"), "state.invalid_candidates", low=0
        )
        # absent from checkpoints written before -j N designed together: nothing queued
        queue = [
            self._queued(item, f"state.queue[{i}]", nrules)
            for i, item in enumerate(ck.as_list(state.get("queue", []), "state.queue"))
        ]
        unlearned = ck.as_int(state.get("unlearned", 0), "state.unlearned", low=0)
        last_loss = ck.as_float(state.get("last_loss", 0.0), "state.last_loss")
        try:
            self.model.load_state_dict(weights)
            self.optimizer.load_state_dict(optimizer)
        except (RuntimeError, ValueError, KeyError, TypeError, IndexError) as err:
            raise ck.CheckpointError(f"state.optimizer: {err}") from None
        self.vhat = vhat
        self.pool = deque(pool, maxlen=self.config.states_pool_capacity)
        self.invalid_candidates = invalid
        self._queue = deque(queue)
        self._unlearned = unlearned
        self._last_loss = last_loss
        self._values.clear()
        self._pool_inputs.clear()

    def _queued(self, item: Any, where: str, nrules: int) -> tuple[DesignState, dict[str, Any]]:
        """A designed proposal not yet sent out, rebuilt from its rules (its derivation's
        states are the replays of the rules' prefixes)."""
        item = ck.as_dict(item, where)
        rules = tuple(
            ck.as_int(r, f"{where}.rules[{j}]", low=0, high=nrules)
            for j, r in enumerate(ck.as_list(ck.field(item, "rules", where), f"{where}.rules"))
        )
        try:
            walk = [replay(self.space, rules[:k]) for k in range(len(rules) + 1)]
        except DeriveError as err:  # rules this grammar cannot apply in this order
            raise ck.CheckpointError(f"{where}.rules: not a derivation here ({err})") from None
        if not self.space.is_complete(walk[-1]):
            raise ck.CheckpointError(f"{where}.rules: not a complete design")
        info: dict[str, Any] = {}
        for k in _QUEUED:
            value = ck.field(item, k, where)
            if k in ("candidates", "designed_together"):
                info[k] = ck.as_int(value, f"{where}.{k}", low=1)
            else:
                info[k] = ck.as_float(value, f"{where}.{k}", nonfinite=True)
        info["_trajectory"] = [(s.key, s.rules) for s in walk]
        return walk[-1], info


@contextmanager
def _collector_paused() -> Iterator[None]:
    """Pause Python's cyclic garbage collector for a design phase, then restore it.

    A design phase allocates some 10^6 short-lived containers (graphs, states, rows), and
    every few thousand allocations the collector walks the long-lived ones too: the next
    state and GNN-input caches hold about 10^6 objects, so collecting took a quarter to a
    third of the phase's CPU time (``benchmarks/bench_ghs_overhead.py``). The phase's own
    cyclic garbage (a few thousand matcher closures) waits until the collector runs again;
    everything else is freed by reference counting as usual. The collector's previous state
    is restored, also on error, so a caller that disabled it keeps it disabled."""
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was_enabled:
            gc.enable()


def _same_graph(a: Any, b: Any) -> bool:
    """True when two design graphs are equal node for node and edge for edge (ids, keys,
    labels, names): everything rewriting reads, so their next states are equal too. Graphs
    that are not networkx graphs (a toy space's) are never taken as equal."""
    if a is b:
        return True
    try:
        return a._node == b._node and a._succ == b._succ
    except AttributeError:
        return False


#: Adam's settings that choose its kernel, not its hyperparameters (see _optimizer_state)
_KERNEL = ("fused", "foreach")
#: a queued proposal's info fields, as checkpointed
_QUEUED = ("epsilon", "epsilon_sample", "candidates", "predicted", "designed_together")


def _array(tensor: torch.Tensor) -> dict[str, Any]:
    return ck.encode_array(tensor.detach().cpu().numpy())


def _dtype_name(tensor: torch.Tensor) -> str:
    return str(tensor.dtype).removeprefix("torch.")


def _weights(value: Any, live: dict[str, torch.Tensor]) -> dict[str, torch.Tensor]:
    """The saved weights, each checked against the live parameter's dtype and shape."""
    saved = ck.as_dict(value, "state.model")
    want = {_dtype_name(t) for t in live.values()}
    have = {v.get("dtype") for v in saved.values() if isinstance(v, dict)}
    if have and have != want and len(have) == 1 and len(want) == 1:
        (old,), (new,) = have, want
        raise ck.CheckpointError(
            f"state.model: the value network was trained in {old}, and this search computes "
            f"in {new}; a search keeps its numerics, so resume it with "
            f"--option dtype={old} (its store's setting)"
        )
    if set(saved) != set(live):
        missing, extra = sorted(set(live) - set(saved)), sorted(set(saved) - set(live))
        raise ck.CheckpointError(
            f"state.model: not this value network's parameters ({len(missing)} missing, "
            f"e.g. {missing[:2]}; {len(extra)} unexpected, e.g. {extra[:2]})"
        )
    return {
        name: torch.from_numpy(
            ck.decode_array(
                saved[name],
                f"state.model[{name!r}]",
                dtype=_dtype_name(t),
                shape=tuple(t.shape),
            ).copy()
        )
        for name, t in live.items()
    }


def _optimizer_state(
    value: Any, live_groups: list[dict[str, Any]], params: list[torch.Tensor]
) -> dict[str, Any]:
    """Adam's saved ``state_dict``: for each trained parameter its step count (a float32
    scalar >= 1) and moments (dtype and shape of the parameter; second moments >= 0). The
    hyperparameters come from the search's config (which the store's meta pins), so saved ones
    must equal the live optimizer's: a checkpoint cannot switch on ``capturable``, say. Which
    kernel runs the update (``fused``, ``foreach``) is the search's own choice by dtype and
    not restored: a float32 checkpoint from before float32 ran the fused kernel resumes on it."""
    saved = ck.as_dict(value, "state.optimizer")
    groups = ck.as_list(
        ck.field(saved, "param_groups", "state.optimizer"),
        "state.optimizer.param_groups",
        length=len(live_groups),
    )
    for i, (group, live) in enumerate(zip(groups, live_groups, strict=True)):
        where = f"state.optimizer.param_groups[{i}]"
        group = ck.as_dict(group, where)
        for k, v in group.items():  # settings only one torch version has are left out
            mine = list(live[k]) if isinstance(live.get(k), tuple) else live.get(k)
            if k in live and v != mine and k not in _KERNEL:
                raise ck.CheckpointError(
                    f"{where}[{k!r}]: {v!r}, but this search's optimizer has {mine!r}"
                )
    checked = live_groups  # equal to the saved ones wherever both have a setting
    amsgrad = any(g.get("amsgrad") for g in checked)
    keys = {"step", "exp_avg", "exp_avg_sq"} | ({"max_exp_avg_sq"} if amsgrad else set())
    per_param: dict[int, dict[str, Any]] = {}
    raw_state = ck.as_dict(ck.field(saved, "state", "state.optimizer"), "state.optimizer.state")
    for key, entry in raw_state.items():
        where = f"state.optimizer.state[{key!r}]"
        if not (key.isascii() and key.isdigit()) or int(key) >= len(params):
            raise ck.CheckpointError(f"{where}: not a parameter index below {len(params)}")
        param = params[int(key)]
        entry = ck.as_dict(entry, where)
        if set(entry) != keys:
            raise ck.CheckpointError(f"{where}: expected the Adam entries {sorted(keys)}")
        step = ck.decode_array(entry["step"], f"{where}['step']", dtype="float32", shape=())
        if not (np.isfinite(step) and step >= 1 and step == np.round(step)):
            raise ck.CheckpointError(f"{where}['step']: {step} is not a step count")
        values = {"step": torch.from_numpy(step.copy())}
        for name in sorted(keys - {"step"}):
            moment = ck.decode_array(
                entry[name],
                f"{where}[{name!r}]",
                dtype=_dtype_name(param),
                shape=tuple(param.shape),
            )
            if name != "exp_avg" and not (moment >= 0).all():
                raise ck.CheckpointError(f"{where}[{name!r}]: a second moment is negative")
            values[name] = torch.from_numpy(moment.copy())
        per_param[int(key)] = values
    return {"state": per_param, "param_groups": checked}
