"""numpy's pairwise summation, replayed in a compiled kernel (numba), bit for bit.

``np.sum`` of a float64 array does not add left to right: it sums blocks of at most 128
values with 8 accumulators, and halves larger arrays (the half a multiple of 8) and adds
the halves' sums. :func:`pairwise_sum` makes the same additions in the same order, so that
a compiled kernel's sum is the numpy path's to the last bit (the Delaunay repair's last
checks, :mod:`swarm_mj.growth.delaunay_kernels`).
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True)
def _block_sum(a, lo, m):
    """numpy's pairwise sum of ``a[lo:lo + m]``, m <= 128: 8 accumulators, then the rest."""
    if m < 8:
        res = 0.0
        for i in range(lo, lo + m):
            res += a[i]
        return res
    r0, r1, r2, r3 = a[lo], a[lo + 1], a[lo + 2], a[lo + 3]
    r4, r5, r6, r7 = a[lo + 4], a[lo + 5], a[lo + 6], a[lo + 7]
    i = 8
    whole = m - m % 8
    while i < whole:
        k = lo + i
        r0 += a[k]
        r1 += a[k + 1]
        r2 += a[k + 2]
        r3 += a[k + 3]
        r4 += a[k + 4]
        r5 += a[k + 5]
        r6 += a[k + 6]
        r7 += a[k + 7]
        i += 8
    res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < m:
        res += a[lo + i]
        i += 1
    return res


@numba.njit(cache=True)
def pairwise_sum(a, lo, m):
    """``np.sum(a[lo:lo + m])`` of a contiguous float64 array, bit for bit: numpy's
    pairwise summation (blocks of at most 128 by :func:`_block_sum`, halves above, the
    half a multiple of 8), without recursion (a stack of tasks: cached kernels must not
    recurse)."""
    if m <= 128:
        return _block_sum(a, lo, m)
    task_lo = np.empty(256, dtype=np.int64)
    task_m = np.empty(256, dtype=np.int64)  # -1: add the last two values
    vals = np.empty(128)
    task_lo[0], task_m[0] = lo, m
    nt, nv = 1, 0
    while nt:
        nt -= 1
        lo_, m_ = task_lo[nt], task_m[nt]
        if m_ < 0:
            vals[nv - 2] = vals[nv - 2] + vals[nv - 1]
            nv -= 1
        elif m_ <= 128:
            vals[nv] = _block_sum(a, lo_, m_)
            nv += 1
        else:
            half = m_ // 2
            half -= half % 8
            task_lo[nt], task_m[nt] = 0, -1  # then add them
            task_lo[nt + 1], task_m[nt + 1] = lo_ + half, m_ - half  # then the right half
            task_lo[nt + 2], task_m[nt + 2] = lo_, half  # the left half first
            nt += 3
    return vals[0]
