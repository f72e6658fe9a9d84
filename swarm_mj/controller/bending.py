"""Bending stiffness of chains: a robot between two links of one port type straightens them.

For every robot ``i`` that holds an input link from ``h`` and an output link to ``j`` on
the same port (an inner robot of a body or a leg), the bend term
``b = k_bend (r_h + r_j - 2 r_i) / 2`` (positions in m; ``r_i - `` the offset of ``i``
from the midpoint of its partners) pulls ``i`` towards that midpoint and, in reaction,
``h`` and ``j`` by ``-b / 2`` each: the three terms sum to zero, so bending straightens a
chain without pushing it across the floor (a one-sided term did: a bend held by other
springs then self-propelled the structure, measured at 0.017 m/s for ever). Every robot
computes the terms of the triples it belongs to from the relative positions of the other
two, which are its link partners or theirs (within two links, so within range). A chain
with free ends relaxes to a straight line; the links keep its length. An addition to the
paper (``motion.k_bend``, 0 = off); see docs/settling.md.

Summed to zero, the terms cancel inside an arc of even curvature (each robot's own term
and its share of its two neighbours' reactions are equal and opposite to first order), so
a curled chain straightens only from its ends, over a time that grows as the fourth power
of its length. Without the reaction (``reaction=False``: ``motion.unfold_straighten``)
every inner robot drives to its partners' midpoint and the floor takes the reaction: an
arc straightens along its whole length at once, and a bend held by other springs drives
the structure across the floor, which is why that form is used for a limited time only.
"""

from __future__ import annotations

import numpy as np


def chain_triples(links: np.ndarray) -> np.ndarray:
    """(B, 3) int64 rows ``(robot, parent, child)``, sorted by robot then port: every robot
    with an input link from ``parent`` and an output link to ``child`` on the same port.

    ``links``: (L, 3) rows ``(parent, child, port)``. An output port with several links
    gives one row per child.
    """
    lk = np.asarray(links, dtype=np.int64).reshape(-1, 3)
    if len(lk) < 2:
        return np.zeros((0, 3), dtype=np.int64)
    parent_of = {(int(c), int(k)): int(p) for p, c, k in lk}
    rows = [(int(p), parent_of[(int(p), int(k))], int(c), int(k)) for p, c, k in lk
            if (int(p), int(k)) in parent_of]
    rows.sort(key=lambda r: (r[0], r[3], r[2]))
    return np.asarray([r[:3] for r in rows], dtype=np.int64).reshape(-1, 3)


def bend_rows(triples: np.ndarray, n: int, reaction: bool = True,
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Who feels which bend term: ``(owner, row, weight)``, each (3B,), sorted by owner
    then row: robot ``owner[k]`` gets ``weight[k]`` (1 for the middle robot, -1/2 for each
    end; 0 for the ends without ``reaction``) times the bend term of triple
    ``triples[row[k]]`` ((B, 3) as :func:`chain_triples` gives them)."""
    t = np.asarray(triples, dtype=np.int64).reshape(-1, 3)
    rows = np.arange(len(t))
    owner = np.concatenate([t[:, 0], t[:, 1], t[:, 2]])
    row = np.concatenate([rows, rows, rows])
    weight = np.concatenate([np.ones(len(t)), np.full(2 * len(t), -0.5 if reaction else 0.0)])
    order = np.argsort(owner * max(len(t), 1) + row, kind="stable")
    return owner[order], row[order], weight[order]


def bend_terms(rel_parent: np.ndarray, rel_middle: np.ndarray, rel_child: np.ndarray,
               weight: np.ndarray, k_bend: float) -> np.ndarray:
    """(M, 2) bend terms on M robots, from the positions (M, 2) of a triple's parent,
    middle and child relative to each robot, and its weight (M,) (:func:`bend_rows`)."""
    b = 0.5 * k_bend * (np.asarray(rel_parent) + np.asarray(rel_child)
                        - 2.0 * np.asarray(rel_middle))
    return b * np.asarray(weight, dtype=float)[:, None]
