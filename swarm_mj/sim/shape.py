"""How well a structure is laid out: link crossings, chain extension, link lengths.

Topology (``phenotype``) says which robot is linked to which; these figures say whether
the links lie as the paper's figures draw them: no two links crossing, each chain of one
port type stretched out rather than folded, links near their rest length ``L_att`` and
shorter than the cutoff D. Pure numpy; no MuJoCo.

Conventions: ``positions`` (N, 2) m; ``links`` (L, 3) int rows ``(parent, child, port)``
as :meth:`swarm_mj.growth.Growth.links` returns them.
"""

from __future__ import annotations

import numpy as np

from swarm_mj.growth.geometry import segments_cross

#: Work per block of segment pairs in :func:`link_crossings` (bounds the memory used).
_BLOCK = 1 << 20


def link_crossings(positions: np.ndarray, links: np.ndarray) -> int:
    """Number of pairs of links whose segments cross (links sharing a robot never count).

    Two segments cross when each one's end points lie strictly on opposite sides of the
    other's line (touching or collinear overlaps do not count). O(L^2), in blocks.
    """
    pos = np.asarray(positions, dtype=float)
    seg = np.asarray(links, dtype=np.int64).reshape(-1, 3)[:, :2]
    n_links = len(seg)
    if n_links < 2:
        return 0
    total = 0
    rows = max(1, _BLOCK // n_links)
    for start in range(0, n_links, rows):
        i = np.arange(start, min(start + rows, n_links))
        ii, jj = np.meshgrid(i, np.arange(n_links), indexing="ij")
        keep = jj > ii
        ii, jj = ii[keep], jj[keep]
        a, b = seg[ii], seg[jj]
        shared = ((a[:, :1] == b).any(axis=1)) | ((a[:, 1:] == b).any(axis=1))
        ii, jj = ii[~shared], jj[~shared]
        cross = segments_cross(pos[seg[ii, 0]], pos[seg[ii, 1]], pos[seg[jj, 0]],
                               pos[seg[jj, 1]])
        total += int(cross.sum())
    return total


def chains(links: np.ndarray, port: int) -> list[np.ndarray]:
    """The chains of one port type: maximal paths of links on ``port``, each an (k,) int
    array of robots from its first parent to its last child (k >= 2), ordered by first robot.

    Every robot has at most one input link per port, so the links of one port form paths
    (or trees, where one parent has several children on the port: each branch then ends
    a chain and the others start new ones from that parent).
    """
    rows = np.asarray(links, dtype=np.int64).reshape(-1, 3)
    rows = rows[rows[:, 2] == port]
    children: dict[int, list[int]] = {}
    for p, c in rows[:, :2].tolist():
        children.setdefault(p, []).append(c)
    has_parent = set(rows[:, 1].tolist())
    out = []
    starts = sorted(p for p in children if p not in has_parent)
    todo = [(s, c) for s in starts for c in sorted(children[s])]
    while todo:
        first, nxt = todo.pop(0)
        path = [first, nxt]
        while nxt in children:
            kids = sorted(children[nxt])
            todo.extend((nxt, k) for k in kids[1:])
            nxt = kids[0]
            path.append(nxt)
        out.append(np.asarray(path, dtype=np.int64))
    return sorted(out, key=lambda c: int(c[0]))


def extension(positions: np.ndarray, chain: np.ndarray) -> float:
    """End-to-end distance over contour length of a chain (k,) of robots: 1 = straight,
    near 0 = folded back on itself. NaN for a chain of zero length."""
    pts = np.asarray(positions, dtype=float)[chain]
    contour = float(np.sum(np.hypot(*np.diff(pts, axis=0).T)))
    if contour <= 0.0:
        return float("nan")
    return float(np.hypot(*(pts[-1] - pts[0]))) / contour


def shape_metrics(positions: np.ndarray, links: np.ndarray, port_names: tuple[str, ...],
                  L_att: float, cutoff: float) -> dict:
    """The shape figures of ``metrics.json``: a JSON-ready dict.

    - ``link_crossings``: pairs of crossing links (:func:`link_crossings`);
    - ``extension``: per port type with a chain of two links or more: ``chains`` (how
      many), ``median`` and ``min`` extension over its chains of >= 2 links
      (:func:`extension`), and ``longest`` (extension of its longest chain);
    - ``body_extension``: the longest chain of the first port type (the body); None
      when it has fewer than two links;
    - ``link_length_m``: min, median, max; ``link_length_over_L_att``: median length /
      ``L_att``; ``links_beyond_cutoff``: links longer than D (their gradient exchange
      is cut until they close again).
    """
    pos = np.asarray(positions, dtype=float)
    rows = np.asarray(links, dtype=np.int64).reshape(-1, 3)
    ext = {}
    body = None
    for k, name in enumerate(port_names):
        long = [c for c in chains(rows, k) if len(c) >= 3]
        if not long:
            continue
        values = [extension(pos, c) for c in long]
        longest = max(long, key=len)
        ext[name] = {"chains": len(long), "median": _r(np.median(values)),
                     "min": _r(np.min(values)), "longest": _r(extension(pos, longest))}
        if k == 0:
            body = ext[name]["longest"]
    lengths = np.hypot(*(pos[rows[:, 0]] - pos[rows[:, 1]]).T) if len(rows) else np.zeros(0)
    stats = ({"min": _r(lengths.min()), "median": _r(np.median(lengths)),
              "max": _r(lengths.max())} if len(lengths) else None)
    return {
        "link_crossings": link_crossings(pos, rows),
        "extension": ext,
        "body_extension": body,
        "link_length_m": stats,
        "link_length_over_L_att": (_r(np.median(lengths) / L_att)
                                   if len(lengths) and L_att > 0 else None),
        "links_beyond_cutoff": int(np.sum(lengths > cutoff)),
    }


def _r(x: float) -> float:
    """Rounded for metrics.json (4 decimals: 0.1 mm, or 1e-4 of a ratio)."""
    return round(float(x), 4)
