"""Plane geometry the growth core needs (no MuJoCo): turns, whether two segments cross.

Used by the Delaunay cache (:mod:`swarm_mj.growth.retriangulate`), the recruiters'
no-crossing rule (:mod:`swarm_mj.growth.recruit_order`) and the trial's shape figures
(:mod:`swarm_mj.sim.shape`). Points are (..., 2) arrays, m.
"""

from __future__ import annotations

import numpy as np


def turn(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Sign of the turn a -> b -> c for (..., 2) points (broadcast): +1 left, -1 right,
    0 collinear."""
    cross = ((b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1])
             - (b[..., 1] - a[..., 1]) * (c[..., 0] - a[..., 0]))
    return np.sign(cross)


def segments_cross(p1: np.ndarray, p2: np.ndarray, q1: np.ndarray,
                   q2: np.ndarray) -> np.ndarray:
    """Whether segment p1-p2 properly crosses segment q1-q2, for (..., 2) end points
    (broadcast): each one's ends strictly on opposite sides of the other's line (touching
    or collinear overlaps do not count). Bool array of the broadcast shape less its last
    axis."""
    return ((turn(p1, p2, q1) * turn(p1, p2, q2) < 0)
            & (turn(q1, q2, p1) * turn(q1, q2, p2) < 0))
