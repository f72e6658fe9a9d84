"""What each tick derives from the connections (the pruned Delaunay graph's edges) and the
links, between the growth and the motion controller: the pairs that carry springs, the
connections between linked robots, the closing links' pulls, and the one-hop floods of the
structure flag and the recruiters' call, and whether a port type can still make a link.
No MuJoCo. :func:`spring_edges`, :func:`floods` and :func:`open_pairs_left` run the
compiled kernels of :mod:`swarm_mj.sim.kernels` (tests/controller/test_tick_kernels.py
checks them on cases worked by hand and against ``np.unique`` / ``np.isin``).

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


#: Call hop count of a robot that no call reached.
NO_CALL = 1 << 20


def floods(flags: np.ndarray, calls: np.ndarray, radio: np.ndarray, seed: int,
           inside: np.ndarray, silent: np.ndarray,
           out_state: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One hop of the connected-component flag and of the recruiters' call, and who calls:
    ``(flags (N,) bool, calls (N,) int64, callers (N,) bool)``, by one kernel
    (``kernels.floods``).

    A robot holds the flag this tick if it is the seed or a connection held it last tick
    (of a robot's rows in ``radio`` (E, 2) as first end, then as second end, the last one
    decides, as numpy's buffered ``new[radio[:, 0]] |= flags[radio[:, 1]]`` did). The
    callers are the robots in the structure (``inside`` (N,) bool), not ``silent`` (N,)
    bool, with an open output port (``out_state`` (N, P)); a caller's call count is 0,
    any other robot's 1 + the lowest count among its connections last tick (``calls``
    (N,) int), capped at :data:`NO_CALL`."""
    return kernels.floods(
        np.ascontiguousarray(flags, dtype=bool), np.ascontiguousarray(calls, dtype=np.int64),
        np.ascontiguousarray(radio, dtype=np.int64).reshape(-1, 2), int(seed),
        np.ascontiguousarray(inside, dtype=bool), np.ascontiguousarray(silent, dtype=bool),
        np.ascontiguousarray(out_state, dtype=np.int8), OPEN, NO_CALL)


def spring_edges(near: np.ndarray, tied: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """``(pairs (M, 2) int64, linked (M,) bool)``: the pairs i < j, sorted, that carry
    springs: every connection ``near`` (E, 2), and every tied pair of ``tied`` (K, 3) (the
    links, half links and closing pulls: linked robots keep tabs on each other even when
    their connection is lost), ``linked`` saying which are tied; by one merge in a kernel
    (``kernels.spring_pairs``). Without tied pairs, ``near`` itself and no links. ``near``
    that are not sorted distinct rows i < j are made so first."""
    if not len(tied):
        return near, np.zeros(len(near), dtype=bool)
    tied = np.ascontiguousarray(tied, dtype=np.int64)
    e = np.asarray(near)
    ok, pairs, linked = kernels.spring_pairs(np.ascontiguousarray(e, dtype=np.int64)
                                             .reshape(-1, 2), tied)
    if not ok:
        m = max(int(n), int(e.max()) + 1 if e.size else 0, int(tied[:, :2].max()) + 1)
        e = unique_pairs(e.astype(np.int64).reshape(-1, 2), m)
        ok, pairs, linked = kernels.spring_pairs(e[e[:, 0] != e[:, 1]], tied)
    return pairs, linked


def open_pairs_left(inside: np.ndarray, silent: np.ndarray, in_state: np.ndarray,
                    out_state: np.ndarray, closing: np.ndarray) -> bool:
    """Whether some port type has an open output port on a live robot in the structure
    (``inside``, ``silent`` (N,) bool; ``in_state``, ``out_state`` (N, P)) and an open
    input port on a live robot outside it -- inside it, for a closing port type
    (``closing`` (P,) bool; :mod:`swarm_mj.growth.closing`): a link can still be made.
    By a kernel (``kernels.open_pairs_left``)."""
    return bool(kernels.open_pairs_left(
        np.ascontiguousarray(inside, dtype=bool), np.ascontiguousarray(silent, dtype=bool),
        np.ascontiguousarray(in_state, dtype=np.int8),
        np.ascontiguousarray(out_state, dtype=np.int8),
        np.ascontiguousarray(closing, dtype=bool), OPEN))
