"""The compiled Delaunay kernels (:mod:`swarm_mj.growth.delaunay_kernels`) do exactly what
the numpy reference path does: the same flips into the same slots, the same counters and
failures, the same graph arrays (``np.array_equal``, dtypes, shapes), on moving flocks and
on degenerate inputs; and their sum is ``np.sum``, bit for bit."""

import numpy as np
import pytest

import swarm_mj.growth.neighbourhood as nb
from swarm_mj.growth.delaunay_kernels import pruned_graph
from swarm_mj.growth.neighbourhood import Graph, pruned_delaunay
from swarm_mj.growth.pairwise_sum_kernels import pairwise_sum
from swarm_mj.growth.retriangulate import DelaunayCache


@pytest.fixture(autouse=True)
def _cache_at_every_size(monkeypatch):
    monkeypatch.setattr(nb, "CACHE_MIN_AGENTS", 0)  # the kernels on small inputs too


def _same_graph(a, b):
    assert a.n == b.n
    for name in ("edges", "indptr", "indices"):
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype and x.shape == y.shape and np.array_equal(x, y), name


def _same_cache(k, r):
    """Compiled cache ``k`` and reference ``r`` hold the same triangulation, slot for slot,
    and have counted the same."""
    assert (k.tri is None) == (r.tri is None)
    if k.tri is not None:
        for name in ("tri", "nbr", "opp"):
            assert np.array_equal(getattr(k, name), getattr(r, name)), name
    assert ((k.reused, k.rebuilt, k.flips, k.rounds, k.splits, k.why)
            == (r.reused, r.rebuilt, r.flips, r.rounds, r.splits, r.why))


def _replay(seq, cutoffs=(0.3, np.inf)):
    """Feed both caches the point sets ``seq``; every graph and state equal; the caches."""
    k, r = DelaunayCache(), DelaunayCache(compiled=False)
    for pts in seq:
        for cutoff in cutoffs:
            _same_graph(pruned_delaunay(pts, cutoff, cache=k),
                        pruned_delaunay(pts, cutoff, cache=r))
            _same_cache(k, r)
    return k


def test_pairwise_sum_is_numpy_sum():
    rng = np.random.default_rng(0)
    for m in [*range(0, 300), 1000, 1029, 4097, 8192, 8193, 20011]:
        a = rng.normal(size=m + 5) * 10.0 ** rng.integers(-8, 8, m + 5)
        assert pairwise_sum(a, 3, m) == np.sum(a[3:3 + m])


