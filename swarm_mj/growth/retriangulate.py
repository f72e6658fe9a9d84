"""Keep last tick's Delaunay triangulation and repair it by edge flips, proving the result.

Robots move a little per tick, so the Delaunay triangulation of their new positions is
last tick's with a few edges flipped (N = 1000 robots: ~36 flips per tick). Qhull rebuilds
it from scratch (~2.3 ms at N = 1000); :class:`DelaunayCache` instead flips the edges that
are no longer locally Delaunay (Lawson's algorithm, in rounds of independent flips) and then checks,
with safety margins, that what it holds *is* the Delaunay triangulation of the new points:

* the triangulation is kept on the sphere: the N points plus a vertex "at infinity" (index
  N), with one "ghost" triangle ``(a, b, N)`` per convex-hull edge ``a -> b`` (clockwise,
  the outside on the left), so that a robot leaving or joining the hull is an edge flip
  like any other;
* every real triangle is positively oriented (counter-clockwise) by a margin;
* every edge between two real triangles is locally Delaunay by a margin (the opposite
  vertex strictly outside the circumcircle: in-circle test);
* the hull is strictly convex at every vertex by a margin, and turns once (2 pi) in all.

A triangulation with positively oriented triangles whose boundary is a simple convex
polygon covers the hull exactly once (a piecewise-linear, orientation-preserving map of a
disc of degree one); a triangulation of the hull whose edges are all locally Delaunay is
the Delaunay triangulation (Delaunay's lemma); with the strict margins no four points are
near a common circle and no three hull points near a common line, so the Delaunay
triangulation is unique and Qhull, whose rounding is some 10^4 times below the margins,
returns the same triangles. Anything else -- a triangle turned over away from the hull, a
near-degenerate test, too many rounds, coincident points -- falls back to Qhull, and the
cache restarts from Qhull's triangulation. The graph built from either is the same.

A triangle turned over that no flip mends is most often a robot that crossed two thin
triangles in one tick (robots in a row along a wall): the repair then goes half way first
and on from there (``_toward``, at most ``_SPLITS`` halvings deep); the intermediate
triangulations are proved like any other, and only the last one counts.

The repair runs as a compiled kernel (:func:`.delaunay_kernels.repair`); the tests check
the graph it gives against Qhull's (``scipy.spatial.Delaunay``) tick after tick.

Margins (``S`` = max(1, largest absolute coordinate), m): orientation determinants
(twice the signed area) must exceed ``_TOL * S^2``; the in-circle determinant of a real
edge must exceed ``_TOL * S^2 * (2 A + 4 l^2)``, ``A`` the triangle's area and ``l`` its
longest side, which bounds the distance of the lifted point to the lifted plane in Qhull's
coordinates (``Qbb``: the paraboloid scaled to ``S``) from below by ``_TOL * S``.
"""

from __future__ import annotations

import numpy as np

import swarm_mj.growth.delaunay_kernels as delaunay_kernels
from swarm_mj.growth.geometry import turn

#: Relative safety margin of every geometric test (Qhull's rounding is ~1e-15 S).
_TOL = 1e-11
#: At most this many rounds of independent flips per update, else Qhull.
_MAX_ROUNDS = 40
#: At most this many halvings of a tick's motion when triangles turned over (``_toward``).
_SPLITS = 4

_NEXT = np.array([1, 2, 0])
_PREV = np.array([2, 0, 1])


