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


class LocalStop:
    """Every robot's own "am I done?" judgement, ticked once per control period.

    Args:
        n: number of robots.
        hold_ticks: quiet ticks after which a robot is done (>= 1).
        max_move: how far a quiet robot may drift from where its quiet period began, m.
        near: only connections shorter than this count as its neighbourhood, m.

    :meth:`update` runs the kernel ``local_stop_kernels.local_stop_update``.
    """

    def __init__(self, n: int, hold_ticks: int, max_move: float, near: float = np.inf):
        self.n, self.hold, self.max_move = int(n), max(1, int(hold_ticks)), float(max_move)
        self.near = float(near)
        self.quiet = np.zeros(self.n, dtype=np.int64)  # (N,) consecutive quiet ticks
        self._track: np.ndarray | None = None  # (hold + 1, N, 2) m, own recent positions
        self._ticks = 0
        self._last: tuple[np.ndarray, ...] | None = None

    def update(self, edges: np.ndarray, links: np.ndarray, in_state: np.ndarray,
               out_state: np.ndarray, positions: np.ndarray) -> np.ndarray:
        """One tick; returns (N,) bool: the robots that are done.

        Args:
            edges: (E, 2) int, this tick's connections.
            links: (L, 3) int, ``(parent, child, port)``.
            in_state, out_state: (N, P) port states.
            positions: (N, 2) m, the robots' positions after this tick's motion.
        """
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
