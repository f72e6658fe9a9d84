"""Which pairs of robots carry springs besides the connections (``motion.spring_range``),
so that a Delaunay flip does not switch springs on and off.

Pairs in range: every pair closer than D, whether or not the Delaunay graph joins them.
"""

from __future__ import annotations

import numpy as np


def pairs_in_range(positions: np.ndarray, cutoff: float) -> np.ndarray:
    """(M, 2) int64 pairs i < j, sorted, of robots closer than ``cutoff`` (m) at ``positions``
    (N, 2): the robots each one can range, whether or not the Delaunay graph joins them."""
    from scipy.spatial import cKDTree

    pos = np.asarray(positions, dtype=float)
    if len(pos) < 2:
        return np.zeros((0, 2), dtype=np.int64)
    pairs = cKDTree(pos).query_pairs(cutoff, output_type="ndarray").astype(np.int64)
    pairs = np.sort(pairs.reshape(-1, 2), axis=1)
    d = np.hypot(*(pos[pairs[:, 0]] - pos[pairs[:, 1]]).T)
    pairs = pairs[d < cutoff]
    return pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))]
