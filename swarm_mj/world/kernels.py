"""Compiled kernels (numba) of the IR sense and of the planar control update.

- :func:`pose_sites`: the IR sites posed from the robot bodies with the operations of
  MuJoCo's ``mj_local2Global`` in its order, so the same bits as the full model's
  ``site_xpos`` / ``site_xmat`` for bodies turned about z only
  (tests/world/test_physics_model.py checks it against MuJoCo);
- :func:`sense`: the IR readings, a culled analytic ray cast. MuJoCo's rangefinder (like
  ``mj_ray``) tests every geom in the scene: 1000 robots x 8 rays cost ~380 ms per call.
  The rays are horizontal, so each robot's shell is a circle and each wall or box obstacle
  an axis-aligned rectangle in 2D; a robot's rays are tested against the static shapes
  within range of it and against the robots of its own and the 8 neighbouring cells of a
  uniform grid (cells no smaller than the reach of a ray plus a robot's radius). The result
  is MuJoCo's rangefinder reading with ``cutoff = ir_range`` (nearest non-negative hit
  distance along the ray, clipped to ``ir_range``; nothing seen = ``ir_range``), to ~1e-12 m
  for planar robots (tests/world/test_raycast.py checks 1e-6 against the rangefinders on
  random scenes). For wheeled robots the rays are projected onto the floor plane, which
  ignores their small pitch and roll.
- :func:`planar_wheels` and :func:`planar_ctrl`: ``World.step``'s planar path: the wheel
  speeds clipped and turned into (v, omega), and every substep the world-frame velocity
  targets ``v cos(yaw)``, ``v sin(yaw)``.

A minimum is taken as numpy's ``np.minimum`` takes it (:func:`_min`: NaN propagates, of two
equal values the second), as the kernels' first (numpy) form did, so that the trials'
bits stay the same. Plain loops, ``cache=True``, ``error_model="numpy"`` (x / 0 is inf or
NaN, as in numpy), no ``fastmath`` (no reassociation, no fused multiply-add), one core.
"""

from __future__ import annotations

import math

import numba
import numpy as np

_INF = np.inf


@numba.njit(cache=True, error_model="numpy", inline="always")
def _min(a, b):
    """``np.minimum(a, b)`` for two floats: NaN if either is NaN, ``b`` when equal."""
    if a < b or a != a:
        return a
    return b


@numba.njit(cache=True, error_model="numpy", inline="always")
def _max(a, b):
    """``np.maximum(a, b)`` for two floats: NaN if either is NaN, ``b`` when equal."""
    if a > b or a != a:
        return a
    return b


@numba.njit(cache=True, error_model="numpy", inline="always")
def _ray_circle(ox, oy, dx, dy, cx, cy, r):
    """Distance along the unit ray (o, d) to the circle (c, r): the smallest root >= 0, or
    inf. As MuJoCo's ray-vs-cylinder side test, from inside a circle it is the exit."""
    fx = ox - cx
    fy = oy - cy
    b = fx * dx + fy * dy
    cc = (fx * fx + fy * fy) - r * r
    sq = np.sqrt(b * b - cc)  # NaN where the ray's line misses the circle
    t0 = -b - sq
    if t0 >= 0:
        return t0
    t1 = -b + sq
    if t1 >= 0:
        return t1
    return _INF


@numba.njit(cache=True, error_model="numpy", inline="always")
def _slab(o, d, lo, hi):
    """(tmin, tmax) of :func:`_ray_rect` along one axis (a ray parallel to the slab:
    inside it (-inf, inf), outside no hit)."""
    if d == 0:
        if o >= lo and o <= hi:
            return -_INF, _INF
        return _INF, -_INF
    inv = 1.0 / d
    ta = (lo - o) * inv
    tb = (hi - o) * inv
    return _min(ta, tb), _max(ta, tb)


@numba.njit(cache=True, error_model="numpy", inline="always")
def _ray_rect(ox, oy, dx, dy, x0, y0, x1, y1):
    """Distance along the unit ray (o, d) to the rectangle [x0, x1] x [y0, y1]: the
    smallest >= 0, or inf."""
    tminx, tmaxx = _slab(ox, dx, x0, x1)
    tminy, tmaxy = _slab(oy, dy, y0, y1)
    t_enter = _max(tminx, tminy)
    t_exit = _min(tmaxx, tmaxy)
    if not t_enter <= t_exit:
        return _INF
    if t_enter >= 0:
        return t_enter
    if t_exit >= 0:
        return t_exit
    return _INF


