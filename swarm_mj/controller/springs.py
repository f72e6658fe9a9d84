"""Connections as each robot sees them, for the motion controller
(:mod:`swarm_mj.controller.flock`): every connection seen from both ends
(:func:`directed_edges`) and world vectors in the robots' own frames
(:func:`to_robot_frame`). The spring terms themselves are
:func:`swarm_mj.controller.motion_kernels.spring_term`.
"""

from __future__ import annotations

import numpy as np

from swarm_mj import fpmath
from swarm_mj.growth.neighbourhood import directed_order


def directed_edges(edges: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Both directions of every edge, sorted by (owner, neighbour).

    Returns ``(owner, other, edge_index)``, each (2E,): row r says robot ``owner[r]``
    sees connection ``other[r]`` through undirected edge ``edge_index[r]``.
    """
    e = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    owner = np.concatenate([e[:, 0], e[:, 1]])
    other = np.concatenate([e[:, 1], e[:, 0]])
    index = np.concatenate([np.arange(len(e)), np.arange(len(e))])
    # = np.lexsort((other, owner)): a stable sort of one int64 key per row (in O(E) for
    # sorted distinct rows i < j, the usual case)
    order = directed_order(e, max(int(n), int(other.max()) + 1 if len(other) else 1))
    return owner[order], other[order], index[order]


def to_robot_frame(vec: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    """World-frame vectors (M, 2) into the frames of robots with headings ``yaw`` (M,)."""
    c, s = fpmath.cos(yaw), fpmath.sin(yaw)
    return np.stack([c * vec[:, 0] + s * vec[:, 1], -s * vec[:, 0] + c * vec[:, 1]], axis=-1)
