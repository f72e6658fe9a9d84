"""The tick's fast paths against numpy's own functions: squared-length thresholds for
``np.hypot(...) < limit``, binary search for ``np.isin``."""

import numpy as np
import pytest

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
