"""Compiled kernel of the robot-local stop rule: one tick of
:meth:`~swarm_mj.controller.local_stop.LocalStop.update` (the rule and its signatures:
:mod:`swarm_mj.controller.local_stop`; cases worked by hand in
``tests/controller/test_local_stop.py``). numba, ``cache=True``, no ``fastmath``.
"""

from __future__ import annotations

import numba
import numpy as np

_MIX1 = np.uint64(0x9E3779B97F4A7C15)
_MIX2 = np.uint64(0xC2B2AE3D27D4EB4F)
_ONE = np.uint64(1)
_S29 = np.uint64(29)
_S31 = np.uint64(31)


@numba.njit(cache=True)
def _mix(x, m):
    """A 64-bit hash of one non-negative int (splitmix64's finaliser) with the multiplier
    ``m``."""
    z = (np.uint64(x) + _ONE) * m
    z ^= z >> _S31
    z *= _MIX2
    z ^= z >> _S29
    return z


@numba.njit(cache=True)
def _shorter(dx, dy, lo2, hi2, limit):
    """``np.hypot(dx, dy) < limit`` for one vector, the same boolean, with ``np.hypot``
    (slow) only where the squared length is within ``[lo2, hi2]`` (``limit ** 2`` times
    ``1 -+ 1e-9``): elsewhere the squared length (relative error < 1e-15) decides."""
    q = dx * dx + dy * dy
    if q < lo2:
        return True
    if q > hi2:
        return False
    return np.hypot(dx, dy) < limit  # also NaN and overflow


@numba.njit(cache=True)
def local_stop_update(edges, links, in_state, out_state, pos, near_lo2, near_hi2, near,
                      last_nbrs, last_mine, last_in, last_out, has_last, track, ticks, hold,
                      move_lo2, move_hi2, max_move, quiet):
    """One tick of :meth:`~swarm_mj.controller.local_stop.LocalStop.update`, in place.

    Args:
        edges: (E, 2) int64; links: (L, 3) int64; in_state, out_state: (N, P) int8;
            pos: (N, 2) m.
        near_lo2, near_hi2, near: the thresholds of :func:`_shorter` for ``near`` (m).
        last_nbrs, last_mine: (N, 3) uint64, last_in, last_out (N, P) int8: last tick's
            signatures and ports, overwritten with this tick's; ``has_last``: there was a
            last tick (else every robot changed).
        track: (hold + 1, N, 2) ring of positions; ``ticks``: this tick's count (>= 1).
        move_lo2, move_hi2, max_move: the thresholds of :func:`_shorter` for ``max_move``.
        quiet: (N,) int64 quiet ticks, updated.

    Returns:
        (N,) bool: the robots that are done.
    """
    n = pos.shape[0]
    nbrs = np.zeros((n, 3), dtype=np.uint64)
    for e in range(edges.shape[0]):
        a, b = edges[e, 0], edges[e, 1]
        if not _shorter(pos[a, 0] - pos[b, 0], pos[a, 1] - pos[b, 1], near_lo2, near_hi2,
                        near):
            continue
        nbrs[a, 0] += _ONE
        nbrs[a, 1] += _mix(b, _MIX1)
        nbrs[a, 2] += _mix(b, _MIX2)
        nbrs[b, 0] += _ONE
        nbrs[b, 1] += _mix(a, _MIX1)
        nbrs[b, 2] += _mix(a, _MIX2)
    mine = np.zeros((n, 3), dtype=np.uint64)
    p2 = 2 * max(1, in_state.shape[1])
    for r in range(links.shape[0]):
        a, b, k = links[r, 0], links[r, 1], links[r, 2]
        x = b * p2 + 2 * k
        mine[a, 0] += _ONE
        mine[a, 1] += _mix(x, _MIX1)
        mine[a, 2] += _mix(x, _MIX2)
        x = a * p2 + 2 * k + 1
        mine[b, 0] += _ONE
        mine[b, 1] += _mix(x, _MIX1)
        mine[b, 2] += _mix(x, _MIX2)
    slot = ticks % (hold + 1)
    then_slot = (ticks - hold) % (hold + 1)
    done = np.zeros(n, dtype=np.bool_)
    for i in range(n):
        changed = not has_last
        for c in range(3):
            if nbrs[i, c] != last_nbrs[i, c] or mine[i, c] != last_mine[i, c]:
                changed = True
            last_nbrs[i, c] = nbrs[i, c]
            last_mine[i, c] = mine[i, c]
        for c in range(in_state.shape[1]):
            if in_state[i, c] != last_in[i, c]:
                changed = True
            last_in[i, c] = in_state[i, c]
        for c in range(out_state.shape[1]):
            if out_state[i, c] != last_out[i, c]:
                changed = True
            last_out[i, c] = out_state[i, c]
        track[slot, i, 0] = pos[i, 0]
        track[slot, i, 1] = pos[i, 1]
        still = _shorter(pos[i, 0] - track[then_slot, i, 0], pos[i, 1] - track[then_slot, i, 1],
                         move_lo2, move_hi2, max_move)
        quiet[i] = 0 if changed else quiet[i] + 1
        done[i] = quiet[i] >= hold and still
    return done
