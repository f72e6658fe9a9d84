"""Whom a recruiter asks first, by position (``[motion] recruit_order``, docs/settling.md).

Each function reads only what the recruiter itself perceives: its connections' positions
relative to it (range and bearing) and which of them announce that they are in the
structure. :class:`~swarm_mj.growth.engine.Growth` calls them.
"""

from __future__ import annotations

import numpy as np

from swarm_mj import fpmath
from swarm_mj.growth.geometry import segments_cross

#: ``id``: round-robin in id order (the paper's); ``clearance`` and ``outward``: by position.
RECRUIT_ORDERS = ("id", "clearance", "outward")


def clearance_order(rel: np.ndarray, in_structure: np.ndarray, ids: np.ndarray) -> np.ndarray:
    """A recruiter's neighbours, the one with the most room around it first.

    Args:
        rel: (K, 2) m, the neighbours' positions relative to the recruiter (its own view).
        in_structure: (K,) bool, which of them are in the structure (each announces it).
        ids: (K,) their ids, ascending (ties keep this order).

    Returns:
        (K,) the ids: first the free neighbours by decreasing clearance (a neighbour's
        distance to the nearest of the recruiter itself and the other robots of the
        structure among the recruiter's neighbours), then those in the structure (which
        seldom can accept), by decreasing clearance too. A growing tip thus asks first the
        free robot beyond it, not one beside its parent; a leg's root, one away from the
        body and the other legs.
    """
    rel = np.asarray(rel, dtype=float).reshape(-1, 2)
    members = np.flatnonzero(np.asarray(in_structure, dtype=bool))  # (S,)
    anchors = np.concatenate([np.zeros((1, 2)), rel[members]])  # (1 + S, 2)
    d = np.hypot(rel[:, None, 0] - anchors[None, :, 0], rel[:, None, 1] - anchors[None, :, 1])
    d[members, 1 + np.arange(len(members))] = np.inf  # no anchor for itself
    inside = np.asarray(in_structure, dtype=bool)
    return np.asarray(ids)[np.lexsort((-d.min(axis=1), inside))]


def growth_direction(rel: np.ndarray, in_structure: np.ndarray,
                     parent: np.ndarray | None = None) -> np.ndarray | None:
    """(2,) unit growth direction of a recruiter (see :func:`outward_order`), or None."""
    rel = np.asarray(rel, dtype=float).reshape(-1, 2)
    inside = np.asarray(in_structure, dtype=bool)
    if parent is not None and np.hypot(*parent) > 0.0:
        u = -np.asarray(parent, dtype=float)
    else:
        dist = np.hypot(rel[inside, 0], rel[inside, 1])
        far = dist > 0.0
        u = -(rel[inside][far] / dist[far, None]).sum(axis=0) if far.any() else np.zeros(2)
    norm = np.hypot(*u)
    return None if norm < 1e-9 else u / norm


def outward_order(rel: np.ndarray, in_structure: np.ndarray, ids: np.ndarray,
                  parent: np.ndarray | None = None) -> np.ndarray:
    """A recruiter's neighbours, the one furthest out along its growth direction first.

    Args:
        rel: (K, 2) m, the neighbours' positions relative to the recruiter (its own view).
        in_structure: (K,) bool, which of them are in the structure (each announces it).
        ids: (K,) their ids, ascending (ties keep this order).
        parent: (2,) m, where the recruiter's parent on the recruiting port is, relative
            to it, or None (no parent on that port, or out of view).

    Returns:
        (K,) the ids: first the free neighbours by decreasing ``a - |b|``, where ``a`` and
        ``b`` are a neighbour's offsets along and across the growth direction ``u``, then
        those in the structure the same way. ``u`` points from the parent to the
        recruiter (a chain tip grows straight on); without a parent, away from the robots
        of the structure it sees (the sum of their unit directions: a leg's root grows
        away from the body and its neighbours' legs). With neither, id order.
    """
    rel = np.asarray(rel, dtype=float).reshape(-1, 2)
    inside = np.asarray(in_structure, dtype=bool)
    ids = np.asarray(ids)
    u = growth_direction(rel, inside, parent)
    if u is None:
        return ids[np.argsort(inside, kind="stable")]
    along = fpmath.matvec(rel, u)
    across = np.abs(rel[:, 0] * u[1] - rel[:, 1] * u[0])
    return ids[np.lexsort((-(along - across), inside))]


def without_crossings(i: int, nbrs: np.ndarray, order: np.ndarray, links: np.ndarray,
                      positions: np.ndarray) -> np.ndarray:
    """``order`` (K,) of recruiter ``i``'s candidates without those whose link from ``i``
    would cross a link of one of its connections ``nbrs`` (sorted ids): each robot of the
    structure announces where its link partners are relative to it (``recruit_no_cross``).

    ``links`` (L, 3) the committed links (``Growth.links``), ``positions`` (N, 2) m.
    O(L + K M) for the M links seen."""
    if len(links) == 0:
        return order
    seen = np.isin(links[:, 0], nbrs) | np.isin(links[:, 1], nbrs)
    seen &= (links[:, 0] != i) & (links[:, 1] != i)
    if not seen.any():
        return order
    pos = positions
    lk = links[seen]
    rel = pos[np.asarray(order, dtype=np.int64)] - pos[i]
    # (a link that ends at the candidate only touches the new one: not a crossing)
    bad = crosses_links(rel, pos[lk[:, 0]] - pos[i], pos[lk[:, 1]] - pos[i])
    return order[~bad]


def crosses_links(rel: np.ndarray, seg_a: np.ndarray, seg_b: np.ndarray) -> np.ndarray:
    """Which would-be links from the recruiter cross a link it sees (``recruit_no_cross``).

    Args:
        rel: (K, 2) m, candidate positions relative to the recruiter (at the origin).
        seg_a, seg_b: (M, 2) m, the ends of the links among the recruiter's connections
            (neither end the recruiter nor a candidate), relative to the recruiter.

    Returns:
        (K,) bool: the segment from the origin to ``rel[k]`` properly crosses one of the
        M links (each one's ends strictly on opposite sides of the other's line, as
        :func:`swarm_mj.sim.shape.link_crossings` counts them). O(K M).
    """
    p = np.asarray(rel, dtype=float).reshape(-1, 2)
    a = np.asarray(seg_a, dtype=float).reshape(-1, 2)
    b = np.asarray(seg_b, dtype=float).reshape(-1, 2)
    if len(p) == 0 or len(a) == 0:
        return np.zeros(len(p), dtype=bool)
    # the candidate's segment O -> p against each link a -> b: (K, M)
    origin = np.zeros((1, 1, 2))
    return segments_cross(origin, p[:, None, :], a[None, :, :], b[None, :, :]).any(axis=1)
