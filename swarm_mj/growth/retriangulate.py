"""Keep last tick's Delaunay triangulation and repair it by edge flips, proving the result.

Robots move a little per tick, so the Delaunay triangulation of their new positions is
last tick's with a few edges flipped (N = 1000 robots: ~36 flips per tick). Qhull rebuilds
it from scratch (~2.3 ms at N = 1000); :class:`DelaunayCache` instead flips the edges that
are no longer locally Delaunay (Lawson's algorithm, in vectorised rounds) and then checks,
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

The repair runs as a compiled kernel (:mod:`.delaunay_kernels`) that makes the same flips
as the numpy path ``_repair``, kept as the reference (``DelaunayCache(compiled=False)``).

Margins (``S`` = max(1, largest absolute coordinate), m): orientation determinants
(twice the signed area) must exceed ``_TOL * S^2``; the in-circle determinant of a real
edge must exceed ``_TOL * S^2 * (2 A + 4 l^2)``, ``A`` the triangle's area and ``l`` its
longest side, which bounds the distance of the lifted point to the lifted plane in Qhull's
coordinates (``Qbb``: the paraboloid scaled to ``S``) from below by ``_TOL * S``.
"""

from __future__ import annotations

import numpy as np

import swarm_mj.growth.delaunay_kernels as delaunay_kernels
from swarm_mj import fpmath

#: Relative safety margin of every geometric test (Qhull's rounding is ~1e-15 S).
_TOL = 1e-11
#: At most this many rounds of independent flips per update, else Qhull.
_MAX_ROUNDS = 40
#: At most this many halvings of a tick's motion when triangles turned over (``_toward``).
_SPLITS = 4

_NEXT = np.array([1, 2, 0])
_PREV = np.array([2, 0, 1])


def _orient(pa, pb, pc):
    """Twice the signed area of triangles (pa, pb, pc), each (K, 2): > 0 counter-clockwise."""
    return ((pb[:, 0] - pa[:, 0]) * (pc[:, 1] - pa[:, 1])
            - (pb[:, 1] - pa[:, 1]) * (pc[:, 0] - pa[:, 0]))


def _orient_at(x, y, a, b, c):
    """:func:`_orient` of the points with indices a, b, c (K,) into the coordinates x, y
    (M,)."""
    xa, ya = x[a], y[a]
    return (x[b] - xa) * (y[c] - ya) - (y[b] - ya) * (x[c] - xa)


def _incircle_at(x, y, a, b, c, d):
    """In-circle determinant of the points with indices d against counter-clockwise
    (a, b, c), all (K,) into the coordinates x, y (M,), computed relative to d: ``(det,
    l2)``, det > 0 when d is inside the circumcircle; l2 (K,) the largest squared distance
    from d to a, b, c."""
    xd, yd = x[d], y[d]
    adx, ady = x[a] - xd, y[a] - yd
    bdx, bdy = x[b] - xd, y[b] - yd
    cdx, cdy = x[c] - xd, y[c] - yd
    ad, bd, cd = adx * adx + ady * ady, bdx * bdx + bdy * bdy, cdx * cdx + cdy * cdy
    det = ad * (bdx * cdy - cdx * bdy) + bd * (cdx * ady - adx * cdy) + cd * (adx * bdy - bdx * ady)
    return det, np.maximum(np.maximum(ad, bd), cd)


