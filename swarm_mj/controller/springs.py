"""The per-connection terms of the motion controller (:mod:`swarm_mj.controller.flock`),
shared by its two paths: every connection seen from both ends (:func:`directed_edges`),
in the robot's own frame (:func:`to_robot_frame`), the spring force on a robot from each
of its connections (:func:`spring_terms`; the springs are described in
:mod:`swarm_mj.controller.flock`), which robots move under their springs
(:func:`spring_driven`) and the call drift towards a chosen connection
(:func:`drift_towards`).
"""

from __future__ import annotations

import numpy as np

from swarm_mj import fpmath
from swarm_mj.controller.motion_records import MotionParams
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


def spring_terms(
    rel: np.ndarray,
    self_in: np.ndarray,
    nbr_in: np.ndarray,
    linked: np.ndarray,
    p: MotionParams,
) -> np.ndarray:
    """Spring force terms (M, 2) on robots from connections at ``rel`` (M, 2).

    ``self_in``, ``nbr_in``, ``linked``: (M,) bool for each (robot, connection) pair.
    With ``p.structure_ignores_free``, a robot in the structure feels no spring from a
    free robot (the free robot still feels its delta spring). With ``p.cutoff_band > 0``,
    a spring that is not a link is scaled by ``clip((D - d) / cutoff_band, 0, 1)``, so that
    its force goes to zero continuously at D instead of dropping when the connection is cut.
    With ``p.structure_repulsion_only``, two unlinked robots of the structure only push each
    other apart (no force beyond ``L_rep``, where the paper's spring would pull them together).
    """
    d = np.hypot(rel[:, 0], rel[:, 1])
    both = self_in & nbr_in
    att = both & linked
    free_spring = ~both & (p.springs == "delta")
    if p.structure_ignores_free:
        free_spring &= ~self_in
    rep = (both & ~linked) | free_spring
    if p.structure_repulsion_only:
        rep &= ~(both & ~linked & (d > p.L_rep))
    k = np.where(att, p.k_att, np.where(rep, p.k_rep, 0.0))
    length = np.where(att, p.L_att, p.L_rep)
    if p.cutoff_band > 0.0:
        k = np.where(att, k, k * np.clip((p.cutoff - d) / p.cutoff_band, 0.0, 1.0))
    safe = np.where(d > 0.0, d, 1.0)
    mag = np.where(d > 0.0, k * (d - length) / safe, 0.0)
    return rel * mag[:, None]


def spring_driven(in_structure: np.ndarray, flags: np.ndarray, p: MotionParams) -> np.ndarray:
    """(N,) bool: robots that move under their springs rather than search."""
    if p.search == "beta":
        return in_structure | flags
    return np.asarray(in_structure, dtype=bool)


def drift_towards(rel: np.ndarray, dist: np.ndarray, p: MotionParams) -> np.ndarray:
    """Call drift velocities (M, 2), ``p.call_drift`` m/s towards the chosen connections at
    ``rel`` (M, 2), robot frame, whose distances are ``dist`` (M,)."""
    safe = np.where(dist > 0.0, dist, 1.0)
    return np.where((dist > 0.0)[:, None], rel * (p.call_drift / safe)[:, None], 0.0)
