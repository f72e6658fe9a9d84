"""Compiled kernels (numba) of the flip-repaired Delaunay triangulation and of its graph.

:func:`repair` runs Lawson's flips of :class:`~swarm_mj.growth.retriangulate.DelaunayCache`
in rounds: every edge tested in the first round, then the edges of the triangles touched;
independent flips chosen by the lowest claim on their six triangles; failures in a fixed
order of precedence (:data:`WHY`). No fused multiply-add (numba without ``fastmath``),
so every orientation and in-circle sign is the same on every CPU. The two sums of the
last checks (the hull's turns, the triangles' areas) are running sums, tested with wide
tolerances (1e-6 rad for a multiple of 2 pi that is exact to ~1e-13; 1e-9 relative for
the areas); ``atan2`` of each hull turn is the C library's. The tests check the result
against Qhull.

:func:`pruned_graph` builds the pruned graph's arrays from the repaired triangulation in
O(E) (per-vertex buckets, each sorted by insertion; degrees are ~6): the arrays that
``Graph._of_sorted_pairs`` gives for the same edges, the lengths computed as
:func:`swarm_mj.growth.neighbourhood.pruned_delaunay` computes them on Qhull's edges.

The arrays are the cache's: ``tri``, ``nbr``, ``opp`` (T, 3) int64, read flat (slot
``3 t + k``: the edge of triangle ``t`` opposite its vertex ``k``), vertex ``n`` the vertex
at infinity.
"""

from __future__ import annotations

import math

import numba
import numpy as np

#: :func:`repair`'s return codes, and what :class:`DelaunayCache` calls them.
OK = 0
WHY = ("", "flat triangle", "near-cocircular", "near-collinear hull", "turned over inside",
       "hull", "area", "rounds")


@numba.njit(cache=True)
def _nxt(s):
    return s + 1 if s % 3 != 2 else s - 2


@numba.njit(cache=True)
def _prv(s):
    return s - 1 if s % 3 != 0 else s + 2


@numba.njit(cache=True)
def _orient(x, y, a, b, c):
    xa, ya = x[a], y[a]
    return (x[b] - xa) * (y[c] - ya) - (y[b] - ya) * (x[c] - xa)


@numba.njit(cache=True)
def _classify(t, x, y, tf, n, tol_o, real, o_tri, inv) -> bool:
    """Triangle ``t``: whether it is real (no vertex at infinity, ``n``), its orientation
    and whether it is turned over, into ``real``, ``o_tri``, ``inv``; True if it is real
    and flat (``|orientation| <= tol_o``)."""
    a, b, c = tf[3 * t], tf[3 * t + 1], tf[3 * t + 2]
    real[t] = a != n and b != n and c != n
    o_tri[t] = _orient(x, y, a, b, c)
    inv[t] = real[t] and o_tri[t] < 0.0
    return real[t] and abs(o_tri[t]) <= tol_o


