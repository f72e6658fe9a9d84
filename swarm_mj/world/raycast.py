"""A culled, analytic ray cast for the robots' horizontal IR rays.

MuJoCo's rangefinder (like ``mj_ray``) tests every geom in the scene: 1000 robots x 8 rays
cost ~380 ms per call. Here the rays are horizontal, so each robot's shell is a circle and
each wall or box obstacle an axis-aligned rectangle in 2D; robot-robot candidates come from a
``scipy.spatial.cKDTree`` over the robot centres (pairs closer than rim + range + radius),
walls and obstacles (a handful) against the rays of the robots within range of them. The
result is the same reading as MuJoCo's rangefinder with ``cutoff = ir_range`` (nearest
non-negative hit distance along the ray, clipped to ``ir_range``; nothing seen =
``ir_range``), to ~1e-12 m for planar robots (tests/world/test_raycast.py checks 1e-6 on
random scenes). For wheeled robots the rays are
projected onto the floor plane, which ignores their small pitch and roll.

``cast_reference`` is the per-ray reference path (plain loops); the vectorised ``cast``
is tested against it and against the rangefinder.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from swarm_mj import fpmath

#: Slack (m) of the static-shape culling in :func:`cast`: far above rounding errors.
_CULL_MARGIN = 1e-6


def _ray_circle(o, d, c, r):
    """Distance along unit rays (o, d) to circles (c, r): smallest root >= 0, or inf.

    Matches MuJoCo's ray-vs-cylinder side test: from inside a circle it returns the exit."""
    fx, fy = o[..., 0] - c[..., 0], o[..., 1] - c[..., 1]
    b = fx * d[..., 0] + fy * d[..., 1]
    cc = (fx * fx + fy * fy) - r * r
    with np.errstate(invalid="ignore"):
        sq = np.sqrt(b * b - cc)  # NaN where the ray's line misses the circle
    t0 = -b - sq
    t1 = -b + sq
    # NaN compares false: a miss (and only a miss) ends at inf
    return np.where(t0 >= 0, t0, np.where(t1 >= 0, t1, np.inf))


def _ray_rect(o, d, lo, hi):
    """Distance along unit rays (o, d) to axis-aligned rectangles [lo, hi]: smallest >= 0."""
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / d
        ta = (lo - o) * inv
        tb = (hi - o) * inv
    tmin = np.minimum(ta, tb)
    tmax = np.maximum(ta, tb)
    # A ray parallel to a slab: inside it -> (-inf, inf), outside -> no hit.
    par = d == 0
    inside = (o >= lo) & (o <= hi)
    tmin = np.where(par, np.where(inside, -np.inf, np.inf), tmin)
    tmax = np.where(par, np.where(inside, np.inf, -np.inf), tmax)
    t_enter = np.maximum(tmin[..., 0], tmin[..., 1])  # = max / min over the two slabs
    t_exit = np.minimum(tmax[..., 0], tmax[..., 1])
    hit = t_enter <= t_exit
    t = np.where(t_enter >= 0, t_enter, np.where(t_exit >= 0, t_exit, np.inf))
    return np.where(hit, t, np.inf)


