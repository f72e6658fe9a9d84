"""The compiled kernels of the tick's bookkeeping (swarm_mj/sim/kernels.py) on cases worked
by hand and against numpy's own ``np.unique`` / ``np.isin``: the floods of the flag and the
call, the spring pairs and their linked flags, the settled test's open ports, and the flock's
centre (the robot-local stop's: tests/controller/test_local_stop.py)."""

import numpy as np
import pytest

from swarm_mj.growth import CLOSED, OPEN
from swarm_mj.growth.neighbourhood import unique_pairs
from swarm_mj.sim.edges import NO_CALL, floods, open_pairs_left, spring_edges
from swarm_mj.sim.kernels import mean_xy


def random_edges(rng, n, sorted_distinct=True):
    """(E, 2) int64 connections of n robots: sorted distinct i < j, or any rows."""
    if sorted_distinct:
        e = unique_pairs(rng.integers(0, n, (int(rng.integers(0, 3 * n + 1)), 2)), n)
        return e[e[:, 0] != e[:, 1]].astype(np.int64).reshape(-1, 2)
    return rng.integers(0, n, (int(rng.integers(0, 3 * n + 1)), 2)).astype(np.int64)


def test_floods_by_hand():
    """A chain 0-1-2-3 and a lone robot 4. The flag: the seed, or a connection held it
    last tick (as first end, then as second end, of a robot's rows the last decides). The
    call: 0 on the caller (robot 3: inside, not silent, an open output port; robot 1's open
    port is outside, robot 2's silent), else 1 + the lowest among the connections, capped."""
    radio = np.array([[0, 1], [1, 2], [2, 3]], dtype=np.int64)
    flags = np.array([False, True, False, False, True])
    calls = np.array([NO_CALL, 3, 1, 0, 7], dtype=np.int64)
    inside = np.array([False, False, True, True, False])
    silent = np.array([False, False, True, False, False])
    out_state = np.full((5, 2), CLOSED, dtype=np.int8)
    out_state[[1, 2, 3], 1] = OPEN
    new_flags, new_calls, callers = floods(flags, calls, radio, 0, inside, silent, out_state)
    assert new_flags.tolist() == [True, False, True, False, False]
    assert new_calls.tolist() == [4, 2, 1, 0, NO_CALL]
    assert callers.tolist() == [False, False, False, True, False]
    assert new_flags.dtype == bool and new_calls.dtype == np.int64


def test_flood_flags_hear_the_last_row_of_each_end():
    """Robot 0 in rows (0, 1) and (0, 2): robot 1's flag is not heard, robot 2's (the last
    row) decides; robot 2 as second end of (0, 2) hears robot 0; nothing reaches past the
    cap of NO_CALL either."""
    radio = np.array([[0, 1], [0, 2]], dtype=np.int64)
    none = np.zeros(3, dtype=bool)
    out = np.full((3, 1), CLOSED, dtype=np.int8)
    got, calls, _ = floods(np.array([False, True, False]), np.full(3, NO_CALL), radio, 1,
                           none, none, out)
    assert got.tolist() == [False, True, False]
    assert calls.tolist() == [NO_CALL] * 3
    got, *_ = floods(np.array([False, False, True]), np.full(3, NO_CALL), radio, 1, none,
                     none, out)
    assert got.tolist() == [True, True, False]


def test_spring_edges_by_hand():
    """The connections with the tied pairs (min, max) inserted in order, once each (a tied
    pair over a connection, reversed, repeated, or a closing pull ``port = -1``), and which
    are tied; connections in any order are sorted first; no tied pairs: the connections."""
    near = np.array([[0, 1], [1, 2], [2, 3]], dtype=np.int64)
    tied = np.array([[2, 0, 0], [1, 0, 1], [1, 0, 1], [3, 2, -1]], dtype=np.int64)
    pairs, linked = spring_edges(near, tied, 4)
    assert pairs.tolist() == [[0, 1], [0, 2], [1, 2], [2, 3]]
    assert linked.tolist() == [True, True, False, True]
    pairs, linked = spring_edges(np.array([[1, 2], [1, 0], [2, 1]]), tied[:1], 3)
    assert pairs.tolist() == [[0, 1], [0, 2], [1, 2]] and pairs.dtype == np.int64
    assert linked.tolist() == [False, True, False]
    pairs, linked = spring_edges(near, np.zeros((0, 3), dtype=np.int64), 4)
    assert pairs is near and linked.tolist() == [False] * 3


@pytest.mark.parametrize("seed", range(6))
def test_spring_edges_are_numpys_unique_union_and_isin(seed):
    rng = np.random.default_rng(100 + seed)
    for k in range(25):
        n = int(rng.integers(2, 50))
        near = random_edges(rng, n, sorted_distinct=k % 5 != 4)
        near = near[near[:, 0] != near[:, 1]]
        tied = rng.integers(0, n, (int(rng.integers(1, 10)), 3)).astype(np.int64)
        if len(near):  # tied pairs over connections, reversed and repeated
            for r in range(0, len(tied), 2):
                tied[r, :2] = near[rng.integers(len(near))][:: 1 if r % 4 else -1]
            tied = np.concatenate([tied, tied[:2]])
        tied = tied[tied[:, 0] != tied[:, 1]]
        if not len(tied):
            continue
        pairs, linked = spring_edges(near, tied, n)
        both = np.concatenate([near, tied[:, :2]])
        want = np.unique(np.sort(both, axis=1), axis=0)
        assert np.array_equal(pairs, want)
        keys = np.sort(tied[:, :2], axis=1) @ [n, 1]
        assert np.array_equal(linked, np.isin(pairs @ [n, 1], keys))


def test_open_pairs_left_by_hand():
    """Port type 0: robot 0 (inside) recruits, robot 1 (outside) accepts: a link can be
    made, unless robot 1 is silent (or robot 0); a closing port type needs its acceptor
    inside."""
    inside = np.array([True, False, True])
    quiet = np.zeros(3, dtype=bool)
    out_state = np.full((3, 1), CLOSED, dtype=np.int8)
    in_state = np.full((3, 1), CLOSED, dtype=np.int8)
    out_state[0, 0], in_state[1, 0] = OPEN, OPEN
    plain, closing = np.array([False]), np.array([True])
    assert open_pairs_left(inside, quiet, in_state, out_state, plain)
    assert not open_pairs_left(inside, np.array([False, True, False]), in_state, out_state,
                               plain)
    assert not open_pairs_left(inside, np.array([True, False, False]), in_state, out_state,
                               plain)
    assert not open_pairs_left(inside, quiet, in_state, out_state, closing)
    in_state[2, 0] = OPEN  # an open input port inside: a closing link can be made
    assert open_pairs_left(inside, quiet, in_state, out_state, closing)
    assert open_pairs_left(inside, quiet, in_state, out_state, plain)


def test_mean_xy_is_numpys_mean_over_the_rows():
    rng = np.random.default_rng(7)
    for n in (1, 2, 7, 9, 100, 1000, 4099):
        poses = rng.normal(0, 1, (n, 3)) * rng.uniform(0.01, 100) + rng.uniform(-50, 50)
        assert np.array_equal(mean_xy(poses), poses[:, :2].mean(axis=0))
        view = np.column_stack([poses, poses])[:, 1:4]  # a strided view, as world.poses is not
        assert np.array_equal(mean_xy(view), view[:, :2].mean(axis=0))
