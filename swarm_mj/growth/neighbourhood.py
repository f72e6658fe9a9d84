"""Neighbourhood graphs ("connections"): pruned Delaunay triangulations and complete graphs.

A :class:`Graph` over N agents stores its undirected edges twice:

* ``edges``: ``(E, 2)`` int32, one row ``(i, j)`` with ``i < j`` per edge, rows sorted
  lexicographically, no duplicates;
* CSR adjacency ``indptr`` ``(N + 1,)`` and ``indices`` ``(2E,)``: the neighbours of ``i`` are
  ``indices[indptr[i]:indptr[i + 1]]``, sorted ascending.

Coincident points (distance 0) are handled by de-duplication: the Delaunay triangulation is
built over the distinct positions; every copy of a position gets the Delaunay neighbours of
its first copy, and the copies of one position are chained to each other (distance-0 edges,
which are never pruned). Distinct points so close that Qhull leaves them out of the
triangulation ("coplanar") are connected to the vertex it merged them into. Collinear
inputs (and N <= 2) connect consecutive points along the line. Everything is O(N log N).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import Delaunay, QhullError

from swarm_mj import fpmath
from swarm_mj.growth.delaunay_kernels import pruned_graph
from swarm_mj.growth.retriangulate import DelaunayCache


class Graph:
    """Undirected graph over ``n`` agents (see the module docstring for the arrays)."""

    def __init__(self, n: int, edges: np.ndarray):
        self.n = int(n)
        e = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
        if len(e):
            lo, hi = np.minimum(e[:, 0], e[:, 1]), np.maximum(e[:, 0], e[:, 1])
            keep = lo != hi
            lo, hi = lo[keep], hi[keep]
            if len(lo) and (lo.min() < 0 or hi.max() >= self.n):
                raise ValueError("edge endpoint out of range")
            # unique rows, lexicographic: one int64 key per row (i * n + j), 1-D unique
            key = _unique_ints(lo * self.n + hi)
            e = np.stack([key // self.n, key % self.n], axis=1)
        self._csr(e)

    @classmethod
    def _of_sorted_pairs(cls, n: int, i: np.ndarray, j: np.ndarray) -> Graph:
        """The graph of the edges (i, j), i < j, sorted and distinct: what
        ``Graph(n, edges)`` gives, without sorting them again."""
        g = cls.__new__(cls)
        g.n = int(n)
        g._csr(np.stack([i, j], axis=1), checked=True)
        return g

    @classmethod
    def _of_csr(cls, n: int, edges: np.ndarray, indptr: np.ndarray, indices: np.ndarray,
                keys: np.ndarray) -> Graph:
        """The graph of the arrays a ``Graph`` holds, built elsewhere
        (:func:`.delaunay_kernels.pruned_graph`): ``edges`` (E, 2) int32, ``indptr``
        (n + 1,) int64, ``indices`` (2 E,) int32, and the edges' keys ``i * n + j`` (E,)
        int64 that :meth:`has_edges` looks up."""
        g = cls.__new__(cls)
        g.n = int(n)
        g.edges, g.indptr, g.indices, g._keys = edges, indptr, indices, keys
        return g

    def _csr(self, e: np.ndarray, checked: bool = False) -> None:
        """Set ``edges`` from sorted distinct rows i < j, (E, 2), and the CSR arrays."""
        self.edges = e.astype(np.int32).reshape(-1, 2)
        src = np.concatenate([self.edges[:, 0], self.edges[:, 1]])
        dst = np.concatenate([self.edges[:, 1], self.edges[:, 0]])
        # the (src, dst) pairs are distinct: sorting their keys = lexsort((dst, src))
        order = directed_order(self.edges, self.n, checked=checked)
        self.indices = dst[order].astype(np.int32)
        counts = np.bincount(src, minlength=self.n) if len(src) else np.zeros(self.n, int)
        self.indptr = np.zeros(self.n + 1, dtype=np.int64)
        np.cumsum(counts, out=self.indptr[1:])

    def neighbours(self, i: int) -> np.ndarray:
        """Sorted neighbours of agent ``i``, shape ``(deg_i,)`` int32."""
        return self.indices[self.indptr[i]:self.indptr[i + 1]]

    def has_edge(self, i: int, j: int) -> bool:
        row = self.neighbours(i)
        k = int(np.searchsorted(row, j))
        return k < len(row) and int(row[k]) == j

    def has_edges(self, i: np.ndarray, j: np.ndarray) -> np.ndarray:
        """``has_edge`` for arrays of pairs: ``(K,)`` bool."""
        i, j = np.asarray(i, dtype=np.int64), np.asarray(j, dtype=np.int64)
        ok = (i != j) & (i >= 0) & (i < self.n) & (j >= 0) & (j < self.n)
        keys = self.__dict__.get("_keys")
        if keys is None:  # edges are sorted rows i < j: their keys are sorted
            keys = self._keys = self.edges[:, 0].astype(np.int64) * self.n + self.edges[:, 1]
        want = np.minimum(i, j) * self.n + np.maximum(i, j)
        k = np.minimum(np.searchsorted(keys, want), max(len(keys) - 1, 0))
        return ok & (keys[k] == want) if len(keys) else np.zeros(len(i), dtype=bool)

    def degree(self) -> np.ndarray:
        """``(N,)`` number of neighbours of every agent."""
        return np.diff(self.indptr)

    def any_pair(self, a: np.ndarray, b: np.ndarray) -> bool:
        """Whether some edge joins an agent with ``a[j]`` to another with ``b[i]``.

        ``a``, ``b``: ``(N, P)`` bool; true when for some column p an edge (i, j) in either
        direction has ``a[j, p] and b[i, p]``.
        """
        if not len(self.edges):
            return False
        u, v = self.edges[:, 0], self.edges[:, 1]
        return bool(np.any(a[u] & b[v]) or np.any(a[v] & b[u]))

    def __repr__(self) -> str:
        return f"Graph(n={self.n}, edges={len(self.edges)})"


class CompleteGraph(Graph):
    """Every agent connected to every other, without storing the N(N-1)/2 edges.

    ``edges``, ``indptr`` and ``indices`` are built on first access (O(N^2) memory);
    :meth:`neighbours`, :meth:`has_edge` and :meth:`any_pair` are O(N) or O(1).
    """

    def __init__(self, n: int):  # noqa: D107 - no super().__init__: lazy arrays
        self.n = int(n)
        self._full: Graph | None = None
        self._all = np.arange(self.n, dtype=np.int32)

    def _materialise(self) -> Graph:
        if self._full is None:
            iu = np.triu_indices(self.n, k=1)
            self._full = Graph(self.n, np.stack(iu, axis=1))
        return self._full

    edges = property(lambda self: self._materialise().edges)
    indptr = property(lambda self: self._materialise().indptr)
    indices = property(lambda self: self._materialise().indices)

    def neighbours(self, i: int) -> np.ndarray:
        return np.delete(self._all, i)

    def has_edge(self, i: int, j: int) -> bool:
        return i != j and 0 <= i < self.n and 0 <= j < self.n

    def has_edges(self, i: np.ndarray, j: np.ndarray) -> np.ndarray:
        i, j = np.asarray(i, dtype=np.int64), np.asarray(j, dtype=np.int64)
        return (i != j) & (i >= 0) & (i < self.n) & (j >= 0) & (j < self.n)

    def degree(self) -> np.ndarray:
        return np.full(self.n, max(self.n - 1, 0), dtype=np.int64)

    def any_pair(self, a: np.ndarray, b: np.ndarray) -> bool:
        ca, cb = a.sum(axis=0), b.sum(axis=0)
        both = (a & b).sum(axis=0)
        # a pair of distinct agents exists unless the only candidate on each side is the same
        return bool(np.any((ca > 0) & (cb > 0) & ~((ca == 1) & (cb == 1) & (both == 1))))

    def __repr__(self) -> str:
        return f"CompleteGraph(n={self.n})"


def complete_graph(n: int) -> Graph:
    """The complete graph over ``n`` agents (lazy, see :class:`CompleteGraph`)."""
    return CompleteGraph(n)


def _sorted_distinct(i: np.ndarray, j: np.ndarray, n: int) -> bool:
    """Rows (i, j) with i < j, in 0..n-1, sorted and distinct."""
    key = i * n + j
    return (bool(np.all(i < j)) and bool(np.all(key[1:] > key[:-1])) and i[0] >= 0
            and int(j.max()) < n)


def directed_order(edges: np.ndarray, n: int, checked: bool = False) -> np.ndarray:
    """The permutation that sorts both directions of ``edges`` (E, 2), i.e. the rows
    ``(edges[:, 0], edges[:, 1])`` followed by ``(edges[:, 1], edges[:, 0])``, by (owner,
    neighbour): ``np.argsort(owner * n + neighbour)`` when those pairs are distinct.

    For sorted distinct rows i < j (a ``Graph``'s edges, the springs) in O(E): each agent's
    neighbours are the lower ones, in the order of a stable (radix, for n <= 65536) sort by
    the second column, then the higher ones, already in order. Other inputs: the argsort.
    ``checked``: the caller knows the rows are sorted, distinct, i < j, in 0..n-1.
    """
    e = np.asarray(edges).reshape(-1, 2)
    i, j = e[:, 0].astype(np.int64), e[:, 1].astype(np.int64)
    m = len(i)
    if m < 2 or n > 65536 or not (checked or _sorted_distinct(i, j, n)):
        owner = np.concatenate([i, j])
        other = np.concatenate([j, i])
        return np.argsort(owner * max(int(n), int(other.max()) + 1 if m else 1) + other,
                          kind="stable")
    low = np.argsort(j.astype(np.uint16), kind="stable")  # rows by j, then i (stable)
    n_low = np.bincount(j, minlength=n)  # neighbours below each agent
    n_high = np.bincount(i, minlength=n)
    start = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(n_low + n_high, out=start[1:])
    first_high = np.zeros(n, dtype=np.int64)  # the first row with i = agent
    np.cumsum(n_high[:-1], out=first_high[1:])
    first_low = np.zeros(n, dtype=np.int64)  # the first position in `low` with j = agent
    np.cumsum(n_low[:-1], out=first_low[1:])
    rows = np.arange(m)
    pos = np.empty(2 * m, dtype=np.int64)  # where each directed row goes
    pos[:m] = start[i] + n_low[i] + (rows - first_high[i])
    jl = j[low]
    pos[m + low] = start[jl] + (rows - first_low[jl])
    order = np.empty(2 * m, dtype=np.int64)
    order[pos] = np.arange(2 * m)
    return order


def _line_edges(pts: np.ndarray) -> np.ndarray:
    """Edges between consecutive points along their main direction; pts ``(M, 2)``."""
    m = len(pts)
    if m < 2:
        return np.zeros((0, 2), dtype=np.int64)
    centred = pts - pts.mean(axis=0)
    cx, cy = centred[:, 0], centred[:, 1]
    # principal direction of the 2 x 2 scatter [[sxx, sxy], [sxy, syy]] in closed form (no
    # LAPACK): the angle 0.5 atan2(2 sxy, sxx - syy) in [-pi/2, pi/2], so its x >= 0
    ang = 0.5 * fpmath.arctan2(2.0 * np.sum(cx * cy), np.sum(cx * cx) - np.sum(cy * cy))
    proj = cx * fpmath.cos(ang) + cy * fpmath.sin(ang)
    order = np.lexsort((pts[:, 1], pts[:, 0], proj))
    return np.stack([order[:-1], order[1:]], axis=1)


def _unique_ints(key: np.ndarray) -> np.ndarray:
    """``np.unique`` of a 1-D int array (sorted, distinct), by sort and mask."""
    key = np.sort(key)
    if len(key) > 1:
        keep = np.empty(len(key), dtype=bool)
        keep[0] = True
        np.not_equal(key[1:], key[:-1], out=keep[1:])
        key = key[keep]
    return key


def _unique_points(pts: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``np.unique(pts, axis=0, return_index=True, return_inverse=True)`` for (N, 2) float
    points, without its structured-dtype sort: a stable lexsort by (x, y), the same order
    and the same first copies."""
    n = len(pts)
    order = np.lexsort((pts[:, 1], pts[:, 0]))
    sp = pts[order]
    new = np.empty(n, dtype=bool)
    new[0] = True
    np.logical_or(sp[1:, 0] != sp[:-1, 0], sp[1:, 1] != sp[:-1, 1], out=new[1:])
    inverse = np.empty(n, dtype=np.intp)
    inverse[order] = np.cumsum(new) - 1
    return sp[new], order[new], inverse


def unique_pairs(e: np.ndarray, m: int) -> np.ndarray:
    """``np.unique(np.sort(e, axis=1), axis=0)`` for (K, 2) indices in 0..m-1, by int64
    keys ``i * m + j`` (same rows, same order, same dtype)."""
    a, b = e[:, 0].astype(np.int64), e[:, 1].astype(np.int64)
    key = _unique_ints(np.minimum(a, b) * m + np.maximum(a, b))
    return np.stack([key // m, key % m], axis=1).astype(e.dtype)


def _length(d: np.ndarray) -> np.ndarray:
    """``np.linalg.norm(d, axis=1)`` of (E, 2) vectors, the same values (the sum of the
    two squares, then its square root) without numpy's slow reduction over a short axis."""
    return np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1])


def pruned_delaunay(points: np.ndarray, cutoff: float,
                    cache: DelaunayCache | None = None) -> Graph:
    """Delaunay triangulation of ``points`` without the edges longer than ``cutoff``.

    Args:
        points: ``(N, 2)`` float positions.
        cutoff: the maximum connection length ``D`` (edges with length ``<= cutoff`` stay).
        cache: last call's triangulation (of the same agents, moved), repaired by edge flips
            instead of calling Qhull when it can be proved to be the Delaunay triangulation
            of ``points`` (:mod:`swarm_mj.growth.retriangulate`); updated in place. The
            graph is the same with or without it.

    Returns:
        The :class:`Graph` of connections. N = 0, 1, 2, collinear and coincident points are
        handled (module docstring).
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    n = len(pts)
    if n < 2:
        return Graph(n, np.zeros((0, 2), dtype=np.int64))
    if cache is not None:
        pts = np.ascontiguousarray(pts)
        if cache.update(pts):
            cache.reused += 1
            return Graph._of_csr(n, *pruned_graph(pts, cache.tri, cache.nbr, n, float(cutoff)))
    uniq, first, inverse = _unique_points(pts)
    m = len(uniq)
    if m >= 3:
        try:
            tri = Delaunay(uniq)
            s = tri.simplices
            if cache is not None and m == n and not len(tri.coplanar):
                cache.load(pts, first[s], tri.neighbors)
                cache.rebuilt += 1
            e = np.concatenate([s[:, [0, 1]], s[:, [1, 2]], s[:, [0, 2]]])
            if len(tri.coplanar):
                # points Qhull merged into a nearby vertex: connect them to that vertex
                e = np.concatenate([e, tri.coplanar[:, [0, 2]]])
        except QhullError:
            e = _line_edges(uniq)
    else:
        e = _line_edges(uniq)
    if len(e):
        e = unique_pairs(e, m)
        e = e[_length(uniq[e[:, 0]] - uniq[e[:, 1]]) <= cutoff]
    if m == n:
        # unique() sorted the points; map back to the caller's indices
        return Graph(n, first[e] if len(e) else e)
    # coincident points: every copy gets the edges of the position, copies are chained
    rep_edges = first[e] if len(e) else np.zeros((0, 2), dtype=np.int64)
    order = np.lexsort((np.arange(n), inverse))
    grp = inverse[order]
    same = grp[1:] == grp[:-1]
    chain = np.stack([order[:-1][same], order[1:][same]], axis=1)
    parts = [rep_edges, chain]
    if len(rep_edges):
        copies = order[first[grp] != order]  # agents that are not the first copy
        # for each non-first copy c of position u, copy every edge (first[u], w) -> (c, w)
        g0 = Graph(n, rep_edges)
        for c in copies:
            nb = g0.neighbours(int(first[inverse[c]]))
            if len(nb):
                parts.append(np.stack([np.full(len(nb), c), nb], axis=1))
    return Graph(n, np.concatenate(parts))
