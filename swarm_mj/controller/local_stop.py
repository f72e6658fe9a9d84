"""The robot-local stop: each robot decides by itself that it is done.

The simulator's stop rule (:func:`swarm_mj.sim.run_trial`) knows every robot's
ports and positions; no robot does. Here every robot judges from its own view only:

- its connections closer than ``near`` (which robots, m) are the same as last tick
  (connections at the edge of the range, which a robot resting near D makes and loses
  as it jitters by a millimetre, do not count);
- its own ports (input and output states) and its own links are the same as last tick;
- its own net displacement over the last ``hold_ticks`` ticks is below ``max_move`` (m)
  (odometry; a robot that jitters in place counts as still, as in the global rule).

A tick where the first two hold is quiet; anything else restarts the count. A robot that
has been quiet for ``hold_ticks`` ticks and has not moved is *done*. It changes nothing in
its behaviour (the global rule stays the judge of a trial); the run records when every
robot was done at once (``t_local_stop_s`` in ``metrics.json``).

Signatures: a robot's set of connections (or of links) is summarised by the count and two
wrapping sums of a 64-bit mix of the partners' ids: equal sets give equal signatures;
different sets differ except with probability about 2^-64 per change.
"""

from __future__ import annotations

import numpy as np

from swarm_mj.controller import local_stop_kernels

_MIX1 = np.uint64(0x9E3779B97F4A7C15)
_MIX2 = np.uint64(0xC2B2AE3D27D4EB4F)


def _mix(x: np.ndarray, m: np.uint64) -> np.ndarray:
    """A 64-bit hash of non-negative ints (M,) (splitmix64's finaliser)."""
    z = (x.astype(np.uint64) + np.uint64(1)) * m
    z ^= z >> np.uint64(31)
    z *= _MIX2
    z ^= z >> np.uint64(29)
    return z


def shorter_than(dx: np.ndarray, dy: np.ndarray, limit: float) -> np.ndarray:
    """``np.hypot(dx, dy) < limit`` (M,) bool, the same booleans, with ``np.hypot`` (slow)
    only for the vectors whose squared length is within 1e-9 of ``limit ** 2``: elsewhere
    the squared length (relative error < 1e-15) decides."""
    with np.errstate(over="ignore", invalid="ignore"):
        q = dx * dx + dy * dy
    lim2 = float(limit) * float(limit)
    out = q < lim2 * (1.0 - 1e-9)
    unsure = ~out & ~(q > lim2 * (1.0 + 1e-9))  # NaN and overflow land here too
    if unsure.any():
        out[unsure] = np.hypot(dx[unsure], dy[unsure]) < limit
    return out


def set_signature(owner: np.ndarray, item: np.ndarray, n: int) -> np.ndarray:
    """(n, 3) uint64 signature of each robot's set of items: for robot ``owner[r]`` the item
    ``item[r]`` (both (M,) non-negative ints). Rows: count, sum of two different mixes."""
    item = np.asarray(item, dtype=np.int64)
    return _signature(owner, _mix(item, _MIX1), _mix(item, _MIX2), n)


def _signature(owner: np.ndarray, mix1: np.ndarray, mix2: np.ndarray, n: int) -> np.ndarray:
    """:func:`set_signature` from the items' two mixes (M,) uint64, already computed."""
    sig = np.zeros((n, 3), dtype=np.uint64)
    if len(owner):
        owner = np.asarray(owner, dtype=np.int64)
        with np.errstate(over="ignore"):
            np.add.at(sig[:, 0], owner, np.uint64(1))
            np.add.at(sig[:, 1], owner, mix1)
            np.add.at(sig[:, 2], owner, mix2)
    return sig


