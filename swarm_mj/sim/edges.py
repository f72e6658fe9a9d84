"""What each tick derives from the connections (the pruned Delaunay graph's edges) and the
links, between the growth and the motion controller: the pairs that carry springs, the
connections between linked robots, the closing links' pulls, and the one-hop floods of the
structure flag and the recruiters' call, and whether a port type can still make a link.
No MuJoCo. :func:`spring_edges`, :func:`floods` and :func:`open_pairs_left` run the
compiled kernels of :mod:`swarm_mj.sim.kernels`; the numpy functions they stand for
(:func:`motion_edges` with :func:`linked_edges`; :func:`flood_flags`, :func:`callers_of`
and :func:`flood_calls`; :func:`open_pairs_left_numpy`) stay beside them as references.

Conventions: ``edges`` (E, 2) int rows i < j, sorted (``Graph.edges``); ``links`` (L, 3)
int rows ``(parent, child, port)`` (``Growth.links``); N robots.
"""

from __future__ import annotations

import numpy as np

import swarm_mj.sim.kernels as kernels
from swarm_mj.growth import OPEN
from swarm_mj.growth.neighbourhood import unique_pairs


def linked_edges(edges: np.ndarray, links: np.ndarray, n: int) -> np.ndarray:
    """(E,) bool: which connections (E, 2) join two linked robots (links (L, 3))."""
    if len(edges) == 0 or len(links) == 0:
        return np.zeros(len(edges), dtype=bool)
    a, b = links[:, 0].astype(np.int64), links[:, 1].astype(np.int64)
    link_keys = np.sort(np.minimum(a, b) * n + np.maximum(a, b))
    edge_keys = edges[:, 0].astype(np.int64) * n + edges[:, 1]
    # = np.isin(edge_keys, link_keys), by binary search in the (few) sorted link keys
    k = np.minimum(np.searchsorted(link_keys, edge_keys), len(link_keys) - 1)
    return link_keys[k] == edge_keys


def closing_pull_pairs(edges: np.ndarray, inside: np.ndarray, in_state: np.ndarray,
                       out_state: np.ndarray, genome, mode: str) -> np.ndarray:
    """``(K, 3)`` rows ``(i, j, -1)``: connections (E, 2) between two robots of the structure
    (``inside`` (N,) bool) that ``motion.closing_pull`` makes the springs treat like links,
    so that the structure folds until the two ends of a closing link meet. ``mode``
    ``structure``: one of the two has an open closing port (``in_state``, ``out_state``
    (N, P)); ``partners``: one has an open closing ``C_out`` and the other an open ``C_in``."""
    e = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    if not len(e):
        return np.zeros((0, 3), dtype=np.int64)
    mask = np.zeros(in_state.shape[1], dtype=bool)
    mask[list(genome.closing)] = True
    a, b = e[:, 0], e[:, 1]
    asks = inside[:, None] & (out_state == OPEN) & mask
    takes = inside[:, None] & (in_state == OPEN) & mask
    if mode == "partners":
        keep = np.any((asks[a] & takes[b]) | (asks[b] & takes[a]), axis=1)
    else:
        calling = np.any(asks | takes, axis=1)
        keep = inside[a] & inside[b] & (calling[a] | calling[b])
    rows = np.stack([a[keep], b[keep], np.full(int(keep.sum()), -1)], axis=1)
    return rows.astype(np.int64).reshape(-1, 3)


