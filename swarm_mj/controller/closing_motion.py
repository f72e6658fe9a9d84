"""Motion for closing links (loops): robots make way between two closing partners.

A closing link (:mod:`swarm_mj.growth.closing`) needs its two robots to be connections,
i.e. neighbours in the pruned Delaunay graph. Measured on the mobile ring and ladder
(``docs/genome.md``, Morphologies): in every run that did not close, the two partners
(a robot of the structure with an open closing output, one with an open closing input
whose condition accepts it) were close (0.19-0.49 m, within ``D`` in most samples) but
not connected, because one to eight other robots stood between them -- structure robots
the springs had folded or pressed into the gap.

``motion.closing_make_way`` (m/s, 0 = off): every robot of the structure announces its
open closing ports and its gradients to its connections (as it announces its call); a
robot ``m`` that sees among its connections such a pair ``(a, b)`` -- ``b``'s condition
accepting ``a``'s gradient -- and stands inside the circle whose diameter is ``ab``
(the angle ``a m b`` is obtuse, so it blocks their Delaunay edge) drifts away from the
line ``ab`` at ``closing_make_way`` m/s (its summed direction over all such pairs, capped
at that speed). A robot exactly on the line steps to the left of ``a -> b``. It decides
from its own view only: the relative positions of its connections and what they sent.

:func:`make_way` computes it for all robots at once, each from the pairs among its own
connections (``tests/controller/test_closing_motion.py``: cases worked by hand).
"""

from __future__ import annotations

import numpy as np

from swarm_mj.growth.closing import PEER, agent_env
from swarm_mj.growth.ports import OPEN

#: Below this distance from the line ab (m), a robot steps to the left of a -> b.
ON_LINE = 1e-9


def closing_partners(genome, inside: np.ndarray, grad: np.ndarray, in_state: np.ndarray,
                     out_state: np.ndarray) -> np.ndarray:
    """``(K, 2)`` int64 rows ``(a, b)``: robots of the structure (``inside`` (N,) bool) with
    an open closing output ``a`` and an open closing input ``b`` (same closing port type)
    whose acceptance condition holds for ``a``'s gradient; ``grad``, ``in_state``,
    ``out_state`` are the growth state, (N, P). Sorted by (a, b), without duplicates.

    This is what each robot learns from its connections' announcements; the simulator
    lists the pairs once, and each robot uses only those among its own connections. Each
    acceptor's condition is evaluated once, over all askers' gradients at a time
    (:meth:`~swarm_mj.growth.expr_nodes.Node.vector`), so the Python work is per acceptor, not
    per pair.
    """
    rows = []
    for p, cond in genome.closing.items():
        asks = np.flatnonzero(inside & (out_state[:, p] == OPEN))
        if not len(asks):
            continue
        peers = grad[asks, p].astype(np.int64)
        for b in np.flatnonzero(inside & (in_state[:, p] == OPEN)):
            env: dict = agent_env(genome, grad[b], in_state[b], out_state[b], 0)
            env[PEER] = peers
            hit = np.broadcast_to(np.asarray(cond.vector(env), dtype=bool), asks.shape)
            a = asks[hit & (asks != b)]
            rows.append(np.stack([a, np.full_like(a, b)], axis=1))
    if not rows:
        return np.zeros((0, 2), dtype=np.int64)
    return np.unique(np.concatenate(rows).astype(np.int64), axis=0).reshape(-1, 2)


def _away(pm: np.ndarray, pa: np.ndarray, pb: np.ndarray) -> np.ndarray:
    """Unit vectors (M, 2) from the line through ``pa``-``pb`` towards ``pm`` (M, 2 each);
    the left normal of a -> b for a point on the line (or a = b: the zero vector)."""
    ab = pb - pa
    length = np.hypot(ab[:, 0], ab[:, 1])
    u = ab / np.where(length > 0.0, length, 1.0)[:, None]
    am = pm - pa
    off = am - np.sum(am * u, axis=1)[:, None] * u
    dist = np.hypot(off[:, 0], off[:, 1])
    left = np.stack([-u[:, 1], u[:, 0]], axis=1)
    return np.where((dist > ON_LINE)[:, None], off / np.where(dist > 0.0, dist, 1.0)[:, None],
                    left)


def _cap(v: np.ndarray, speed: float) -> np.ndarray:
    """Velocities (M, 2) capped at ``speed``; a zero velocity stays zero."""
    norm = np.hypot(v[:, 0], v[:, 1])
    scale = np.where(norm > speed, speed / np.where(norm > 0.0, norm, 1.0), 1.0)
    return v * scale[:, None]


def make_way(positions: np.ndarray, edges: np.ndarray, pairs: np.ndarray,
             speed: float) -> np.ndarray:
    """Every robot's make-way velocity (N, 2), world frame, m/s.

    Args:
        positions: (N, 2) m.
        edges: (E, 2) int, the connections (i < j).
        pairs: (K, 2) closing partners (:func:`closing_partners`).
        speed: m/s.

    O(E log E + K d) for K pairs of degree d.
    """
    n = len(positions)
    out = np.zeros((n, 2))
    e = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    if not len(pairs) or not len(e) or speed <= 0.0:
        return out
    keys = np.unique(np.concatenate([e[:, 0] * n + e[:, 1], e[:, 1] * n + e[:, 0]]))
    owner, other = keys // n, keys % n
    starts = np.searchsorted(owner, np.arange(n + 1))
    who, pa, pb = [], [], []
    for a, b in pairs:
        common = np.intersect1d(other[starts[a]:starts[a + 1]], other[starts[b]:starts[b + 1]],
                                assume_unique=True)
        who.append(common)
        pa.append(np.full(len(common), a))
        pb.append(np.full(len(common), b))
    m, a, b = (np.concatenate(x).astype(np.int64) for x in (who, pa, pb))
    ra, rb = positions[a] - positions[m], positions[b] - positions[m]
    inside = np.sum(ra * rb, axis=1) < 0.0
    m, ra, rb = m[inside], ra[inside], rb[inside]
    v = speed * _away(np.zeros_like(ra), ra, rb)
    # summed per robot in pair order, then capped
    order = np.argsort(m, kind="stable")
    for r in order:
        out[m[r]] = out[m[r]] + v[r]
    return _cap(out, speed)
