"""Pruned Delaunay and complete graphs, including the degenerate inputs."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import Delaunay

from swarm_mj.growth import Graph, complete_graph, pruned_delaunay


def check_graph(g):
    e = g.edges
    assert e.dtype == np.int32 and e.shape[1] == 2
    assert (e[:, 0] < e[:, 1]).all()
    assert [tuple(r) for r in e.tolist()] == sorted({tuple(r) for r in e.tolist()})
    assert g.indptr.shape == (g.n + 1,) and g.indptr[-1] == 2 * len(e)
    for i in range(g.n):
        nb = g.neighbours(i)
        assert (np.diff(nb) > 0).all()
        for j in nb:
            assert g.has_edge(i, int(j)) and g.has_edge(int(j), i)
    assert sum(len(g.neighbours(i)) for i in range(g.n)) == 2 * len(e)


@pytest.mark.parametrize("pts,edges", [
    (np.zeros((0, 2)), []),
    ([[0.0, 0.0]], []),
    ([[0.0, 0.0], [1.0, 0.0]], [(0, 1)]),
    ([[0.0, 0.0], [5.0, 0.0]], []),  # longer than the cutoff
    ([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], [(0, 1), (0, 2), (1, 2)]),
    ([[3.0, 0.0], [1.0, 0.0], [2.0, 0.0], [0.0, 0.0]], [(0, 2), (1, 2), (1, 3)]),  # collinear
    ([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [0.5, 0.5]], [(0, 3), (1, 2), (1, 3)]),  # diagonal
    ([[0.0, 0.0], [0.0, 0.0]], [(0, 1)]),  # coincident
    ([[0.0, 0.0], [0.0, 0.0], [0.0, 0.0]], [(0, 1), (1, 2)]),
    ([[0.0, 0.0], [1e-15, 0.0], [1.0, 0.0], [0.0, 1.0]],  # Qhull merges 0 and 1
     [(0, 1), (0, 2), (0, 3), (2, 3)]),
    ([[0.0, 0.0], [1.0, 0.0], [0.0, 0.0], [0.0, 1.0]],
     [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]),
])
def test_degenerate_inputs(pts, edges):
    g = pruned_delaunay(np.asarray(pts, dtype=float).reshape(-1, 2), 1.5)
    check_graph(g)
    assert [tuple(r) for r in g.edges.tolist()] == edges


@settings(max_examples=40, deadline=None)
@given(n=st.integers(3, 60), seed=st.integers(0, 2**32 - 1), cutoff=st.floats(0.2, 5.0))
def test_matches_scipy_delaunay_pruned(n, seed, cutoff):
    pts = np.random.default_rng(seed).uniform(0, 4, size=(n, 2))
    g = pruned_delaunay(pts, cutoff)
    check_graph(g)
    s = Delaunay(pts).simplices
    ref = {tuple(sorted((int(a), int(b)))) for tri in s for a, b in
           ((tri[0], tri[1]), (tri[1], tri[2]), (tri[0], tri[2]))}
    ref = {e for e in ref if np.linalg.norm(pts[e[0]] - pts[e[1]]) <= cutoff}
    assert {tuple(r) for r in g.edges.tolist()} == ref


@settings(max_examples=30, deadline=None)
@given(n=st.integers(2, 40), seed=st.integers(0, 2**32 - 1))
def test_grid_and_duplicates_never_crash(n, seed):
    rng = np.random.default_rng(seed)
    pts = rng.integers(0, 3, size=(n, 2)).astype(float)  # many coincident/collinear points
    g = pruned_delaunay(pts, 10.0)
    check_graph(g)
    # every copy of a position is connected to the other copies
    for i in range(n):
        for j in range(n):
            if i != j and (pts[i] == pts[j]).all():
                assert g.has_edge(i, j) or any(
                    g.has_edge(i, k) and g.has_edge(k, j) for k in range(n))


def test_large_input_is_fast_and_mostly_connected():
    import time

    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    n = 10000
    pts = np.random.default_rng(0).uniform(0, np.sqrt(n / 4), size=(n, 2))
    t = time.perf_counter()
    g = pruned_delaunay(pts, 1.0)
    assert time.perf_counter() - t < 5.0
    adj = coo_matrix((np.ones(len(g.edges)), (g.edges[:, 0], g.edges[:, 1])), shape=(n, n))
    _, labels = connected_components(adj, directed=False)
    assert np.bincount(labels).max() > 0.9 * n


def test_graph_from_edges_and_complete_graph():
    g = Graph(4, [(3, 1), (1, 3), (0, 2), (2, 2)])
    assert g.edges.tolist() == [[0, 2], [1, 3]]
    assert not g.has_edge(0, 1) and g.has_edge(3, 1)
    c = complete_graph(4)
    assert c.neighbours(2).tolist() == [0, 1, 3]
    assert c.has_edge(0, 3) and not c.has_edge(1, 1)
    assert c.edges.tolist() == [[0, 1], [0, 2], [0, 3], [1, 2], [1, 3], [2, 3]]
    check_graph(c)
    a = np.zeros((4, 1), dtype=bool)
    b = np.zeros((4, 1), dtype=bool)
    a[1, 0] = b[1, 0] = True  # the only candidates are the same agent: no pair
    assert not c.any_pair(a, b) and not Graph(4, c.edges).any_pair(a, b)
    b[2, 0] = True
    assert c.any_pair(a, b) and Graph(4, c.edges).any_pair(a, b)
    assert complete_graph(0).neighbours is not None and complete_graph(1).degree().tolist() == [0]