@numba.njit(cache=True)
def _hull_ok(x, y, tf, nf, n, real, o_tri) -> int:
    """The last two checks of a repair: the ghost triangles' edges form one closed polygon
    turning 2 pi in all (its turns were each checked convex: one convex polygon, gone round
    once; else 5, "hull"), and the real triangles' areas add up to the hull's (else 6,
    "area"); 0 when both hold."""
    nt = len(real)
    g = np.empty(nt, dtype=np.int64)
    h = 0
    for t in range(nt):
        if not real[t]:
            g[h] = t
            h += 1
    if h < 3:
        return 5
    a = np.empty(h, dtype=np.int64)
    b = np.empty(h, dtype=np.int64)
    nxt = np.empty(h, dtype=np.int64)
    pos = np.full(nt, -1, dtype=np.int64)
    for i in range(h):
        t3 = 3 * g[i]
        m = 0
        while tf[t3 + m] != n:
            m += 1
        a[i] = tf[t3 + (m + 1) % 3]
        b[i] = tf[t3 + (m + 2) % 3]
        nxt[i] = nf[t3 + (m + 1) % 3]
        pos[g[i]] = i
    seen = np.zeros(h, dtype=np.int64)
    for i in range(h):
        k = pos[nxt[i]]
        if k < 0 or a[k] != b[i]:
            return 5
        seen[k] += 1
        if seen[k] > 1:
            return 5
    # the turns of the closed hull polygon add up to -2 pi (once round)
    total = 0.0
    for i in range(h):
        k = pos[nxt[i]]
        e0, e1 = x[b[i]] - x[a[i]], y[b[i]] - y[a[i]]
        f0, f1 = x[b[k]] - x[a[k]], y[b[k]] - y[a[k]]
        total += math.atan2(e0 * f1 - e1 * f0, e0 * f0 + e1 * f1)
    if not abs(total + 2.0 * np.pi) < 1e-6:
        return 5
    # the real triangles' areas add up to the hull's (shoelace over the ghosts' edges), to
    # 1e-9 relative
    hull = 0.0
    x0, y0 = x[0], y[0]
    for i in range(h):
        a0, a1 = x[a[i]] - x0, y[a[i]] - y0
        b0, b1 = x[b[i]] - x0, y[b[i]] - y0
        hull -= a0 * b1 - a1 * b0
    inside = 0.0
    for t in range(nt):
        if real[t]:
            inside += o_tri[t]
    return 0 if abs(inside - hull) <= 1e-9 * abs(hull) else 6