@numba.njit(cache=True, error_model="numpy")
def pose_sites(xpos, xmat, xquat, body, site_pos, site_quat, org, dirs):
    """World (x, y) of the sites fixed on the bodies ``body`` (N,) int64, as
    ``mj_kinematics`` computes them, into ``org`` (N, K, 2) (``site_xpos[..., :2]``), and
    the x, y of the site z axes into ``dirs`` (N, K, 2) (``site_xmat[..., [2, 5]]``).

    ``xpos`` (nbody, 3), ``xmat`` (nbody, 9), ``xquat`` (nbody, 4): the bodies' poses;
    ``site_pos`` (K, 3), ``site_quat`` (K, 4): the sites in the body frame. The terms that
    are exact zeros for bodies turned about z only and sites with horizontal z axes
    (``xquat[:, 1:3]``, ``xmat[:, [2, 5]]``, ``site_quat[:, 3]``) are left out."""
    for i in range(body.shape[0]):
        b = body[i]
        p0, p1 = xpos[b, 0], xpos[b, 1]
        m0, m1, m3, m4 = xmat[b, 0], xmat[b, 1], xmat[b, 3], xmat[b, 4]
        a0, a3 = xquat[b, 0], xquat[b, 3]
        for k in range(site_pos.shape[0]):
            v0, v1 = site_pos[k, 0], site_pos[k, 1]
            b0, b1, b2 = site_quat[k, 0], site_quat[k, 1], site_quat[k, 2]
            org[i, k, 0] = (m0 * v0 + m1 * v1) + p0
            org[i, k, 1] = (m3 * v0 + m4 * v1) + p1
            q0 = a0 * b0
            q1 = a0 * b1 - a3 * b2
            q2 = a0 * b2 + a3 * b1
            q3 = a3 * b0
            dirs[i, k, 0] = 2 * (q1 * q3 + q0 * q2)
            dirs[i, k, 1] = 2 * (q2 * q3 - q0 * q1)


@numba.njit(cache=True, error_model="numpy")
def _grid(centres, cell):
    """Robots sorted by cell of a uniform grid over ``centres`` (N, 2): ``(order, start,
    ix, iy, nx, ny)``; robot ``order[start[c]:start[c + 1]]`` lie in cell ``c = gx * ny +
    gy``, ``ix``/``iy`` (N,) each robot's cell. The cell side is ``cell`` (> 0), doubled
    until there are at most 16 N + 64 cells (any side >= the query radius finds every
    pair)."""
    n = centres.shape[0]
    xmin, ymin = centres[0, 0], centres[0, 1]
    xmax, ymax = xmin, ymin
    for i in range(1, n):
        x, y = centres[i, 0], centres[i, 1]
        xmin, xmax = min(xmin, x), max(xmax, x)
        ymin, ymax = min(ymin, y), max(ymax, y)
    cap = 16 * n + 64
    while ((xmax - xmin) / cell + 1.0) * ((ymax - ymin) / cell + 1.0) > cap:
        cell *= 2.0
    nx = int((xmax - xmin) / cell) + 1
    ny = int((ymax - ymin) / cell) + 1
    ix = np.empty(n, dtype=np.int64)
    iy = np.empty(n, dtype=np.int64)
    count = np.zeros(nx * ny + 1, dtype=np.int64)
    for i in range(n):
        gx = min(int((centres[i, 0] - xmin) / cell), nx - 1)
        gy = min(int((centres[i, 1] - ymin) / cell), ny - 1)
        ix[i], iy[i] = gx, gy
        count[gx * ny + gy + 1] += 1
    for c in range(nx * ny):
        count[c + 1] += count[c]
    fill = count[:-1].copy()
    order = np.empty(n, dtype=np.int64)
    for i in range(n):
        c = ix[i] * ny + iy[i]
        order[fill[c]] = i
        fill[c] += 1
    return order, count, ix, iy, nx, ny


