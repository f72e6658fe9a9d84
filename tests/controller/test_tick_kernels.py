"""The compiled kernels of the tick's bookkeeping (swarm_mj/sim/kernels.py) give exactly
what the numpy functions they stand for give: the floods of the flag and the call, the
spring pairs and their linked flags, the settled test's open ports, and the robot-local
stop over sequences of ticks."""

import numpy as np
import pytest

from swarm_mj.controller.local_stop import LocalStop
from swarm_mj.growth.neighbourhood import unique_pairs
from swarm_mj.sim.edges import (
    callers_of,
    flood_calls,
    flood_flags,
    floods,
    linked_edges,
    motion_edges,
    open_pairs_left,
    open_pairs_left_numpy,
    spring_edges,
)
from swarm_mj.sim.kernels import mean_xy


def random_edges(rng, n, sorted_distinct=True):
    """(E, 2) int64 connections of n robots: sorted distinct i < j, or any rows."""
    if sorted_distinct:
        e = unique_pairs(rng.integers(0, n, (int(rng.integers(0, 3 * n + 1)), 2)), n)
        return e[e[:, 0] != e[:, 1]].astype(np.int64).reshape(-1, 2)
    return rng.integers(0, n, (int(rng.integers(0, 3 * n + 1)), 2)).astype(np.int64)


@pytest.mark.parametrize("seed", range(6))
def test_floods_equal_flood_flags_callers_and_flood_calls(seed):
    rng = np.random.default_rng(seed)
    for k in range(20):
        n = int(rng.integers(1, 50))
        radio = random_edges(rng, n, sorted_distinct=k % 2 == 0)  # duplicates, any order
        flags = rng.random(n) < 0.3
        calls = np.where(rng.random(n) < 0.2, 1 << 20, rng.integers(0, 8, n)).astype(np.int64)
        inside, silent = rng.random(n) < 0.4, rng.random(n) < 0.1
        out_state = rng.integers(0, 3, (n, int(rng.integers(1, 4)))).astype(np.int8)
        seed_robot = int(rng.integers(n))
        got_flags, got_calls, got_callers = floods(flags, calls, radio, seed_robot, inside,
                                                   silent, out_state)
        callers = callers_of(inside, silent, out_state)
        for got, want in ((got_flags, flood_flags(flags, radio, seed_robot)),
                          (got_callers, callers), (got_calls, flood_calls(calls, radio, callers))):
            assert got.dtype == want.dtype and np.array_equal(got, want)


@pytest.mark.parametrize("seed", range(6))
def test_spring_edges_equal_motion_edges_and_linked_edges(seed):
    rng = np.random.default_rng(100 + seed)
    for k in range(25):
        n = int(rng.integers(2, 50))
        near = random_edges(rng, n, sorted_distinct=k % 5 != 4)
        tied = rng.integers(0, n, (int(rng.integers(0, 10)), 3)).astype(np.int64)
        tied[:, 2] = rng.integers(-1, 3, len(tied))
        if len(near) and len(tied):  # tied pairs over connections, reversed and repeated
            for r in range(0, len(tied), 2):
                tied[r, :2] = near[rng.integers(len(near))][:: 1 if r % 4 else -1]
            tied = np.concatenate([tied, tied[:2]])
        if k % 7 == 3:
            near = near[:1]
        got_pairs, got_linked = spring_edges(near, tied, n)
        want_pairs = motion_edges(near, tied)
        want_linked = linked_edges(want_pairs, tied, n)
        assert got_pairs.dtype == want_pairs.dtype and np.array_equal(got_pairs, want_pairs)
        assert got_linked.dtype == want_linked.dtype and np.array_equal(got_linked, want_linked)


@pytest.mark.parametrize("seed", range(4))
def test_open_pairs_left_equals_the_numpy_test(seed):
    rng = np.random.default_rng(200 + seed)
    answers = set()
    for _ in range(60):
        n, p = int(rng.integers(1, 30)), int(rng.integers(1, 5))
        inside, silent = rng.random(n) < 0.5, rng.random(n) < 0.1
        in_state = np.where(rng.random((n, p)) < 0.15, 0, rng.integers(1, 3, (n, p)))
        out_state = np.where(rng.random((n, p)) < 0.15, 0, rng.integers(1, 3, (n, p)))
        closing = rng.random(p) < 0.3
        args = (inside, silent, in_state.astype(np.int8), out_state.astype(np.int8), closing)
        want = open_pairs_left_numpy(*args)
        assert open_pairs_left(*args) == want
        answers.add(want)
    assert answers == {True, False}


def local_stop_ticks(rng, n, ticks):
    """A random sequence of local-stop inputs: connections, links and ports that change
    now and then, positions that jitter, drift, and sit on the thresholds."""
    pos = rng.uniform(0, 1, (n, 2))
    edges = random_edges(rng, n)
    links = np.zeros((0, 3), dtype=np.int64)
    in_state = rng.integers(0, 3, (n, 2)).astype(np.int8)
    out_state = rng.integers(0, 3, (n, 2)).astype(np.int8)
    seq = []
    for t in range(ticks):
        if rng.random() < 0.3:
            edges = random_edges(rng, n)
        if rng.random() < 0.3:
            links = rng.integers(0, n, (int(rng.integers(0, 5)), 3)).astype(np.int64)
            links[:, 2] = rng.integers(0, 2, len(links))
        if rng.random() < 0.2:
            in_state = in_state.copy()
            in_state[rng.integers(n), rng.integers(2)] = rng.integers(0, 3)
        pos = pos + rng.normal(0, 0.002, (n, 2)) * (rng.random((n, 1)) < 0.5)
        if t % 4 == 0 and n > 1:  # robot 1 at exactly 0.3 m (near) from robot 0
            pos[1] = pos[0] + [0.3, 0.0]
        seq.append((edges, links, in_state, out_state, pos.copy()))
    return seq


@pytest.mark.parametrize("seed", range(6))
def test_local_stop_kernel_equals_the_numpy_update(seed):
    rng = np.random.default_rng(300 + seed)
    for hold, near in ((1, np.inf), (3, 0.3), (5, 0.3)):
        n = int(rng.integers(1, 40))
        a = LocalStop(n, hold, max_move=0.004, near=near, compiled=True)
        b = LocalStop(n, hold, max_move=0.004, near=near, compiled=False)
        done_any = False
        for args in local_stop_ticks(rng, n, 30):
            da, db = a.update(*args), b.update(*args)
            assert da.dtype == db.dtype and np.array_equal(da, db)
            assert np.array_equal(a.quiet, b.quiet)
            for x, y in zip(a._last, b._last, strict=True):  # the signatures and ports
                assert x.dtype == y.dtype and np.array_equal(x, y)
            done_any |= bool(da.any())
        assert done_any or n == 0


def test_mean_xy_equals_numpy_mean_over_the_rows():
    rng = np.random.default_rng(7)
    for n in (1, 2, 7, 9, 100, 1000, 4099):
        poses = rng.normal(0, 1, (n, 3)) * rng.uniform(0.01, 100) + rng.uniform(-50, 50)
        assert np.array_equal(mean_xy(poses), poses[:, :2].mean(axis=0))
        view = np.column_stack([poses, poses])[:, 1:4]  # a strided view, as world.poses is not
        assert np.array_equal(mean_xy(view), view[:, :2].mean(axis=0))
