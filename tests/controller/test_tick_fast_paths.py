"""The tick's fast paths give exactly (bit for bit) what the numpy calls they replace gave:
squared-length thresholds for ``np.hypot(...) < limit``, binary search for ``np.isin``,
sorted insertion for ``unique_pairs``, per-column sensor reductions, nested ``np.where``
for ``np.select``."""

import numpy as np
import pytest

from swarm_mj.controller.drive import DriveParams, unicycle_to_wheels
from swarm_mj.controller.flock import FlockController, directed_edges
from swarm_mj.controller.local_stop_kernels import _shorter
from swarm_mj.growth.neighbourhood import unique_pairs
from swarm_mj.sim.edges import linked_edges


@pytest.mark.parametrize("seed", range(5))
def test_shorter_than_matches_hypot(seed):
    rng = np.random.default_rng(seed)
    limit = float(rng.uniform(0.01, 2.0))
    ang = rng.uniform(0, 2 * np.pi, 4000)
    # lengths on, just around and far from the limit, and odd values
    r = limit * np.r_[np.ones(1000), 1 + rng.normal(0, 1e-15, 1000),
                      1 + rng.normal(0, 1e-9, 1000), rng.uniform(0, 3, 1000)]
    dx, dy = r * np.cos(ang), r * np.sin(ang)
    dx[:5] = [np.nan, np.inf, -np.inf, 1e200, 0.0]
    dy[:5] = [0.0, 1.0, 0.0, 1e200, 0.0]
    for lim in (limit, np.inf, 0.0):
        lo2, hi2 = lim * lim * (1.0 - 1e-9), lim * lim * (1.0 + 1e-9)
        got = [_shorter(x, y, lo2, hi2, lim) for x, y in zip(dx, dy, strict=True)]
        assert np.array_equal(got, np.hypot(dx, dy) < lim)


@pytest.mark.parametrize("seed", range(10))
def test_linked_edges_match_isin(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 60))
    edges = unique_pairs(rng.integers(0, n, (int(rng.integers(0, 3 * n)), 2)), n)
    edges = edges[edges[:, 0] != edges[:, 1]].astype(np.int64)
    links = rng.integers(0, n, (int(rng.integers(0, 8)), 3))
    if len(edges) and len(links):
        links[0, :2] = edges[rng.integers(len(edges))][::-1]  # a link over a connection
    a, b = links[:, 0], links[:, 1]
    keys = edges[:, 0] * n + edges[:, 1]
    ref = (np.isin(keys, np.minimum(a, b) * n + np.maximum(a, b)) if len(links) and len(edges)
           else np.zeros(len(edges), dtype=bool))
    assert np.array_equal(linked_edges(edges, links, n), ref)


def test_unicycle_to_wheels_matches_reduction():
    rng = np.random.default_rng(4)
    p = DriveParams(0.015, 0.09, 10.0, 2.0, 0.001)
    v, w = rng.normal(0, 0.3, 3000), rng.normal(0, 10, 3000)
    v[:3] = [np.nan, 0.0, 1e3]
    half = 0.5 * p.axle_track
    wheels = np.stack([(v - w * half) / p.wheel_radius, (v + w * half) / p.wheel_radius], -1)
    peak = np.max(np.abs(wheels), axis=-1, keepdims=True)
    scale = np.where(peak > p.max_wheel_speed, p.max_wheel_speed / np.maximum(peak, 1e-300), 1.0)
    assert np.array_equal(unicycle_to_wheels(v, w, p), wheels * scale, equal_nan=True)


def test_lowest_calls_matches_unique():
    rng = np.random.default_rng(5)
    n = 200
    edges = unique_pairs(rng.integers(0, n, (600, 2)), n)
    edges = edges[edges[:, 0] != edges[:, 1]]
    owner, other, _ = directed_edges(edges, n)

    class S:
        calls = rng.integers(0, 6, n)
        in_structure = rng.random(n) < 0.2

    who, rows = FlockController._lowest_calls(None, S, owner, other)
    key = S.calls[other]
    starts = np.flatnonzero(np.r_[True, owner[1:] != owner[:-1]])
    lowest = np.repeat(np.minimum.reduceat(key, starts), np.diff(np.r_[starts, len(owner)]))
    cand = np.flatnonzero(key == lowest)
    firsts = cand[np.unique(owner[cand], return_index=True)[1]]
    use = ~S.in_structure[owner[firsts]] & (key[firsts] < S.calls[owner[firsts]])
    assert np.array_equal(who, owner[firsts][use]) and np.array_equal(rows, firsts[use])