@numba.njit(cache=True, error_model="numpy", inline="always")
def _neighbours(i, centres, order, start, ix, iy, nx, ny, cut2, nbr):
    """The robots j != i of the cells around robot i's (a grid of :func:`_grid`) with
    squared distance <= ``cut2`` written to ``nbr[:m]`` in cell order; returns m."""
    cx, cy = centres[i, 0], centres[i, 1]
    m = 0
    for gx in range(max(ix[i] - 1, 0), min(ix[i] + 2, nx)):
        for gy in range(max(iy[i] - 1, 0), min(iy[i] + 2, ny)):
            c = gx * ny + gy
            for q in range(start[c], start[c + 1]):
                j = order[q]
                ex, ey = centres[j, 0] - cx, centres[j, 1] - cy
                if j != i and ex * ex + ey * ey <= cut2:
                    nbr[m] = j
                    m += 1
    return m


@numba.njit(cache=True, error_model="numpy")
def grid_pairs(centres, cut):
    """(P, 2) int64 pairs i < j of ``centres`` (N, 2) closer than ``cut`` (squared
    distance <= cut^2), as :func:`sense` finds them, sorted (the tests check them against
    ``scipy.spatial.cKDTree.query_pairs``)."""
    n = centres.shape[0]
    if n < 2:
        return np.zeros((0, 2), dtype=np.int64)
    order, start, ix, iy, nx, ny = _grid(centres, cut)
    nbr = np.empty(n, dtype=np.int64)
    found = []
    for i in range(n):
        m = _neighbours(i, centres, order, start, ix, iy, nx, ny, cut * cut, nbr)
        for q in range(m):
            if i < nbr[q]:
                found.append((i, nbr[q]))
    out = np.empty((len(found), 2), dtype=np.int64)
    for k in range(len(found)):
        out[k, 0], out[k, 1] = found[k]
    keys = out[:, 0] * n + out[:, 1]
    return out[np.argsort(keys)]


@numba.njit(cache=True, error_model="numpy")
def sense(xpos, xmat, xquat, body, gxpos, shell, site_pos, site_quat, radius, max_range,
          reach, rects, circles, org, dirs, out):
    """IR readings of N robots with K rays each (module docs).

    Robot by robot: its candidate shapes (the static rectangles, then circles, within
    ``max_range + reach`` (+ 1e-6 m for rounding); then the robots of the neighbouring cells
    closer than ``reach + max_range + radius``: a ray from within ``reach`` of a centre
    cannot come within ``max_range`` of a circle farther away),
    and only if it has any, its unit rays against them in that order; a robot without
    candidates reads ``max_range`` on every ray (``min(inf, max_range)``).

    Args:
        xpos (nbody, 3), xmat (nbody, 9), xquat (nbody, 4): ``data.xpos`` etc. (read only).
        body (N,) int64: the robots' body ids.
        gxpos (ngeom, 3): ``data.geom_xpos``; shell (N,) int64: the robots' shell geom ids
            (the circles' centres, x and y).
        site_pos (K, 3), site_quat (K, 4): the IR sites in the body frame.
        radius: the robots' shell radius, m; max_range: the IR range (readings are
            clipped to it, nothing seen reads it), m; reach: the largest distance from a
            robot's centre to its rays' origins, m.
        rects (B, 4): static axis-aligned rectangles (xmin, ymin, xmax, ymax) (walls,
            boxes); circles (C, 3): static circles (x, y, r) (cylinders); m.
        org, dirs (N, K, 2): written with the rays' origins and (unnormalised) directions.
        out (N, K): written with the readings in [0, max_range].

    Returns:
        False (and ``out`` unwritten) where a centre is not finite (no grid), True
        otherwise.
    """
    n, s = out.shape[0], out.shape[1]
    pose_sites(xpos, xmat, xquat, body, site_pos, site_quat, org, dirs)
    if n == 0:
        return True
    centres = np.empty((n, 2))
    for i in range(n):
        g = shell[i]
        centres[i, 0], centres[i, 1] = gxpos[g, 0], gxpos[g, 1]
        if not (np.isfinite(centres[i, 0]) and np.isfinite(centres[i, 1])):
            return False
    near = max_range + reach + 1e-6  # the culling's slack: far above rounding
    cut = reach + max_range + radius  # robot pairs farther apart change no reading
    cut2 = cut * cut
    order, start, ix, iy, nx, ny = _grid(centres, cut)
    nr, nc = rects.shape[0], circles.shape[0]
    hit_r = np.empty(nr, dtype=np.bool_)
    hit_c = np.empty(nc, dtype=np.bool_)
    nbr = np.empty(n, dtype=np.int64)
    ux = np.empty(s)
    uy = np.empty(s)
    for i in range(n):
        cx, cy = centres[i, 0], centres[i, 1]
        found = False
        for j in range(nr):  # static rectangles within range
            dx = _max(_max(rects[j, 0] - cx, cx - rects[j, 2]), 0.0)
            dy = _max(_max(rects[j, 1] - cy, cy - rects[j, 3]), 0.0)
            hit_r[j] = dx * dx + dy * dy <= near * near
            found |= hit_r[j]
        for j in range(nc):  # static circles within range
            hit_c[j] = (np.hypot(cx - circles[j, 0], cy - circles[j, 1]) - circles[j, 2]
                        <= near)
            found |= hit_c[j]
        m = _neighbours(i, centres, order, start, ix, iy, nx, ny, cut2, nbr)
        if not found and m == 0:
            for k in range(s):
                out[i, k] = _min(_INF, max_range)
            continue
        for k in range(s):  # the unit rays
            zx, zy = dirs[i, k, 0], dirs[i, k, 1]
            norm = np.sqrt(zx * zx + zy * zy)
            ux[k], uy[k] = zx / norm, zy / norm
        for k in range(s):
            ox, oy = org[i, k, 0], org[i, k, 1]
            dx, dy = ux[k], uy[k]
            t = _INF
            for j in range(nr):
                if hit_r[j]:
                    t = _min(t, _ray_rect(ox, oy, dx, dy, rects[j, 0], rects[j, 1],
                                          rects[j, 2], rects[j, 3]))
            for j in range(nc):
                if hit_c[j]:
                    t = _min(t, _ray_circle(ox, oy, dx, dy, circles[j, 0], circles[j, 1],
                                            circles[j, 2]))
            for q in range(m):
                j = nbr[q]
                t = _min(t, _ray_circle(ox, oy, dx, dy, centres[j, 0], centres[j, 1],
                                        radius))
            out[i, k] = _min(t, max_range)
    return True