class _MixTable:
    """The two mixes of the ints 0..size-1, computed once (grown on demand)."""

    def __init__(self):
        self.m1 = self.m2 = np.zeros(0, dtype=np.uint64)

    def __call__(self, item: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        top = int(item.max()) + 1 if len(item) else 0
        if top > len(self.m1):
            ids = np.arange(max(top, 2 * len(self.m1)), dtype=np.int64)
            self.m1, self.m2 = _mix(ids, _MIX1), _mix(ids, _MIX2)
        return self.m1[item], self.m2[item]


class LocalStop:
    """Every robot's own "am I done?" judgement, ticked once per control period.

    Args:
        n: number of robots.
        hold_ticks: quiet ticks after which a robot is done (>= 1).
        max_move: how far a quiet robot may drift from where its quiet period began, m.
        near: only connections shorter than this count as its neighbourhood, m.
        compiled: :meth:`update` runs the kernel ``local_stop_kernels.local_stop_update``
            (False: :meth:`update_numpy`, its reference; the same results).
    """

    def __init__(self, n: int, hold_ticks: int, max_move: float, near: float = np.inf,
                 compiled: bool = True):
        self.n, self.hold, self.max_move = int(n), max(1, int(hold_ticks)), float(max_move)
        self.near = float(near)
        self.compiled = bool(compiled)
        self.quiet = np.zeros(self.n, dtype=np.int64)  # (N,) consecutive quiet ticks
        self._track: np.ndarray | None = None  # (hold + 1, N, 2) m, own recent positions
        self._ticks = 0
        self._last: tuple[np.ndarray, ...] | None = None
        self._mixes = _MixTable()  # _mix of partner ids: the same values, looked up

    def update(self, edges: np.ndarray, links: np.ndarray, in_state: np.ndarray,
               out_state: np.ndarray, positions: np.ndarray) -> np.ndarray:
        """One tick; returns (N,) bool: the robots that are done.

        Args:
            edges: (E, 2) int, this tick's connections.
            links: (L, 3) int, ``(parent, child, port)``.
            in_state, out_state: (N, P) port states.
            positions: (N, 2) m, the robots' positions after this tick's motion.
        """
        if not self.compiled:
            return self.update_numpy(edges, links, in_state, out_state, positions)
        n = self.n
        pos = np.ascontiguousarray(positions, dtype=float)
        e = np.ascontiguousarray(edges, dtype=np.int64).reshape(-1, 2)
        lk = np.ascontiguousarray(links, dtype=np.int64).reshape(-1, 3)
        ins, outs = np.ascontiguousarray(in_state), np.ascontiguousarray(out_state)
        has_last = self._last is not None
        if not has_last:
            self._last = (np.zeros((n, 3), dtype=np.uint64), np.zeros((n, 3), dtype=np.uint64),
                          np.zeros_like(ins), np.zeros_like(outs))
            self._track = np.repeat(pos[None], self.hold + 1, axis=0)
        self._ticks += 1
        near2, move2 = self.near * self.near, self.max_move * self.max_move
        return local_stop_kernels.local_stop_update(
            e, lk, ins, outs, pos, near2 * (1.0 - 1e-9), near2 * (1.0 + 1e-9), self.near,
            *self._last, has_last, self._track, self._ticks, self.hold,
            move2 * (1.0 - 1e-9), move2 * (1.0 + 1e-9), self.max_move, self.quiet)

    def update_numpy(self, edges: np.ndarray, links: np.ndarray, in_state: np.ndarray,
                     out_state: np.ndarray, positions: np.ndarray) -> np.ndarray:
        """:meth:`update` by numpy passes (the reference of the kernel)."""
        n = self.n
        pos = np.asarray(positions, dtype=float)
        e = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
        dif = pos[e[:, 0]] - pos[e[:, 1]]
        e = e[shorter_than(dif[:, 0], dif[:, 1], self.near)]
        lk = np.asarray(links, dtype=np.int64).reshape(-1, 3)
        mix = self._mixes
        nbrs = _signature(np.concatenate([e[:, 0], e[:, 1]]),
                          *mix(np.concatenate([e[:, 1], e[:, 0]])), n)
        # a link is seen by both ends: partner id and port, and which end this robot is
        p = max(1, in_state.shape[1])
        partner = np.concatenate([lk[:, 1] * 2 * p + 2 * lk[:, 2],
                                  lk[:, 0] * 2 * p + 2 * lk[:, 2] + 1])
        mine = _signature(np.concatenate([lk[:, 0], lk[:, 1]]), *mix(partner), n)
        state = (nbrs, mine, np.asarray(in_state).copy(), np.asarray(out_state).copy())
        if self._last is None:
            changed = np.ones(n, dtype=bool)
            self._track = np.repeat(pos[None], self.hold + 1, axis=0)
        else:
            changed = np.zeros(n, dtype=bool)
            for now, before in zip(state, self._last, strict=True):
                diff = now.reshape(n, -1) != before.reshape(n, -1)
                for col in range(diff.shape[1]):  # = np.any(diff, axis=1), column by column
                    changed |= diff[:, col]
        self._last = state
        self._ticks += 1
        self._track[self._ticks % (self.hold + 1)] = pos
        then = self._track[(self._ticks - self.hold) % (self.hold + 1)]
        moved = pos - then
        still = shorter_than(moved[:, 0], moved[:, 1], self.max_move)
        self.quiet = np.where(changed, 0, self.quiet + 1)
        return (self.quiet >= self.hold) & still