def motion_edges(edges: np.ndarray, links: np.ndarray) -> np.ndarray:
    """The pairs (M, 2), i < j, sorted, that carry springs: every connection, and every
    link even when its connection is lost (linked robots keep tabs on each other)."""
    if len(links) == 0:
        return edges
    both = np.concatenate([edges, links[:, :2].astype(np.int64)])
    m = int(both.max()) + 1
    e = np.asarray(edges)
    if len(e) > 1 and e.dtype == np.int64 and e.ndim == 2:
        key = e[:, 0] * m + e[:, 1]
        if bool(np.all(e[:, 0] < e[:, 1])) and bool(np.all(key[1:] > key[:-1])):
            # sorted distinct rows i < j (the graph's connections): insert the links that
            # are not among them; the same rows as unique_pairs(both, m)
            a, b = both[len(e):, 0], both[len(e):, 1]
            extra = np.unique(np.minimum(a, b) * m + np.maximum(a, b))
            pos = np.searchsorted(key, extra)
            hit = key[np.minimum(pos, len(key) - 1)] == extra
            key = np.insert(key, pos[~hit], extra[~hit])
            return np.stack([key // m, key % m], axis=1)
    return unique_pairs(both, m)


def flood_flags(flags: np.ndarray, edges: np.ndarray, seed: int) -> np.ndarray:
    """One hop of the connected-component flag: a robot holds it this tick if it is the
    seed or a connection held it last tick. ``flags`` (N,) bool, ``edges`` (E, 2)."""
    new = np.zeros_like(flags)
    new[seed] = True
    if len(edges):
        new[edges[:, 0]] |= flags[edges[:, 1]]
        new[edges[:, 1]] |= flags[edges[:, 0]]
    return new


#: Call hop count of a robot that no call reached.
NO_CALL = 1 << 20


def flood_calls(calls: np.ndarray, edges: np.ndarray, callers: np.ndarray) -> np.ndarray:
    """One hop of the recruiters' call: 0 on a robot with an open output port in the
    structure, else 1 + the lowest count among its connections last tick (capped at
    :data:`NO_CALL`). ``calls`` (N,) int, ``edges`` (E, 2), ``callers`` (N,) bool."""
    new = np.full_like(calls, NO_CALL)
    if len(edges):
        np.minimum.at(new, edges[:, 0], calls[edges[:, 1]] + 1)
        np.minimum.at(new, edges[:, 1], calls[edges[:, 0]] + 1)
    new = np.minimum(new, NO_CALL)
    new[callers] = 0
    return new


def callers_of(inside: np.ndarray, silent: np.ndarray, out_state: np.ndarray) -> np.ndarray:
    """(N,) bool: the robots that call: in the structure (``inside`` (N,) bool), not
    ``silent`` (N,) bool, with an open output port (``out_state`` (N, P))."""
    callers = np.zeros(len(inside), dtype=bool)
    members = np.flatnonzero(inside & ~silent)
    callers[members[np.any(out_state[members] == OPEN, axis=1)]] = True
    return callers


def floods(flags: np.ndarray, calls: np.ndarray, radio: np.ndarray, seed: int,
           inside: np.ndarray, silent: np.ndarray,
           out_state: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(flood_flags(flags, radio, seed), flood_calls(calls, radio, callers), callers)``
    with ``callers = callers_of(inside, silent, out_state)``, by one kernel. ``flags``,
    ``inside``, ``silent`` (N,) bool, ``calls`` (N,) int, ``radio`` (E, 2) int."""
    return kernels.floods(
        np.ascontiguousarray(flags, dtype=bool), np.ascontiguousarray(calls, dtype=np.int64),
        np.ascontiguousarray(radio, dtype=np.int64).reshape(-1, 2), int(seed),
        np.ascontiguousarray(inside, dtype=bool), np.ascontiguousarray(silent, dtype=bool),
        np.ascontiguousarray(out_state, dtype=np.int8), OPEN, NO_CALL)


def spring_edges(near: np.ndarray, tied: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """``(pairs, linked)``: ``pairs = motion_edges(near, tied)`` and
    ``linked_edges(pairs, tied, n)``, by one merge in a kernel when ``near`` (E, 2) are
    sorted distinct int64 rows i < j (the graph's connections) and ``tied`` (K, 3) is not
    empty, else by those two functions."""
    if len(tied) and isinstance(near, np.ndarray) and near.dtype == np.int64 \
            and near.ndim == 2 and near.shape[1] == 2:
        ok, pairs, linked = kernels.spring_pairs(
            np.ascontiguousarray(near), np.ascontiguousarray(tied, dtype=np.int64))
        if ok:
            return pairs, linked
    pairs = motion_edges(near, tied)
    return pairs, linked_edges(pairs, tied, n)


def open_pairs_left_numpy(inside: np.ndarray, silent: np.ndarray, in_state: np.ndarray,
                          out_state: np.ndarray, closing: np.ndarray) -> bool:
    """Whether some port type has an open output port on a live robot in the structure
    (``inside``, ``silent`` (N,) bool; ``in_state``, ``out_state`` (N, P)) and an open
    input port on a live robot outside it -- inside it, for a closing port type
    (``closing`` (P,) bool): a link can still be made."""
    live = ~silent[:, None]
    # = np.any((out_state == OPEN) & inside[:, None] & live, axis=0), on the few rows
    recruiters = np.any(out_state[inside & ~silent] == OPEN, axis=0)
    acceptors = np.any((in_state == OPEN) & ~inside[:, None] & live, axis=0)
    # a closing port type links two robots of the structure (swarm_mj.growth.closing)
    acceptors = np.where(
        closing, np.any(in_state[inside & ~silent] == OPEN, axis=0), acceptors & ~closing)
    return bool(np.any(recruiters & acceptors))


def open_pairs_left(inside: np.ndarray, silent: np.ndarray, in_state: np.ndarray,
                    out_state: np.ndarray, closing: np.ndarray) -> bool:
    """:func:`open_pairs_left_numpy` by a kernel (the same answer)."""
    return bool(kernels.open_pairs_left(
        np.ascontiguousarray(inside, dtype=bool), np.ascontiguousarray(silent, dtype=bool),
        np.ascontiguousarray(in_state, dtype=np.int8),
        np.ascontiguousarray(out_state, dtype=np.int8),
        np.ascontiguousarray(closing, dtype=bool), OPEN))
