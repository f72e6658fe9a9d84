"""The flip-repaired Delaunay triangulation (``pruned_delaunay(..., cache=)``) gives exactly
the graph of a fresh Qhull triangulation: same arrays, order and dtypes, tick after tick of
a moving flock, and on degenerate inputs (which it hands to Qhull)."""

import numpy as np
import pytest

from swarm_mj.growth.neighbourhood import pruned_delaunay
from swarm_mj.growth.retriangulate import DelaunayCache


def _assert_same(a, b):
    assert a.n == b.n
    for name in ("edges", "indptr", "indices"):
        x, y = getattr(a, name), getattr(b, name)
        assert x.dtype == y.dtype and x.shape == y.shape and np.array_equal(x, y), name


def _flock(n, ticks, step, seed, repel=0.0):
    """Positions (ticks, n, 2) of a drifting flock: smooth random velocities, robots pushed
    apart when closer than ``repel`` (m), some leaving and rejoining the hull."""
    rng = np.random.default_rng(seed)
    side = 0.2 * np.sqrt(n)
    x = rng.uniform(0.0, side, (n, 2))
    v = rng.normal(0.0, step, (n, 2))
    out = []
    for _ in range(ticks):
        v = 0.9 * v + rng.normal(0.0, 0.3 * step, (n, 2))
        x = x + v
        if repel:
            from scipy.spatial import cKDTree
            for i, j in cKDTree(x).query_pairs(repel):
                d = x[j] - x[i]
                push = 0.5 * (repel - np.hypot(*d)) * d / max(np.hypot(*d), 1e-9)
                x[i] -= push
                x[j] += push
        out.append(x.copy())
    return out


@pytest.mark.parametrize(("n", "step", "seed", "cutoff"), [
    (40, 0.01, 0, 0.432), (300, 0.004, 1, 0.432), (600, 0.003, 2, np.inf), (150, 0.02, 3, 0.3),
])
def test_moving_flock_same_graph_as_fresh(n, step, seed, cutoff):
    cache = DelaunayCache()
    for pts in _flock(n, 60, step, seed, repel=0.06):
        _assert_same(pruned_delaunay(pts, cutoff), pruned_delaunay(pts, cutoff, cache=cache))
    # the cache did its job: most ticks were flips, not Qhull, and some edges did flip
    assert cache.reused > 40 and cache.flips > 0


def test_cache_survives_hull_changes_and_jumps():
    rng = np.random.default_rng(7)
    pts = rng.uniform(0.0, 3.0, (200, 2))
    cache = DelaunayCache()
    for k in range(80):
        pts = pts + rng.normal(0.0, 0.004, pts.shape)
        if k % 10 == 3:  # a robot teleports across the flock (triangles turned over)
            pts[k % 200] = rng.uniform(0.0, 3.0, 2)
        if k % 10 == 6:  # a hull robot walks out, another in
            pts[np.argmax(pts[:, 0])] += (0.3, 0.0)
            pts[np.argmin(pts[:, 1])] += (0.0, 0.5)
        _assert_same(pruned_delaunay(pts, np.inf), pruned_delaunay(pts, np.inf, cache=cache))
    assert cache.reused > 30 and cache.rebuilt >= 2


def test_robots_along_a_wall_repaired_in_halves():
    """A robot of a row along a wall crosses two thin triangles in one tick: no single flip
    mends the turned-over triangle, the repair goes half way first (``splits``) instead of
    calling Qhull, and the graph is Qhull's."""
    rng = np.random.default_rng(1)
    bulk = rng.uniform((0.0, 0.3), (3.0, 1.5), (40, 2))
    cache = DelaunayCache()
    for _ in range(10):
        pts = np.r_[bulk, np.c_[np.linspace(0.0, 3.0, 16), rng.uniform(0.0, 0.01, 16)]]
        _assert_same(pruned_delaunay(pts, np.inf), pruned_delaunay(pts, np.inf, cache=cache))
    assert cache.splits >= 5 and cache.rebuilt <= 3 and cache.reused >= 7


@pytest.mark.parametrize("case", ["grid", "cocircular", "duplicates", "collinear", "small",
                                  "near_grid", "near_duplicate", "scaled"])
def test_adversarial_inputs_same_graph_as_fresh(case):
    rng = np.random.default_rng(11)
    g = np.stack(np.meshgrid(np.arange(8.0), np.arange(6.0)), axis=-1).reshape(-1, 2) * 0.1
    seqs = {
        "grid": [g, g, g + 1e-14, g],  # every quad cocircular
        "cocircular": [np.c_[np.cos(a), np.sin(a)] for a in
                       [np.linspace(0, 2 * np.pi, 13)[:-1] + e for e in (0.0, 1e-13, 0.0)]],
        "duplicates": [np.r_[rng.random((30, 2)), rng.random((3, 2))][[*range(33), 0, 5]]
                       for _ in range(3)],
        "collinear": [np.c_[np.linspace(0, 1, 20), 0.5 * np.linspace(0, 1, 20)],
                      np.c_[np.linspace(0, 1, 20), 0.5 * np.linspace(0, 1, 20) + 1e-15]],
        "small": [rng.random((k, 2)) for k in (0, 1, 2, 3, 3, 4, 3)],
        "near_grid": [g + rng.normal(0, s, g.shape) for s in (1e-3, 1e-9, 1e-12, 1e-3, 0.0)],
        "near_duplicate": [np.r_[rng.random((40, 2)), [[0.5, 0.5], [0.5, 0.5 + d]]]
                           for d in (1e-3, 1e-9, 1e-13, 1e-3)],
        "scaled": [(rng.random((50, 2)) - 0.5) * s for s in (1e-6, 1e6, 1e6, 1.0)],
    }
    cache = DelaunayCache()
    base = seqs[case]
    for pts in base + base[::-1]:
        for cutoff in (0.15, np.inf):
            _assert_same(pruned_delaunay(pts, cutoff), pruned_delaunay(pts, cutoff, cache=cache))


def test_degenerate_triangulations_go_to_qhull():
    g = np.stack(np.meshgrid(np.arange(5.0), np.arange(5.0)), axis=-1).reshape(-1, 2)
    cache = DelaunayCache()
    pruned_delaunay(g + 0.01 * np.random.default_rng(0).random(g.shape), 2.0, cache=cache)
    assert cache.rebuilt == 1
    pruned_delaunay(g, 2.0, cache=cache)  # exactly cocircular: not reused
    assert cache.reused == 0 and cache.rebuilt == 2
    assert cache.why in ("near-cocircular", "flat triangle", "near-collinear hull")
