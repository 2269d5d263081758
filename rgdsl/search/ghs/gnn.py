"""The value network V(s): the original's DiffPool GNN (``Net.py``, docs/compatibility.md §6.6).

``GNN(in, hidden, out, lin)`` is three ``DenseSAGEConv`` layers (in→hidden→hidden→out, no
normalisation, each followed by ReLU) whose outputs are concatenated (2·hidden + out features);
with ``lin`` a Linear + ReLU maps the concatenation to ``out``. ``add_loop`` sets the adjacency
diagonal to 1 (re-implemented by hand, as the original did when PyG dropped the option). Batch
norm is off in the original and absent here.

``ValueNet(max_nodes=80, C)``::

    level 1  pool  GNN(C, 64, 20, add_loop, lin)    embed GNN(C, 64, 64, add_loop)   -> DiffPool
    level 2  pool  GNN(192, 64, 5, lin)             embed GNN(192, 64, 64)           -> DiffPool
    level 3  embed GNN(192, 64, 64)
    head     mean over clusters -> Linear(192, 64) + ReLU -> Linear(64, 1)   (no final ReLU)

The clusters are ``ceil(0.25 · max_nodes)`` then ``ceil(0.25 ·`` that ``)``: 80 → 20 → 5. The
DiffPool link and entropy losses are computed and returned but, as in the original, not trained.

:meth:`ValueNet.value` is the search's path, without the two unused losses and with each
level's self-loops, degree normaliser and mask computed once instead of once per convolution
(together about a third of a learning step's forward pass). In float64 (the original's
numerics) it gives the same values and gradients as ``forward`` bit for bit: the same
operations in the same order. In float32, which is not the original's arithmetic anyway, each
level's adjacency is divided by its degrees once, so a convolution aggregates
``(adj / deg) @ x`` instead of ``(adj @ x) / deg``: the same function (rounding apart), with
one division per level instead of one per convolution and none in each convolution's
backward pass (a learning phase about 14 % cheaper).
"""

from __future__ import annotations

import math

import torch
from torch import nn
from torch.nn import functional as F
from torch_geometric.nn import DenseSAGEConv, dense_diff_pool

__all__ = ["GNN", "ValueNet", "pad_batch"]


class GNN(nn.Module):
    """Three dense GraphSAGE layers with concatenated outputs (module docstring)."""

    def __init__(
        self, nin: int, nhidden: int, nout: int, *, lin: bool = True, add_loop: bool = False
    ) -> None:
        super().__init__()
        self.add_loop = add_loop
        self.conv1 = DenseSAGEConv(nin, nhidden, normalize=False)
        self.conv2 = DenseSAGEConv(nhidden, nhidden, normalize=False)
        self.conv3 = DenseSAGEConv(nhidden, nout, normalize=False)
        self.lin = nn.Linear(2 * nhidden + nout, nout) if lin else None

    def forward(
        self, x: torch.Tensor, adj: torch.Tensor, mask: torch.Tensor | None = None
    ) -> torch.Tensor:
        """x: (B, n, nin), adj: (B, n, n), mask: (B, n) bool → (B, n, nout or 2·hidden+nout)."""
        if self.add_loop:
            adj = adj.clone()
            idx = torch.arange(adj.shape[-1])
            adj[:, idx, idx] = 1.0
        x1 = F.relu(self.conv1(x, adj, mask))
        x2 = F.relu(self.conv2(x1, adj, mask))
        x3 = F.relu(self.conv3(x2, adj, mask))
        out = torch.cat([x1, x2, x3], dim=-1)
        if self.lin is not None:
            out = F.relu(self.lin(out))
        return out

    def fast(self, x: torch.Tensor, level: _Level) -> torch.Tensor:
        """:meth:`forward` on a level whose adjacency extras are precomputed."""
        x1 = F.relu(_sage(self.conv1, x, level))
        x2 = F.relu(_sage(self.conv2, x1, level))
        x3 = F.relu(_sage(self.conv3, x2, level))
        out = torch.cat([x1, x2, x3], dim=-1)
        if self.lin is not None:
            out = F.relu(self.lin(out))
        return out


class _Level:
    """One graph level's adjacency (with self-loops if asked), its degree normaliser
    (``DenseSAGEConv``'s ``adj.sum(-1).clamp(min=1)``) and the float node mask.

    Exact (float64): the normaliser is shared only where the adjacency is an input: a pooled
    adjacency is trained through, and one shared normaliser would sum its three
    convolutions' gradients in another order than three separate ones do (a last-bit
    difference). Otherwise (float32) the adjacency is normalised once, here, for every
    convolution of the level (the module docstring)."""

    def __init__(self, adj: torch.Tensor, mask: torch.Tensor | None, *, add_loop: bool) -> None:
        if add_loop:
            adj = adj.clone()
            idx = torch.arange(adj.shape[-1])
            adj[:, idx, idx] = 1.0
        self.normalised = adj.dtype != torch.float64
        if self.normalised:
            adj = adj / _degree(adj)
        self.adj = adj
        self.degree = None if adj.requires_grad or self.normalised else _degree(adj)
        b, n, _ = adj.size()
        self.mask = None if mask is None else mask.view(b, n, 1).to(adj.dtype)