def _walk(n, ticks, step, seed, jumps=False):
    """Positions of a drifting flock (smooth random velocities); with ``jumps`` a robot
    teleports now and then (triangles turned over) and hull robots step out."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(0.0, 0.2 * np.sqrt(n), (n, 2))
    v = rng.normal(0.0, step, (n, 2))
    for k in range(ticks):
        v = 0.9 * v + rng.normal(0.0, 0.3 * step, (n, 2))
        x = x + v
        if jumps and k % 5 == 2:
            x[k % n] = rng.uniform(0.0, 0.2 * np.sqrt(n), 2)
        if jumps and k % 5 == 4:
            x[np.argmax(x[:, 0])] += (0.2, 0.0)
        yield x.copy()


@pytest.mark.parametrize(("n", "step", "seed", "jumps"), [
    (30, 0.01, 0, False), (250, 0.004, 1, False), (250, 0.02, 2, True), (120, 0.05, 3, True),
])
def test_moving_flock_same_flips_as_numpy(n, step, seed, jumps):
    k = _replay(list(_walk(n, 40, step, seed, jumps)))
    assert k.reused > 10 and k.flips > 0  # the flips were exercised


def test_robots_along_a_wall_same_as_numpy():
    """Robots in a row along a wall (thin triangles) jostling: repairs that go half way
    first (``splits``), the same in both paths."""
    rng = np.random.default_rng(0)
    bulk = rng.uniform((0.0, 0.3), (3.0, 1.5), (40, 2))
    seq = [np.r_[bulk + rng.normal(0.0, 0.002, bulk.shape),
                 np.c_[np.linspace(0.0, 3.0, 16), rng.uniform(0.0, 0.01, 16)]]
           for _ in range(8)]
    k = _replay(seq)
    assert k.splits > 0


def test_failures_same_as_numpy(monkeypatch):
    """Moves that the repair cannot prove, one per reason, and moves that it can: each
    update succeeds or fails the same way, for the same reason, after the same flips (one
    attempt each: no halving of the motion)."""
    from scipy.spatial import ConvexHull

    import swarm_mj.growth.retriangulate as rt

    rng = np.random.default_rng(5)
    base = rng.uniform(0.0, 2.0, (80, 2))
    ref = DelaunayCache(compiled=False)
    pruned_delaunay(base, np.inf, cache=ref)
    a, b, c = ref.tri[0]
    h = ConvexHull(base).vertices
    cases = []
    for name, i, to in [("flat triangle", c, 0.5 * (base[a] + base[b])),
                        ("near-collinear hull", h[1], 0.5 * (base[h[0]] + base[h[2]])),
                        ("turned over inside", h[1], base.mean(axis=0) + 0.01),
                        ("", h[1], base[h[1]] + 3.0 * (base[h[1]] - base.mean(axis=0)))]:
        moved = base.copy()
        moved[i] = to
        cases.append((name, moved, 40))
    cases += [("near-cocircular", base * 1e-3, 40),  # below the margins at this scale
              ("turned over inside", base * (-1.0, 1.0), 40),  # mirrored: all turned over
              ("rounds", base + rng.normal(0.0, 0.02, base.shape), 1)]
    nan = base.copy()
    nan[7] = np.nan  # (Qhull refuses it; the repair must not prove anything)
    cases += [("hull", nan, 40), ("flat triangle", np.where(base > 1.9, np.inf, base), 40)]
    cases += [(None, base + rng.normal(0.0, s, base.shape), 40)
              for s in (0.002, 0.02, 0.05, 0.1, 0.3) for _ in range(3)]
    monkeypatch.setattr(rt, "_SPLITS", 0)
    for why, moved, rounds in cases:
        monkeypatch.setattr(rt, "_MAX_ROUNDS", rounds)
        k, r = DelaunayCache(), DelaunayCache(compiled=False)
        pruned_delaunay(base, np.inf, cache=k)
        pruned_delaunay(base, np.inf, cache=r)
        with np.errstate(invalid="ignore"):
            assert k.update(moved) == r.update(moved)
        _same_cache(k, r)
        assert why is None or k.why == why


@pytest.mark.parametrize("case", ["grid", "cocircular", "duplicates", "collinear", "small",
                                  "near_grid", "near_duplicate", "scaled"])
def test_degenerate_inputs_same_as_numpy(case):
    rng = np.random.default_rng(11)
    g = np.stack(np.meshgrid(np.arange(8.0), np.arange(6.0)), axis=-1).reshape(-1, 2) * 0.1
    jit = g + rng.normal(0.0, 1e-3, g.shape)
    seqs = {
        "grid": [jit, g, g + 1e-14, jit, jit + 1e-13],  # every quad cocircular
        "cocircular": [np.c_[np.cos(a), np.sin(a)] for a in
                       [np.linspace(0, 2 * np.pi, 13)[:-1] + e for e in (0.0, 1e-13, 0.0)]],
        "duplicates": [np.r_[rng.random((30, 2)), rng.random((3, 2))][[*range(33), 0, 5]]
                       for _ in range(3)],
        "collinear": [np.c_[np.linspace(0, 1, 20), 0.5 * np.linspace(0, 1, 20)],
                      np.c_[np.linspace(0, 1, 20), 0.5 * np.linspace(0, 1, 20) + 1e-15]],
        "small": [rng.random((k, 2)) for k in (0, 1, 2, 3, 3, 4, 3, 5, 5)],
        "near_grid": [g + rng.normal(0, s, g.shape) for s in (1e-3, 1e-9, 1e-12, 1e-3, 0.0)],
        "near_duplicate": [np.r_[rng.random((40, 2)), [[0.5, 0.5], [0.5, 0.5 + d]]]
                           for d in (1e-3, 1e-9, 1e-13, 1e-3)],
        "scaled": [(rng.random((50, 2)) - 0.5) * s for s in (1e-6, 1e6, 1e6, 1.0)],
    }
    base = seqs[case]
    _replay(base + base[::-1], cutoffs=(0.15, np.inf))


@pytest.mark.parametrize("cutoff", [0.0, 0.05, 0.1, 0.2, np.inf, np.nan])
def test_pruned_graph_is_the_numpy_graph(cutoff):
    """The kernel's graph of a triangulation = the numpy path's: the same pruning (edges of
    exactly the cutoff's length stay), the same arrays."""
    g = np.stack(np.meshgrid(np.arange(9.0), np.arange(7.0)), axis=-1).reshape(-1, 2) * 0.1
    pts = g + np.random.default_rng(2).normal(0.0, 0.01, g.shape)
    pts[5] = pts[4] + (0.1, 0.0)  # one edge exactly 0.1 long
    cache = DelaunayCache()
    pruned_delaunay(pts, 1.0, cache=cache)
    n = len(pts)
    edges, indptr, indices, keys = pruned_graph(pts, cache.tri, cache.nbr, n, float(cutoff))
    i, j = np.divmod(cache.edge_keys(), n)
    d = pts[i] - pts[j]
    keep = np.sqrt(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1]) <= cutoff
    ref = Graph._of_sorted_pairs(n, i[keep], j[keep])
    _same_graph(Graph._of_csr(n, edges, indptr, indices, keys), ref)
    assert np.array_equal(keys, ref.edges[:, 0].astype(np.int64) * n + ref.edges[:, 1])
    assert np.array_equal(ref.has_edges(i, j), Graph._of_csr(
        n, edges, indptr, indices, keys).has_edges(i, j))


def test_compiled_cache_serves_small_flocks_too(monkeypatch):
    """The compiled cache repairs at every size (20 robots: the paper's flocks); a numpy-path
    cache leaves flocks under CACHE_MIN_AGENTS to Qhull. The graphs are the same."""
    monkeypatch.setattr(nb, "CACHE_MIN_AGENTS", 100)
    k, r = DelaunayCache(), DelaunayCache(compiled=False)
    for pts in _walk(20, 10, 0.005, 4):
        _same_graph(pruned_delaunay(pts, 0.3, cache=k), pruned_delaunay(pts, 0.3, cache=r))
    assert k.reused >= 8 and r.reused == 0 and r.rebuilt == 0
