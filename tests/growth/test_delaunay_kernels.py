"""The compiled Delaunay kernels (:mod:`swarm_mj.growth.delaunay_kernels`) against Qhull
(``scipy.spatial.Delaunay``, through ``pruned_delaunay`` without a cache): the repair fails
for the reason it should and proves only what Qhull gives, the graph arrays are Qhull's
(``np.array_equal``, dtypes, shapes) at every cutoff and size. Moving flocks and
degenerate inputs: test_retriangulate.py."""

import numpy as np
import pytest

from swarm_mj.growth.delaunay_kernels import pruned_graph
from swarm_mj.growth.neighbourhood import Graph, pruned_delaunay
from swarm_mj.growth.retriangulate import DelaunayCache


def _same_graph(a, b):
    assert a.n == b.n
    for name in ("edges", "indptr", "indices"):
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype and x.shape == y.shape and np.array_equal(x, y), name


def _walk(n, ticks, step, seed):
    """Positions of a drifting flock (smooth random velocities)."""
    rng = np.random.default_rng(seed)
    x = rng.uniform(0.0, 0.2 * np.sqrt(n), (n, 2))
    v = rng.normal(0.0, step, (n, 2))
    for _ in range(ticks):
        v = 0.9 * v + rng.normal(0.0, 0.3 * step, (n, 2))
        x = x + v
        yield x.copy()


def test_failures_for_their_reasons_and_proofs_only_of_qhulls_graph(monkeypatch):
    """Moves that the repair cannot prove, one per reason, and moves that it can (one
    attempt each: no halving of the motion): a failure says why; a success holds Qhull's
    graph of the moved points."""
    from scipy.spatial import ConvexHull

    import swarm_mj.growth.retriangulate as rt

    rng = np.random.default_rng(5)
    base = rng.uniform(0.0, 2.0, (80, 2))
    first = DelaunayCache()
    pruned_delaunay(base, np.inf, cache=first)
    a, b, c = first.tri[0]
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
              for s in (0.002, 0.02, 0.05) for _ in range(3)]
    monkeypatch.setattr(rt, "_SPLITS", 0)
    proved = 0
    for why, moved, rounds in cases:
        monkeypatch.setattr(rt, "_MAX_ROUNDS", rounds)
        k = DelaunayCache()
        pruned_delaunay(base, np.inf, cache=k)
        with np.errstate(invalid="ignore"):
            ok = k.update(moved)
        assert ok == (why == "") or why is None
        if why:
            assert k.why == why
        if ok:
            proved += 1
            got = Graph._of_csr(80, *pruned_graph(moved, k.tri, k.nbr, 80, 0.3))
            _same_graph(got, pruned_delaunay(moved, 0.3))
    assert proved >= 6


def test_robots_along_a_wall_repaired_in_halves_to_qhulls_graph():
    """Robots in a row along a wall (thin triangles) jostling: repairs that go half way
    first (``splits``), each graph Qhull's."""
    rng = np.random.default_rng(0)
    bulk = rng.uniform((0.0, 0.3), (3.0, 1.5), (40, 2))
    k = DelaunayCache()
    for _ in range(8):
        pts = np.r_[bulk + rng.normal(0.0, 0.002, bulk.shape),
                    np.c_[np.linspace(0.0, 3.0, 16), rng.uniform(0.0, 0.01, 16)]]
        for cutoff in (0.3, np.inf):
            _same_graph(pruned_delaunay(pts, cutoff, cache=k), pruned_delaunay(pts, cutoff))
    assert k.splits > 0 and k.reused > 0


@pytest.mark.parametrize("cutoff", [0.0, 0.05, 0.1, 0.2, np.inf, np.nan])
def test_pruned_graph_is_qhulls_graph(cutoff):
    """The kernel's graph of a triangulation = Qhull's pruned at the cutoff (edges of
    exactly the cutoff's length stay; a NaN cutoff keeps none), the same arrays."""
    g = np.stack(np.meshgrid(np.arange(9.0), np.arange(7.0)), axis=-1).reshape(-1, 2) * 0.1
    pts = g + np.random.default_rng(2).normal(0.0, 0.01, g.shape)
    pts[5] = pts[4] + (0.1, 0.0)  # one edge exactly 0.1 long
    cache = DelaunayCache()
    pruned_delaunay(pts, 1.0, cache=cache)
    n = len(pts)
    edges, indptr, indices, keys = pruned_graph(pts, cache.tri, cache.nbr, n, float(cutoff))
    got = Graph._of_csr(n, edges, indptr, indices, keys)
    ref = pruned_delaunay(pts, cutoff)
    _same_graph(got, ref)
    assert np.array_equal(keys, ref.edges[:, 0].astype(np.int64) * n + ref.edges[:, 1])
    i, j = np.divmod(np.arange(n * n), n)
    assert np.array_equal(got.has_edges(i, j), ref.has_edges(i, j))
    assert (cutoff == 0.1) <= bool(got.has_edges(np.array([4]), np.array([5]))[0])


def test_the_cache_serves_small_flocks_too():
    """The cache repairs at every size (20 robots: the paper's flocks), Qhull's graphs."""
    k = DelaunayCache()
    for pts in _walk(20, 10, 0.005, 4):
        _same_graph(pruned_delaunay(pts, 0.3, cache=k), pruned_delaunay(pts, 0.3))
    assert k.reused >= 8