class DelaunayCache:
    """Last tick's Delaunay triangulation of ``n`` distinct points, on the sphere.

    ``tri`` (T, 3) int64 vertex indices (N = the vertex at infinity), real triangles
    counter-clockwise; ``nbr`` (T, 3) int64, ``nbr[t, k]`` the triangle across the edge
    opposite ``tri[t, k]``; ``opp[t, k]`` the slot of ``t`` in that neighbour. Counters
    ``reused``, ``rebuilt``, ``flips`` and ``rounds`` say how updates went, ``why`` why the
    last one needed Qhull (for tests and benchmarks).
    """

    def __init__(self):
        self.n = -1
        self.tri: np.ndarray | None = None
        self.nbr: np.ndarray | None = None
        self.opp: np.ndarray | None = None
        self.points: np.ndarray | None = None  # (N, 2): what tri is the triangulation of
        self.reused = 0
        self.rebuilt = 0
        self.flips = 0
        self.rounds = 0
        self.splits = 0  # halvings of a tick's motion (see _toward)
        self.why = ""  # why the last update needed Qhull

    # ------------------------------------------------------------------ set up
    def reset(self) -> None:
        self.n, self.tri, self.nbr, self.opp, self.points = -1, None, None, None, None

    def load(self, points: np.ndarray, simplices: np.ndarray, neighbors: np.ndarray) -> None:
        """Start from Qhull's triangulation of ``points`` (N, 2) (caller's indices):
        ``simplices``, ``neighbors`` (T0, 3) as ``scipy.spatial.Delaunay`` gives them."""
        n = len(points)
        tri = np.array(simplices, dtype=np.int64)
        nbr = np.array(neighbors, dtype=np.int64)
        flip = turn(points[tri[:, 0]], points[tri[:, 1]], points[tri[:, 2]]) < 0
        tri[flip] = tri[flip][:, [0, 2, 1]]
        nbr[flip] = nbr[flip][:, [0, 2, 1]]
        t0 = len(tri)
        ht, hk = np.nonzero(nbr < 0)  # hull slots: edge opposite tri[ht, hk]
        h = len(ht)
        if h < 3:
            self.reset()
            return
        # real edge p -> q (counter-clockwise in t); its ghost is (q, p, N)
        p = tri[ht, _NEXT[hk]]
        q = tri[ht, _PREV[hk]]
        ghost = t0 + np.arange(h)
        gtri = np.stack([q, p, np.full(h, n)], axis=1)
        start = np.full(n + 1, -1, dtype=np.int64)
        end = np.full(n + 1, -1, dtype=np.int64)
        start[q] = ghost  # ghost (a, b, N) starts at a = q, ends at b = p
        end[p] = ghost
        gnbr = np.stack([start[p], end[q], ht], axis=1)  # opposite a: edge (b, N); b: (N, a)
        if np.any(gnbr < 0):
            self.reset()
            return
        nbr[ht, hk] = ghost
        self.tri = np.concatenate([tri, gtri])
        self.nbr = np.concatenate([nbr, gnbr])
        # opp[t, k]: the slot of t in its neighbour nbr[t, k]
        self.opp = np.argmax(self.nbr[self.nbr] == np.arange(len(self.nbr))[:, None, None],
                             axis=2)
        self.n = n
        self.points = np.array(points, dtype=np.float64)  # those the triangulation is of

    # ------------------------------------------------------------------ update
    def update(self, points: np.ndarray) -> bool:
        """Flip the held triangulation to the Delaunay triangulation of ``points`` (N, 2)
        (the same points as last time, moved). True when it is proved to be it (see the
        module docstring); False when Qhull is needed (the cache is then emptied)."""
        if self.tri is None or len(points) != self.n:
            return False
        pts = np.ascontiguousarray(points, dtype=np.float64)
        ok = self._toward(self.points, pts, _SPLITS)
        if ok:
            self.points = pts.copy()
        else:
            self.reset()
        return ok

    def _toward(self, old: np.ndarray, new: np.ndarray, splits: int) -> bool:
        """Repair the triangulation held (proved for ``old`` (N, 2)) into that of ``new``.
        A triangle turned over that no flip mends is most often a robot that crossed two
        thin triangles in one tick (robots along a wall); when that stops the repair, go
        half way first, then on (at most ``splits`` halvings deep), from the triangulation
        as the failed attempt left it. Every attempt proves its result from scratch (its
        first round tests every edge; flips keep the triangulation of the sphere
        consistent), so it does not matter where an attempt starts, and only the last
        attempt's proof counts: the triangulation is proved for ``new`` or not at all."""
        if self._attempt(new):
            return True
        if splits == 0 or self.why != "turned over inside":
            return False
        self.splits += 1
        mid = old + 0.5 * (new - old)
        return self._toward(old, mid, splits - 1) and self._toward(mid, new, splits - 1)

    def _attempt(self, pts: np.ndarray) -> bool:
        """One repair towards ``pts`` (N, 2) contiguous, by the kernel."""
        code, rounds, flips = delaunay_kernels.repair(
            pts, self.tri, self.nbr, self.opp, self.n, _TOL, _MAX_ROUNDS)
        self.rounds += rounds
        self.flips += flips
        return code == delaunay_kernels.OK or self._fail(delaunay_kernels.WHY[code])

    def _fail(self, why: str) -> bool:
        self.why = why
        return False
