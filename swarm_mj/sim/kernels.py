"""Compiled kernels of the tick's bookkeeping (the stages of :mod:`swarm_mj.sim.stages`):
the floods of the structure flag and the recruiters' call, the spring pairs and their
linked flags, the settled test and the flock's centre (called through
:mod:`swarm_mj.sim.edges`, the growth stage's settled test and
:meth:`swarm_mj.sim.camera.Camera.centre`; ``tests/controller/test_tick_kernels.py`` checks
them on cases worked by hand). The robot-local stop's kernel is the controller's:
:mod:`swarm_mj.controller.local_stop_kernels`.

Conventions as in :mod:`swarm_mj.sim.edges`: ``edges`` (E, 2) int64 rows i < j;
``links`` (L, 3) int64 rows ``(parent, child, port)``; N robots; P ports.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True)
def floods(flags, calls, radio, seed, inside, silent, out_state, open_code, no_call):
    """One hop of the flag and of the call, and who calls.

    The flag (the seed, or a connection held it last tick), the callers (inside, not
    silent, an open output port) and the call hop counts (0 on a caller, else 1 + the
    lowest among the connections, capped at ``no_call``); see
    :func:`swarm_mj.sim.edges.floods`. Of a robot's rows as first end (then as second
    end), the last one decides its flag, as the buffered numpy
    ``new[edges[:, 0]] |= flags[edges[:, 1]]`` of the first form did.

    Args:
        flags: (N,) bool; calls: (N,) int64; radio: (E, 2) int64; seed: the seed robot.
        inside, silent: (N,) bool; out_state: (N, P) int8; ``open_code``: OPEN.

    Returns:
        ``(flags (N,) bool, calls (N,) int64, callers (N,) bool)``.
    """
    n = flags.shape[0]
    m = radio.shape[0]
    new = np.zeros(n, dtype=np.bool_)
    new[seed] = True
    last = np.full(n, -1, dtype=np.int64)  # the last row that writes each robot
    for e in range(m):
        last[radio[e, 0]] = radio[e, 1]
    for i in range(n):
        if last[i] >= 0:
            new[i] = new[i] or flags[last[i]]
    last[:] = -1
    for e in range(m):
        last[radio[e, 1]] = radio[e, 0]
    for i in range(n):
        if last[i] >= 0:
            new[i] = new[i] or flags[last[i]]
    callers = np.zeros(n, dtype=np.bool_)
    for i in range(n):
        if inside[i] and not silent[i]:
            for k in range(out_state.shape[1]):
                if out_state[i, k] == open_code:
                    callers[i] = True
                    break
    hops = np.full(n, no_call, dtype=np.int64)
    for e in range(m):
        a, b = radio[e, 0], radio[e, 1]
        hops[a] = min(hops[a], calls[b] + 1)
    for e in range(m):
        a, b = radio[e, 0], radio[e, 1]
        hops[b] = min(hops[b], calls[a] + 1)
    for i in range(n):
        hops[i] = min(hops[i], no_call)
        if callers[i]:
            hops[i] = 0
    return new, hops, callers


@numba.njit(cache=True)
def spring_pairs(near, tied):
    """``(ok, pairs (M, 2) int64, linked (M,) bool)``: the spring pairs of
    :func:`swarm_mj.sim.edges.spring_edges` and which are tied, in one merge.

    ``ok`` is False (and the rest empty) unless ``near`` (E, 2) are sorted distinct rows
    ``0 <= i < j`` and ``tied`` (K, 3) is not empty: the pairs are then ``near`` with the
    tied pairs ``(min, max)`` that are not among them inserted in order, and ``linked``
    says which pairs are tied.
    """
    e_n = near.shape[0]
    k_n = tied.shape[0]
    if k_n == 0:
        return False, np.zeros((0, 2), dtype=np.int64), np.zeros(0, dtype=np.bool_)
    for e in range(e_n):
        a, b = near[e, 0], near[e, 1]
        bad = a < 0 or a >= b
        if e > 0:
            pa, pb = near[e - 1, 0], near[e - 1, 1]
            bad = bad or a < pa or (a == pa and b <= pb)
        if bad:
            return False, np.zeros((0, 2), dtype=np.int64), np.zeros(0, dtype=np.bool_)
    lo = np.empty(k_n, dtype=np.int64)
    hi = np.empty(k_n, dtype=np.int64)
    for k in range(k_n):
        a, b = tied[k, 0], tied[k, 1]
        if a < 0 or b < 0:
            return False, np.zeros((0, 2), dtype=np.int64), np.zeros(0, dtype=np.bool_)
        lo[k], hi[k] = min(a, b), max(a, b)
    order = np.argsort(lo * (np.max(hi) + 1) + hi)
    out = np.empty((e_n + k_n, 2), dtype=np.int64)
    linked = np.zeros(e_n + k_n, dtype=np.bool_)
    m = 0
    e = 0
    a, b = np.int64(0), np.int64(0)
    prev_a, prev_b = np.int64(-1), np.int64(-1)
    for t in range(k_n + 1):
        if t < k_n:
            a, b = lo[order[t]], hi[order[t]]
            if a == prev_a and b == prev_b:
                continue  # the same tied pair again
            prev_a, prev_b = a, b
        # copy the connections before (a, b); all of them after the last tied pair
        while e < e_n and (t == k_n or near[e, 0] < a or (near[e, 0] == a and near[e, 1] < b)):
            out[m, 0], out[m, 1] = near[e, 0], near[e, 1]
            m += 1
            e += 1
        if t == k_n:
            break
        out[m, 0], out[m, 1] = a, b
        linked[m] = True
        m += 1
        if e < e_n and near[e, 0] == a and near[e, 1] == b:
            e += 1  # a tied pair over a connection: once
    return True, out[:m].copy(), linked[:m].copy()


@numba.njit(cache=True)
def open_pairs_left(inside, silent, in_state, out_state, closing, open_code):
    """``np.any(recruiters & acceptors)`` of ``Trial.settled``: some port type has an open
    output port on a live robot in the structure and an open input port on a live robot
    outside it (inside it, for a closing port type: ``closing`` (P,) bool)."""
    n, p = out_state.shape[0], out_state.shape[1]
    recruit = np.zeros(p, dtype=np.bool_)
    accept = np.zeros(p, dtype=np.bool_)
    for i in range(n):
        if silent[i]:
            continue
        for k in range(p):
            if inside[i] and out_state[i, k] == open_code:
                recruit[k] = True
            if in_state[i, k] == open_code and inside[i] == closing[k]:
                accept[k] = True
    for k in range(p):
        if recruit[k] and accept[k]:
            return True
    return False


@numba.njit(cache=True)
def mean_xy(poses):
    """``poses[:, :2].mean(axis=0)`` (2,) of poses (N, 3), N >= 1: numpy's reduction over
    the rows is a plain running sum from 0.0 (not pairwise), then a division by N."""
    sx, sy = 0.0, 0.0
    for i in range(poses.shape[0]):
        sx += poses[i, 0]
        sy += poses[i, 1]
    out = np.empty(2)
    out[0] = sx / poses.shape[0]
    out[1] = sy / poses.shape[0]
    return out


@numba.njit(cache=True)
def still(history, k, window, max_move):
    """The stop rule's test (:class:`swarm_mj.sim.stop_rule.StopRule`): every robot moved less
    than ``max_move`` (m) over the last ``window`` ticks; ``history`` (window + 1, N, 2) is
    a ring buffer of positions whose newest row is tick ``k``. ``hypot`` is the C library's,
    as ``np.hypot``'s; a NaN distance is not still."""
    a = history[k % (window + 1)]
    b = history[(k - window) % (window + 1)]
    for i in range(a.shape[0]):
        if not np.hypot(a[i, 0] - b[i, 0], a[i, 1] - b[i, 1]) < max_move:
            return False
    return True