@numba.njit(cache=True)
def repair(pts, tri, nbr, opp, n, tol, max_rounds):
    """Flip ``tri``/``nbr``/``opp`` (T, 3) int64, in place, towards the Delaunay
    triangulation of ``pts`` (n, 2) float64 and prove it: ``(code, rounds, flips)``, code
    0 when proved, else the index of the reason in :data:`WHY` (the arrays are then
    half-flipped and must be dropped). ``tol`` is the relative margin (``_TOL``)."""
    tf, nf, of = tri.reshape(-1), nbr.reshape(-1), opp.reshape(-1)
    nt = tri.shape[0]
    ns = 3 * nt
    # scale = max(1, largest |coordinate|), as max(1.0, pts.max(), -pts.min())
    mx, mn, nan = -np.inf, np.inf, False
    x = np.zeros(n + 1)
    y = np.zeros(n + 1)  # row n: the vertex at infinity
    for i in range(n):
        x[i], y[i] = pts[i, 0], pts[i, 1]
        for v in (pts[i, 0], pts[i, 1]):
            if v != v:
                nan = True
            mx = max(mx, v)
            mn = min(mn, v)
    scale = 1.0
    if not nan:
        if mx > scale:
            scale = mx
        if -mn > scale:
            scale = -mn
    tol_o = tol * scale * scale
    real = np.empty(nt, dtype=np.bool_)
    o_tri = np.empty(nt)
    inv = np.empty(nt, dtype=np.bool_)
    flat = False
    for t in range(nt):
        if _classify(t, x, y, tf, n, tol_o, real, o_tri, inv):
            flat = True
    if flat:
        return 1, 0, 0
    sl = np.empty(ns, dtype=np.int64)
    m = 0
    for s in range(ns):
        if s // 3 < nf[s]:  # every edge once
            sl[m] = s
            m += 1
    cand = np.empty(ns, dtype=np.bool_)  # later rounds may test an edge from both sides
    csl = np.empty(ns, dtype=np.int64)
    csu = np.empty(ns, dtype=np.int64)
    claim = np.empty(nt, dtype=np.int64)
    mended = np.empty(nt, dtype=np.bool_)
    rounds, flips = 0, 0
    for _ in range(max_rounds):
        rounds += 1
        cocircular, collinear, bad = False, False, False
        for k in range(m):
            s_ = sl[k]
            t = s_ // 3
            u = nf[s_]
            su = 3 * u + of[s_]
            r, p, q, s = tf[s_], tf[_nxt(s_)], tf[_prv(s_)], tf[su]
            c = False
            # (1) two real, positive triangles: the in-circle test of s against t
            if real[t] and real[u] and not inv[t] and not inv[u]:
                xd, yd = x[s], y[s]
                adx, ady = x[r] - xd, y[r] - yd
                bdx, bdy = x[p] - xd, y[p] - yd
                cdx, cdy = x[q] - xd, y[q] - yd
                ad = adx * adx + ady * ady
                bd = bdx * bdx + bdy * bdy
                cd = cdx * cdx + cdy * cdy
                det = (ad * (bdx * cdy - cdx * bdy) + bd * (cdx * ady - adx * cdy)
                       + cd * (adx * bdy - bdx * ady))
                d2 = max(max(ad, bd), cd)
                if abs(det) <= tol_o * (abs(o_tri[t]) + 16.0 * d2):
                    cocircular = True
                c = det > 0.0
            # (2) an edge through the vertex at infinity: flip when the hull is reflex
            if p == n or q == n:
                if q == n:
                    o = _orient(x, y, r, p, s)
                else:
                    o = _orient(x, y, s, q, r)
                if abs(o) <= tol_o:
                    collinear = True
                c = o > 0.0
            # (3) a real triangle turned over
            bt, bu = inv[t], inv[u]
            if bt or bu:
                bad = True
                if (bt and not real[u]) or (bu and not real[t]):
                    c = True
                if real[t] and real[u]:
                    c = (_orient(x, y, r, p, s) > tol_o) and (_orient(x, y, s, q, r) > tol_o)
            cand[k] = c
            csu[k] = su
        if cocircular:
            return 2, rounds, flips
        if collinear:
            return 3, rounds, flips
        if bad:
            mended[:] = False
            for k in range(m):
                if cand[k]:
                    mended[sl[k] // 3] = True
                    mended[csu[k] // 3] = True
            for t in range(nt):
                if inv[t] and not mended[t]:
                    return 4, rounds, flips
        kc = 0
        for k in range(m):
            if cand[k]:
                csl[kc] = sl[k]
                csu[kc] = csu[k]
                kc += 1
        if kc == 0:
            return _hull_ok(x, y, tf, nf, n, real, o_tri), rounds, flips
        group = np.empty((kc, 6), dtype=np.int64)
        go = np.empty(kc, dtype=np.bool_)
        dirty = np.empty(6 * kc, dtype=np.int64)
        # independent flips: each claims its two triangles and their four outer
        # neighbours; the lowest claim on all six goes ahead this round
        for k in range(kc):
            s_, su = csl[k], csu[k]
            group[k, 0] = s_ // 3
            group[k, 1] = su // 3
            group[k, 2] = nf[_nxt(s_)]
            group[k, 3] = nf[_prv(s_)]
            group[k, 4] = nf[_nxt(su)]
            group[k, 5] = nf[_prv(su)]
            go[k] = True
        nd = 0
        if kc > 1:
            for k in range(kc):
                for j in range(6):
                    claim[group[k, j]] = kc
            for k in range(kc):
                for j in range(6):
                    if k < claim[group[k, j]]:
                        claim[group[k, j]] = k
            for k in range(kc):
                for j in range(6):
                    if claim[group[k, j]] != k:
                        go[k] = False
                if not go[k]:  # left for a later round
                    dirty[nd] = group[k, 0]
                    dirty[nd + 1] = group[k, 1]
                    nd += 2
        nflip = 0
        for k in range(kc):
            if not go[k]:
                continue
            nflip += 1
            s_, su = csl[k], csu[k]
            t, u = s_ // 3, su // 3
            ia, ib, ic, id_ = _nxt(s_), _prv(s_), _nxt(su), _prv(su)
            a_, b_, c_, d_ = nf[ia], nf[ib], nf[ic], nf[id_]
            r, p, q, s = tf[s_], tf[ia], tf[ib], tf[su]
            oia, oib, oic, oid = of[ia], of[ib], of[ic], of[id_]
            # outer neighbours' slots facing the quad: a (across q-r), b (r-p), c (p-s),
            # d (s-q); afterwards t = (r, p, s) borders c, u, b and u = (s, q, r) a, t, d
            sa, sb, sc, sd = 3 * a_ + oia, 3 * b_ + oib, 3 * c_ + oic, 3 * d_ + oid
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
            for j in range(6):
                dirty[nd + j] = group[k, j]
            nd += 6
        flips += nflip
        for k in range(kc):
            if go[k]:
                for t in (group[k, 0], group[k, 1]):
                    if _classify(t, x, y, tf, n, tol_o, real, o_tri, inv):
                        flat = True
        if flat:
            return 1, rounds, flips
        # next round: every edge of the triangles touched, and the waiting ones, in order
        d = np.sort(dirty[:nd])
        m = 0
        for k in range(nd):
            if k == 0 or d[k] != d[k - 1]:
                for j in range(3):
                    sl[m] = 3 * d[k] + j
                    m += 1
    return 7, rounds, flips


@numba.njit(cache=True)
def pruned_graph(pts, tri, nbr, n, cutoff):
    """The graph of the real edges of the triangulation ``tri``/``nbr`` (T, 3) int64 of
    ``pts`` (n, 2) float64, without those longer than ``cutoff``: ``(edges (E, 2) int32,
    indptr (n + 1,) int64, indices (2 E,) int32, keys (E,) int64)`` as ``Graph`` holds
    them (rows i < j sorted; each agent's neighbours ascending; keys ``i * n + j``).

    O(E), no sort: the kept edges are bucketed by one end (the other end's bucket, in
    slot order), then, reading those buckets in ascending order, by the other: every
    agent's neighbours arrive in ascending order."""
    tf, nf = tri.reshape(-1), nbr.reshape(-1)
    ns = tf.shape[0]
    deg = np.zeros(n, dtype=np.int64)
    ea = np.empty(ns // 2, dtype=np.int64)
    eb = np.empty(ns // 2, dtype=np.int64)
    e = 0
    for s in range(ns):
        if s // 3 < nf[s]:  # every edge once
            a, b = tf[_nxt(s)], tf[_prv(s)]
            if a != n and b != n:
                i, j = min(a, b), max(a, b)
                dx, dy = pts[i, 0] - pts[j, 0], pts[i, 1] - pts[j, 1]
                if math.sqrt(dx * dx + dy * dy) <= cutoff:
                    deg[a] += 1
                    deg[b] += 1
                    ea[e], eb[e] = a, b
                    e += 1
    indptr = np.zeros(n + 1, dtype=np.int64)
    for i in range(n):
        indptr[i + 1] = indptr[i] + deg[i]
    fill = indptr[:n].copy()
    by_other = np.empty(2 * e, dtype=np.int64)  # bucket v: the agents linked to v
    for k in range(e):
        a, b = ea[k], eb[k]
        by_other[fill[b]] = a
        fill[b] += 1
        by_other[fill[a]] = b
        fill[a] += 1
    fill[:] = indptr[:n]
    indices = np.empty(2 * e, dtype=np.int32)
    for v in range(n):  # v ascending: each agent's neighbours come in ascending order
        for k in range(indptr[v], indptr[v + 1]):
            u = by_other[k]
            indices[fill[u]] = v
            fill[u] += 1
    edges = np.empty((e, 2), dtype=np.int32)
    keys = np.empty(e, dtype=np.int64)
    k = 0
    for i in range(n):
        for p in range(indptr[i], indptr[i + 1]):
            j = np.int64(indices[p])
            if j > i:
                edges[k, 0] = i
                edges[k, 1] = j
                keys[k] = i * n + j
                k += 1
    return edges, indptr, indices, keys