def cast(
    origins: np.ndarray,
    dirs: np.ndarray,
    centres: np.ndarray,
    radius: float,
    max_range: float,
    rects: np.ndarray | None = None,
    circles: np.ndarray | None = None,
    reach: float | None = None,
) -> np.ndarray:
    """IR readings of N robots with S rays each.

    Args:
        origins: (N, S, 2) ray origins (x, y), world frame.
        dirs: (N, S, 2) ray directions (need not be unit; normalised here).
        centres: (N, 2) robot centres; robot i's own circle is never tested by its rays.
        radius: robot shell radius (m).
        max_range: IR range: readings are clipped to it, nothing seen reads it.
        rects: (B, 4) static axis-aligned rectangles (xmin, ymin, xmax, ymax) (walls, boxes).
        circles: (C, 3) static circles (x, y, r) (cylinder obstacles).
        reach: max distance from a robot's centre to its rays' origins (default ``radius``).

    Returns:
        (N, S) distances in [0, max_range].
    """
    origins = np.asarray(origins, dtype=float)
    n, s = origins.shape[:2]
    d = np.asarray(dirs, dtype=float)
    # = d / np.linalg.norm(d, axis=-1, keepdims=True), without a reduction over the last axis
    d = d / np.sqrt(d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1])[..., None]
    out = np.full((n, s), np.inf)
    if n == 0:
        return out.reshape(0, s)
    reach = radius if reach is None else reach
    flat = out.reshape(-1)
    o_flat, d_flat = origins.reshape(-1, 2), d.reshape(-1, 2)
    centres = np.asarray(centres, dtype=float)
    # Static shapes: only the robots within range of a shape (their centre within
    # reach + max_range, plus a margin for rounding) have their rays tested against it. A
    # ray hits a shape no nearer than the distance from its origin to it, and every reading
    # is clipped to max_range, so the pairs left out change nothing.
    near = max_range + reach + _CULL_MARGIN
    rays = np.arange(s)
    if rects is not None and len(rects):
        rects = np.asarray(rects, dtype=float)
        cx, cy = centres[:, 0, None], centres[:, 1, None]
        dx = np.maximum(np.maximum(rects[:, 0] - cx, cx - rects[:, 2]), 0.0)
        dy = np.maximum(np.maximum(rects[:, 1] - cy, cy - rects[:, 3]), 0.0)
        robot, shape = np.nonzero(dx * dx + dy * dy <= near * near)
        if len(robot):
            ray = (robot[:, None] * s + rays).reshape(-1)
            shape = np.repeat(shape, s)
            t = _ray_rect(o_flat[ray], d_flat[ray], rects[shape, :2], rects[shape, 2:])
            np.minimum.at(flat, ray, t)
    if circles is not None and len(circles):
        circles = np.asarray(circles, dtype=float)
        gap = np.hypot(centres[:, 0, None] - circles[:, 0], centres[:, 1, None] - circles[:, 1])
        robot, shape = np.nonzero(gap - circles[:, 2] <= near)
        if len(robot):
            ray = (robot[:, None] * s + rays).reshape(-1)
            shape = np.repeat(shape, s)
            t = _ray_circle(o_flat[ray], d_flat[ray], circles[shape, :2], circles[shape, 2])
            np.minimum.at(flat, ray, t)
    if n > 1:
        # every pair closer than this, and maybe some at that distance to rounding (tree
        # shapes differ there): a ray from within ``reach`` of a centre cannot come within
        # ``max_range`` of a circle that far away, so those change no reading
        tree = cKDTree(centres, balanced_tree=False, compact_nodes=False)  # quicker to build
        pairs = tree.query_pairs(reach + max_range + radius, output_type="ndarray")
        if len(pairs):
            src = np.concatenate([pairs[:, 0], pairs[:, 1]])
            dst = np.concatenate([pairs[:, 1], pairs[:, 0]])
            t = _ray_circle(origins[src], d[src], centres[dst][:, None, :], radius)  # (P, S)
            idx = (src[:, None] * s + np.arange(s)).reshape(-1)
            np.minimum.at(flat, idx, t.reshape(-1))
    return np.minimum(out, max_range)


def cast_reference(origins, dirs, centres, radius, max_range, rects=None, circles=None):
    """Same as :func:`cast`, one ray and one target at a time (no culling)."""
    origins = np.asarray(origins, dtype=float)
    n, s = origins.shape[:2]
    out = np.full((n, s), float(max_range))
    targets = []
    for r in rects if rects is not None else ():
        targets.append(("rect", -1, np.asarray(r, dtype=float)))
    for c in circles if circles is not None else ():
        targets.append(("circle", -1, np.asarray(c, dtype=float)))
    for j in range(len(centres)):
        targets.append(("circle", j, np.array([centres[j][0], centres[j][1], radius])))
    for i in range(n):
        for k in range(s):
            o = origins[i, k]
            dv = np.asarray(dirs[i, k], dtype=float)
            dv = dv / np.sqrt(fpmath.dot(dv, dv))
            for kind, owner, g in targets:
                if owner == i:
                    continue
                if kind == "rect":
                    t = float(_ray_rect(o, dv, g[:2], g[2:]))
                else:
                    t = float(_ray_circle(o, dv, g[:2], g[2]))
                out[i, k] = min(out[i, k], t)
    return out
