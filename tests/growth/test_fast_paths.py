"""The fast unique/sort paths of the neighbourhood graphs and the medium give exactly what
the np.unique(axis=0) / lexsort / per-message constructions they replace gave."""

import numpy as np
import pytest

from swarm_mj.controller.flock import directed_edges
from swarm_mj.growth.neighbourhood import (
    Graph,
    _unique_points,
    complete_graph,
    pruned_delaunay,
    unique_pairs,
)


def _reference_graph_arrays(n, edges):
    e = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    if len(e):
        e = np.sort(e, axis=1)
        e = e[e[:, 0] != e[:, 1]]
        e = np.unique(e, axis=0)
    e = e.astype(np.int32).reshape(-1, 2)
    src = np.concatenate([e[:, 0], e[:, 1]])
    dst = np.concatenate([e[:, 1], e[:, 0]])
    order = np.lexsort((dst, src))
    return e, dst[order].astype(np.int32)


@pytest.mark.parametrize("seed", range(20))
def test_graph_matches_unique_rows(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 50))
    edges = rng.integers(0, n, (int(rng.integers(0, 4 * n)), 2))  # duplicates, self-loops
    g = Graph(n, edges)
    e, indices = _reference_graph_arrays(n, edges)
    assert g.edges.dtype == e.dtype and np.array_equal(g.edges, e)
    assert g.indices.dtype == indices.dtype and np.array_equal(g.indices, indices)


def test_graph_range_check_unchanged():
    with pytest.raises(ValueError):
        Graph(3, [[0, 3]])
    with pytest.raises(ValueError):
        Graph(3, [[-1, 2]])
    assert len(Graph(3, [[-1, -1], [2, 2]]).edges) == 0  # self-loops go before the check


@pytest.mark.parametrize("seed", range(10))
def test_unique_points_matches_numpy(seed):
    rng = np.random.default_rng(seed)
    pts = rng.choice(np.array([0.0, -0.0, 0.5, -0.5, 1e-12, 1.0]), (int(rng.integers(1, 80)), 2))
    u, f, inv = np.unique(pts, axis=0, return_index=True, return_inverse=True)
    u2, f2, inv2 = _unique_points(pts)
    assert u.tobytes() == u2.tobytes() and np.array_equal(f, f2)
    assert np.array_equal(inv.reshape(-1), inv2)
    e = rng.integers(0, len(u), (50, 2)).astype(np.int32)
    ref = np.unique(np.sort(e, axis=1), axis=0)
    got = unique_pairs(e, len(u))
    assert got.dtype == ref.dtype and np.array_equal(got, ref)


@pytest.mark.parametrize("seed", range(5))
def test_has_edges_matches_has_edge(seed):
    rng = np.random.default_rng(seed)
    n = 30
    for g in (pruned_delaunay(rng.uniform(0, 1, (n, 2)), 0.3), complete_graph(n),
              Graph(n, np.zeros((0, 2), dtype=int))):
        i, j = rng.integers(0, n, 300), rng.integers(0, n, 300)
        one_by_one = [g.has_edge(int(a), int(b)) for a, b in zip(i, j, strict=True)]
        assert g.has_edges(i, j).tolist() == one_by_one


def test_directed_edges_matches_lexsort():
    rng = np.random.default_rng(0)
    e = rng.integers(0, 20, (60, 2))  # duplicates too: the sort must be stable
    owner, other, index = directed_edges(e, 20)
    o = np.concatenate([e[:, 0], e[:, 1]])
    t = np.concatenate([e[:, 1], e[:, 0]])
    order = np.lexsort((t, o))
    assert np.array_equal(owner, o[order]) and np.array_equal(other, t[order])
    assert np.array_equal(index, np.concatenate([np.arange(60), np.arange(60)])[order])


def test_edge_length_matches_norm():
    from swarm_mj.growth.neighbourhood import _length

    rng = np.random.default_rng(9)
    d = rng.normal(size=(20000, 2)) * 10.0 ** rng.integers(-8, 8, (20000, 1))
    d[:3] = [[np.nan, 0.0], [np.inf, 1.0], [0.0, 0.0]]
    assert np.array_equal(_length(d), np.linalg.norm(d, axis=1), equal_nan=True)


@pytest.mark.parametrize("seed", range(12))
def test_directed_order_matches_argsort(seed):
    from swarm_mj.growth.neighbourhood import directed_order

    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 300))
    e = rng.integers(0, n, (int(rng.integers(0, 4 * n)), 2))
    for edges in (unique_pairs(e[e[:, 0] != e[:, 1]], n), e):  # sorted distinct; anything
        edges = edges.astype(np.int64)
        owner = np.concatenate([edges[:, 0], edges[:, 1]])
        other = np.concatenate([edges[:, 1], edges[:, 0]])
        width = max(n, int(other.max()) + 1 if len(other) else 1)
        want = np.argsort(owner * width + other, kind="stable")
        assert np.array_equal(directed_order(edges, width), want)