class DelaunayCache:
    """Last tick's Delaunay triangulation of ``n`` distinct points, on the sphere.

    ``tri`` (T, 3) int64 vertex indices (N = the vertex at infinity), real triangles
    counter-clockwise; ``nbr`` (T, 3) int64, ``nbr[t, k]`` the triangle across the edge
    opposite ``tri[t, k]``; ``opp[t, k]`` the slot of ``t`` in that neighbour. Counters
    ``reused``, ``rebuilt``, ``flips`` and ``rounds`` say how updates went, ``why`` why the
    last one needed Qhull (for tests and benchmarks).

    ``compiled``: repair with the compiled kernel (:func:`.delaunay_kernels.repair`), which
    does what the numpy path :meth:`_repair` does, to the last flip; False: the numpy path
    (the reference).
    """

    def __init__(self, compiled: bool = True):
        self.compiled = bool(compiled)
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
        o = _orient(points[tri[:, 0]], points[tri[:, 1]], points[tri[:, 2]])
        flip = o < 0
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
        nt = len(self.tri)  # 2 N - 2 on the sphere, for every triangulation of N points
        base = np.arange(3 * nt)
        self._owner = base // 3
        self._nxt = base + np.tile(_NEXT - np.arange(3), nt)
        self._prv = base + np.tile(_PREV - np.arange(3), nt)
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
        """One repair towards ``pts`` (N, 2) contiguous: the kernel or the numpy path."""
        if not self.compiled:
            return self._repair(pts)
        code, rounds, flips = delaunay_kernels.repair(
            pts, self.tri, self.nbr, self.opp, self.n, _TOL, _MAX_ROUNDS)
        self.rounds += rounds
        self.flips += flips
        return code == delaunay_kernels.OK or self._fail(delaunay_kernels.WHY[code])

    def _repair(self, pts: np.ndarray) -> bool:
        n = self.n
        tri, nbr, opp = self.tri, self.nbr, self.opp
        tf, nf, of = tri.reshape(-1), nbr.reshape(-1), opp.reshape(-1)  # flat views
        scale = max(1.0, float(pts.max()), -float(pts.min()))
        tol_o = _TOL * scale * scale
        ext = np.concatenate([pts, np.zeros((1, 2))])  # row N: the vertex at infinity
        x, y = ext[:, 0].copy(), ext[:, 1].copy()  # contiguous: quicker gathers
        nt = len(tri)
        # per triangle: real (no vertex at infinity), and twice its signed area
        real = ~np.any(tri == n, axis=1)
        o_tri = _orient_at(x, y, tri[:, 0], tri[:, 1], tri[:, 2])
        if np.any(real & (np.abs(o_tri) <= tol_o)):
            return self._fail("flat triangle")
        inv = real & (o_tri < 0.0)
        # slot 3 t + k: the edge of t opposite tri[t, k]; NXT, PRV: the slots of its ends
        NXT, PRV = self._nxt, self._prv
        sl = np.flatnonzero(self._owner < nf)  # every edge once
        for _ in range(_MAX_ROUNDS):
            self.rounds += 1
            t = sl // 3
            u = nf[sl]
            su = 3 * u + of[sl]  # the same edge seen from u
            r, p, q, s = tf[sl], tf[NXT[sl]], tf[PRV[sl]], tf[su]
            # (1) two real, positive triangles: the in-circle test of s against t
            rr = real[t] & real[u] & ~inv[t] & ~inv[u]
            det, d2 = _incircle_at(x, y, r, p, q, s)
            tol = _TOL * scale * scale * (np.abs(o_tri[t]) + 16.0 * d2)
            if np.any(rr & (np.abs(det) <= tol)):
                return self._fail("near-cocircular")
            cand = rr & (det > 0.0)
            # (2) an edge through the vertex at infinity (two ghosts): flip when the hull
            # is reflex at its real end (q = N: hull r -> p -> s; p = N: s -> q -> r)
            gg = np.flatnonzero((p == n) | (q == n))
            if len(gg):
                qn = q[gg] == n
                a = np.where(qn, r[gg], s[gg])
                b = np.where(qn, p[gg], q[gg])
                c = np.where(qn, s[gg], r[gg])
                o = _orient_at(x, y, a, b, c)
                if np.any(np.abs(o) <= tol_o):
                    return self._fail("near-collinear hull")
                cand[gg] = o > 0.0
            # (3) a real triangle turned over (a robot crossed one of its edges): flip an
            # edge of it with the neighbour across when that makes two positive triangles
            # (with a ghost: the robot left the hull across that edge); one that no flip
            # mends is left to Qhull
            bad_t, bad_u = inv[t], inv[u]
            if bad_t.any() or bad_u.any():
                ghost = (bad_t & ~real[u]) | (bad_u & ~real[t])
                cand |= ghost
                inner = np.flatnonzero((bad_t | bad_u) & real[t] & real[u])
                if len(inner):
                    ri, pi, qi, si = r[inner], p[inner], q[inner], s[inner]
                    cand[inner] = ((_orient_at(x, y, ri, pi, si) > tol_o)
                                   & (_orient_at(x, y, si, qi, ri) > tol_o))
                mended = np.zeros(nt, dtype=bool)
                mended[t[cand]] = True
                mended[u[cand]] = True
                if np.any(inv & ~mended):
                    return self._fail("turned over inside")
            if not cand.any():
                if not self._hull_turns_once(ext, tri, nbr, n, real):
                    return self._fail("hull")
                return self._covers_hull(ext, tri, real, o_tri) or self._fail("area")
            sl, su, t, u = sl[cand], su[cand], t[cand], u[cand]
            # independent flips: each claims its two triangles and their four outer
            # neighbours; the lowest claim on all six goes ahead this round
            ia, ib, ic, id_ = NXT[sl], PRV[sl], NXT[su], PRV[su]
            group = np.empty((len(sl), 6), dtype=np.int64)
            group[:, 0], group[:, 1], group[:, 2] = t, u, nf[ia]
            group[:, 3], group[:, 4], group[:, 5] = nf[ib], nf[ic], nf[id_]
            wait = t[:0]
            if len(sl) > 1:
                ids = np.arange(len(sl))
                claim = np.full(nt, len(sl), dtype=np.int64)
                np.minimum.at(claim, group.reshape(-1), np.repeat(ids, 6))
                go = np.all(claim[group] == ids[:, None], axis=1)
                wait = np.concatenate([t[~go], u[~go]])  # left for a later round
                sl, su, t, u, group = sl[go], su[go], t[go], u[go], group[go]
                ia, ib, ic, id_ = ia[go], ib[go], ic[go], id_[go]
            a_, b_, c_, d_ = group[:, 2], group[:, 3], group[:, 4], group[:, 5]
            r, p, q, s = tf[sl], tf[ia], tf[ib], tf[su]
            # outer neighbours' slots facing the quad: a (across q-r), b (r-p), c (p-s),
            # d (s-q); afterwards t = (r, p, s) borders c, u, b and u = (s, q, r) a, t, d
            sa, sb, sc, sd = 3 * a_ + of[ia], 3 * b_ + of[ib], 3 * c_ + of[ic], 3 * d_ + of[id_]
            oic, oib, oia, oid = of[ic], of[ib], of[ia], of[id_]
            nf[sa], of[sa] = u, 0
            nf[sc], of[sc] = t, 0
            of[sb] = 2
            of[sd] = 2
            t3, u3 = 3 * t, 3 * u
            tf[t3], tf[t3 + 1], tf[t3 + 2] = r, p, s
            nf[t3], nf[t3 + 1], nf[t3 + 2] = c_, u, b_
            of[t3], of[t3 + 1], of[t3 + 2] = oic, 1, oib
            tf[u3], tf[u3 + 1], tf[u3 + 2] = s, q, r
            nf[u3], nf[u3 + 1], nf[u3 + 2] = a_, t, d_
            of[u3], of[u3 + 1], of[u3 + 2] = oia, 1, oid
            self.flips += len(sl)
            new = np.concatenate([t, u])
            tn = tri[new]
            real[new] = ~np.any(tn == n, axis=1)
            o_tri[new] = _orient_at(x, y, tn[:, 0], tn[:, 1], tn[:, 2])
            if np.any(real[new] & (np.abs(o_tri[new]) <= tol_o)):
                return self._fail("flat triangle")
            inv[new] = real[new] & (o_tri[new] < 0.0)
            # next round: every edge of the triangles touched, and the waiting ones
            dirty = np.unique(np.concatenate([group.reshape(-1), wait]))
            sl = (3 * dirty[:, None] + np.arange(3)).reshape(-1)
        return self._fail("rounds")

    @staticmethod
    def _covers_hull(ext, tri, real, o_tri) -> bool:
        """A last check: the real triangles' areas add up to the hull's (shoelace over the
        ghosts' edges), to 1e-9 relative."""
        g = np.flatnonzero(~real)
        m = np.argmax(tri[g] == len(ext) - 1, axis=1)
        a, b = ext[tri[g, _NEXT[m]]] - ext[0], ext[tri[g, _PREV[m]]] - ext[0]  # no cancelling
        hull = -np.sum(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])  # clockwise: negative
        inside = np.sum(o_tri[real])
        return bool(abs(inside - hull) <= 1e-9 * abs(hull))

    def _fail(self, why: str) -> bool:
        self.why = why
        return False

    @staticmethod
    def _hull_turns_once(ext, tri, nbr, n, real) -> bool:
        """The ghost triangles' edges form one closed polygon turning 2 pi in all (its
        turns were each checked convex: so it is one convex polygon, gone round once)."""
        g = np.flatnonzero(~real)
        if len(g) < 3:
            return False
        m = np.argmax(tri[g] == n, axis=1)  # the slot of N; the ghost is (a, b, N) rotated
        a, b = tri[g, _NEXT[m]], tri[g, _PREV[m]]
        nxt = nbr[g, _NEXT[m]]  # the ghost across (b, N): the next hull edge, from b
        pos = np.full(len(tri), -1, dtype=np.int64)
        pos[g] = np.arange(len(g))
        k = pos[nxt]
        if np.any(k < 0) or np.any(a[k] != b) or np.bincount(k, minlength=len(g)).max() != 1:
            return False
        # a permutation of closed, everywhere convex polygons: each turns -2 pi x its
        # winding number (>= 1), so a total of -2 pi is one polygon, once round
        e = ext[b] - ext[a]
        e2 = e[k]
        turn = fpmath.arctan2(e[:, 0] * e2[:, 1] - e[:, 1] * e2[:, 0],
                          e[:, 0] * e2[:, 0] + e[:, 1] * e2[:, 1])
        return bool(abs(turn.sum() + 2.0 * np.pi) < 1e-6)

    def edge_keys(self) -> np.ndarray:
        """(E,) int64 sorted keys ``i * N + j``, i < j, of the real triangles' edges."""
        n, tf = self.n, self.tri.reshape(-1)
        a, b = tf[self._nxt], tf[self._prv]
        once = (self._owner < self.nbr.reshape(-1)) & (a != n) & (b != n)
        a, b = a[once], b[once]
        return np.sort(np.minimum(a, b) * n + np.maximum(a, b))