def _degree(adj: torch.Tensor) -> torch.Tensor:
    return adj.sum(dim=-1, keepdim=True).clamp(min=1)


def _sage(conv: DenseSAGEConv, x: torch.Tensor, level: _Level) -> torch.Tensor:
    """``DenseSAGEConv.forward`` (normalize=False) with the level's extras precomputed."""
    out = torch.matmul(level.adj, x)
    if not level.normalised:
        out = out / (_degree(level.adj) if level.degree is None else level.degree)
    out = conv.lin_rel(out) + conv.lin_root(x)
    if level.mask is not None:
        out = out * level.mask
    return out


def _diff_pool(
    x: torch.Tensor, adj: torch.Tensor, s: torch.Tensor, mask: torch.Tensor | None
) -> tuple[torch.Tensor, torch.Tensor]:
    """``dense_diff_pool``'s pooled features and adjacency, without its two losses."""
    s = torch.softmax(s, dim=-1)
    if mask is not None:
        x, s = x * mask, s * mask
    out = torch.matmul(s.transpose(1, 2), x)
    out_adj = torch.matmul(torch.matmul(s.transpose(1, 2), adj), s)
    return out, out_adj


class ValueNet(nn.Module):
    """V(s) for a batch of padded design graphs (module docstring)."""

    def __init__(self, nfeature: int, *, max_nodes: int = 80, nhidden: int = 64) -> None:
        super().__init__()
        nclusters1 = math.ceil(0.25 * max_nodes)
        nclusters2 = math.ceil(0.25 * nclusters1)
        wide = 3 * nhidden
        self.gnn1_pool = GNN(nfeature, nhidden, nclusters1, add_loop=True)
        self.gnn1_embed = GNN(nfeature, nhidden, nhidden, lin=False, add_loop=True)
        self.gnn2_pool = GNN(wide, nhidden, nclusters2)
        self.gnn2_embed = GNN(wide, nhidden, nhidden, lin=False)
        self.gnn3_embed = GNN(wide, nhidden, nhidden, lin=False)
        self.lin1 = nn.Linear(wide, nhidden)
        self.lin2 = nn.Linear(nhidden, 1)

    def forward(
        self, x: torch.Tensor, adj: torch.Tensor, mask: torch.Tensor | None = None
    ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        """→ (values (B,), link loss, entropy loss)."""
        s = self.gnn1_pool(x, adj, mask)
        x = self.gnn1_embed(x, adj, mask)
        x, adj, link1, ent1 = dense_diff_pool(x, adj, s, mask)
        s = self.gnn2_pool(x, adj)
        x = self.gnn2_embed(x, adj)
        x, adj, link2, ent2 = dense_diff_pool(x, adj, s)
        x = self.gnn3_embed(x, adj)
        x = x.mean(dim=1)
        x = F.relu(self.lin1(x))
        return self.lin2(x).squeeze(-1), link1 + link2, ent1 + ent2

    def value(
        self, x: torch.Tensor, adj: torch.Tensor, mask: torch.Tensor | None = None
    ) -> torch.Tensor:
        """``forward(x, adj, mask)[0]`` at about two thirds of the cost: bit for bit in
        float64, to float32's rounding in float32 (the module docstring)."""
        level = _Level(adj, mask, add_loop=True)
        s = self.gnn1_pool.fast(x, level)
        x = self.gnn1_embed.fast(x, level)
        x, adj = _diff_pool(x, adj, s, level.mask)
        level = _Level(adj, None, add_loop=False)
        s = self.gnn2_pool.fast(x, level)
        x = self.gnn2_embed.fast(x, level)
        x, adj = _diff_pool(x, adj, s, None)
        x = self.gnn3_embed.fast(x, _Level(adj, None, add_loop=False))
        x = x.mean(dim=1)
        x = F.relu(self.lin1(x))
        return self.lin2(x).squeeze(-1)


def pad_batch(
    graphs: list[tuple[torch.Tensor, torch.Tensor]], dtype: torch.dtype
) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """Pad ``[(x[n_i, C], adj[n_i, n_i])]`` to the largest ``n``: (x, adj, mask)."""
    nmax = max(x.shape[0] for x, _ in graphs)
    nfeat = graphs[0][0].shape[1]
    xb = torch.zeros((len(graphs), nmax, nfeat), dtype=dtype)
    ab = torch.zeros((len(graphs), nmax, nmax), dtype=dtype)
    mask = torch.zeros((len(graphs), nmax), dtype=torch.bool)
    for i, (x, adj) in enumerate(graphs):
        n = x.shape[0]
        xb[i, :n] = x
        ab[i, :n, :n] = adj
        mask[i, :n] = True
    return xb, ab, mask