@numba.njit(cache=True, error_model="numpy")
def planar_wheels(w, wmax, wheel_radius, axle_track, act, v, ctrl):
    """``World.step``'s planar conversion: wheel speeds ``w`` (N, 2) [left, right] (rad/s)
    clipped to +-``wmax`` (as ``np.minimum(np.maximum(w, -wmax), wmax)``: NaN stays NaN),
    then ``v`` (N,) = r (wl + wr) / 2 (m/s) written, and omega = r (wr - wl) / track
    (rad/s) into ``ctrl[act[i, 2]]`` (``act`` (N, 3) int64: robot i's vx, vy, wz
    actuators)."""
    for i in range(w.shape[0]):
        wl = _min(_max(w[i, 0], -wmax), wmax)
        wr = _min(_max(w[i, 1], -wmax), wmax)
        v[i] = wheel_radius * (wl + wr) / 2
        ctrl[act[i, 2]] = wheel_radius * (wr - wl) / axle_track


@numba.njit(cache=True, error_model="numpy")
def planar_ctrl(v, qpos, q, act, ctrl):
    """One substep's world-frame velocity targets: ``ctrl[act[i, 0]] = v[i] cos(yaw_i)``,
    ``ctrl[act[i, 1]] = v[i] sin(yaw_i)``, ``yaw_i = qpos[q[i, 2]]`` (``q`` (N, 3) int64:
    robot i's x, y, yaw joint addresses)."""
    for i in range(v.shape[0]):
        yaw = qpos[q[i, 2]]
        ctrl[act[i, 0]] = v[i] * math.cos(yaw)
        ctrl[act[i, 1]] = v[i] * math.sin(yaw)


@numba.njit(cache=True, error_model="numpy")
def poses(qpos, q, out):
    """``World.poses``: ``out`` (N, 3) = ``qpos[q]`` (``q`` (N, 3) int64: the x, y, yaw
    addresses) with the yaw wrapped as ``(yaw + pi) % (2 pi) - pi`` (Python's / numpy's
    float modulo: the sign of the divisor)."""
    for i in range(q.shape[0]):
        out[i, 0] = qpos[q[i, 0]]
        out[i, 1] = qpos[q[i, 1]]
        out[i, 2] = (qpos[q[i, 2]] + np.pi) % (2 * np.pi) - np.pi
