"""The motion controller's first stage, compiled (numba, ``cache=True``, no ``fastmath``):
springs, drifts, contact stop and the velocity command of every robot (:func:`commands`;
the second stage, search and wheel speeds: :mod:`swarm_mj.controller.search_kernels`). The
behaviour is described in :mod:`swarm_mj.controller.flock`; :meth:`FlockController.step
<swarm_mj.controller.flock.FlockController>` runs both stages.

One loop over the directed connections sums the springs per robot in (owner, neighbour)
order from 0.0 (:func:`spring_term` of each); a loop over the robots does the rest, each
robot from its own row and its connections' rows only. The transcendental functions
(``atan2``, ``cos``, ``sin``) run between the kernels, through :mod:`swarm_mj.fpmath` (the
C library's values on every CPU); ``np.hypot`` is the C library's ``hypot``.

- :func:`sorted_distinct`: whether the connections are sorted distinct rows ``i < j``:
  then the rows ``(j, i)``, ``(i, j)`` of each connection in turn visit every robot's
  neighbours in increasing order, the order of
  :func:`~swarm_mj.controller.springs.directed_edges`;
- :func:`spring_term` (one connection) and :func:`without_contacts` (one command): plain
  scalar functions whose ``.py_func`` is the same code run by Python, readable and
  steppable (the tests call them on cases worked by hand).

``motion.contact_stop`` (:func:`without_contacts`): a robot squeezed against a wall or
another robot keeps commanding a push into the contact and rocks in place, so large flocks
never come to rest (docs/settling.md). With ``contact_stop`` > 0 the IR readings below it
are contacts, and the spring command loses what pushes into them, as a bumper would make
it.

The parameters travel as a record, :class:`~swarm_mj.controller.motion_records.SpringParams`,
built once per controller (``MotionParams.kernel_records``). A kernel calls only functions
of its own file: numba's cache (``cache=True``) does not see a change in a function of
another file that a cached kernel compiled in.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True)
def _feasible(vx, vy, hit, dirs):
    """Whether the command (vx, vy) pushes into no contact (``hit`` (8,) bool, the sensor
    directions ``dirs`` (8, 2)), to rounding (components up to 1e-12 m/s allowed)."""
    for k in range(dirs.shape[0]):
        if hit[k] and vx * dirs[k, 0] + vy * dirs[k, 1] > 1e-12:
            return False
    return True


@numba.njit(cache=True)
def without_contacts(vx, vy, ir, dirs, contact_stop):
    """A spring command (vx, vy), robot frame, m/s, less what pushes into what the robot
    touches (``motion.contact_stop``; module docs): the IR
    sensors whose reading (``ir`` (8,), m) is below ``contact_stop`` (m) are contacts,
    ``dirs`` (8, 2) their directions; the command becomes the nearest one with no positive
    component along any contact's direction: the command itself, its projection onto one
    contact's edge (the nearest such that pushes into no other), or zero."""
    hit = np.empty(dirs.shape[0], dtype=np.bool_)
    for k in range(dirs.shape[0]):
        hit[k] = ir[k] < contact_stop
    if _feasible(vx, vy, hit, dirs):
        bx, by, gap = vx, vy, 0.0
    else:
        bx, by, gap = 0.0, 0.0, np.hypot(vx, vy)
    for k in range(dirs.shape[0]):
        comp = vx * dirs[k, 0] + vy * dirs[k, 1]
        fx = vx - comp * dirs[k, 0]
        fy = vy - comp * dirs[k, 1]
        if hit[k] and comp > 0.0 and comp < gap and _feasible(fx, fy, hit, dirs):
            bx, by, gap = fx, fy, comp
    return bx, by


@numba.njit(cache=True)
def sorted_distinct(edges, n):
    """Whether ``edges`` (E, 2) int64 are sorted distinct rows ``i < j`` within ``0..n-1``
    (the pruned Delaunay graph's connections, the usual case)."""
    for e in range(edges.shape[0]):
        a, b = edges[e, 0], edges[e, 1]
        if a < 0 or a >= b or b >= n:
            return False
        if e > 0:
            pa, pb = edges[e - 1, 0], edges[e - 1, 1]
            if a < pa or (a == pa and b <= pb):
                return False
    return True


@numba.njit(cache=True, inline="always")
def _rel(poses, cos, sin, i, j):
    """Robot ``j``'s position in robot ``i``'s frame (``cos``, ``sin`` (N,) of the yaws)."""
    dx = poses[j, 0] - poses[i, 0]
    dy = poses[j, 1] - poses[i, 1]
    c, s = cos[i], sin[i]
    return c * dx + s * dy, -s * dx + c * dy


@numba.njit(cache=True, inline="always")
def spring_term(rx, ry, self_in, nbr_in, linked, cp):
    """The spring force (fx, fy) on a robot from one connection at (rx, ry) in its frame
    (m): ``k (d - L) u``, u the unit vector towards the connection, d its distance.

    Linked and both in the structure (``self_in``, ``nbr_in``, ``linked``): ``k_att,
    L_att``; both in, not linked: ``k_rep, L_rep``; otherwise none, or with ``delta``
    ``k_rep, L_rep``. ``ignores_free``: a robot in the structure feels no free robot.
    ``repulsion_only``: an unlinked structure pair only pushes (nothing beyond
    ``L_rep``). ``cutoff_band > 0``: a spring that is not a link fades as
    ``clip((cutoff - d) / cutoff_band, 0, 1)``, to zero at the cutoff. ``cp``: a
    :class:`~swarm_mj.controller.motion_records.SpringParams`."""
    d = np.hypot(rx, ry)
    both = self_in and nbr_in
    att = both and linked
    free_spring = (not both) and cp.delta
    if cp.ignores_free:
        free_spring = free_spring and not self_in
    rep = (both and not linked) or free_spring
    if cp.repulsion_only:
        rep = rep and not (both and not linked and d > cp.L_rep)
    k = cp.k_att if att else (cp.k_rep if rep else 0.0)
    length = cp.L_att if att else cp.L_rep
    if cp.cutoff_band > 0.0 and not att:
        fade = (cp.cutoff - d) / cp.cutoff_band  # clipped to [0, 1] (NaN stays NaN)
        if fade < 0.0:
            fade = 0.0
        if fade > 1.0:
            fade = 1.0
        k = k * fade
    if d > 0.0:
        mag = k * (d - length) / d
    else:
        mag = 0.0
    return rx * mag, ry * mag


@numba.njit(cache=True)
def commands(poses, cos, sin, pairs, eidx, both_ways, linked, inside, flags, calls, has_calls,
             bend, has_bend, extra, has_extra, travel, has_travel, centre, ir, cp):
    """Springs, drifts and the velocity command of every robot.

    Args:
        poses: (N, 3) x, y, yaw (m, rad); ``cos``, ``sin`` (N,) of the yaws.
        pairs: (R, 2) int64: with ``both_ways``, the connections (sorted distinct rows
            i < j, :func:`sorted_distinct`), each giving the rows (j, i) then (i, j); else
            directed rows (owner, neighbour) sorted by owner
            (:func:`~swarm_mj.controller.springs.directed_edges`), and ``eidx`` (R,) int64
            their connections (unused with ``both_ways``).
        linked: (E,) bool; inside, flags: (N,) bool.
        calls: (N,) int64 call hop counts (used with ``has_calls``).
        bend: (N, 2) summed bend terms, robot frame (used with ``has_bend``).
        extra, travel: (N, 2) world-frame drift and travel velocities, m/s (used with
            ``has_extra``, ``has_travel``).
        centre: (2,) the flock centre, m.
        ir: (N, 8) IR ranges, m (used with ``contact_stop > 0``: :func:`without_contacts`).
        cp: the :class:`~swarm_mj.controller.motion_records.SpringParams`.

    Returns:
        ``(force (N, 2) robot frame, world_force (N, 2), driven (N,) bool, xs, ys,
        speeds (N,))``: the velocity command (robot frame, m/s) of every robot and its
        ``np.hypot``: the capped spring velocity of a driven robot, else its HOME velocity.
    """
    n = poses.shape[0]
    force = np.zeros((n, 2))
    # lowest calls among each robot's connections (the first of the lowest, in order)
    seen = np.zeros(n, dtype=np.bool_)
    best = np.zeros(n, dtype=np.int64)
    best_of = np.zeros(n, dtype=np.int64)
    rows = pairs.shape[0] * (2 if both_ways else 1)
    for r in range(rows):
        if both_ways:  # the rows (j, i) then (i, j) of connection (i, j)
            e = r >> 1
            if r & 1:
                i, j = pairs[e, 0], pairs[e, 1]
            else:
                i, j = pairs[e, 1], pairs[e, 0]
            lk = linked[e]
        else:
            i, j = pairs[r, 0], pairs[r, 1]
            lk = linked[eidx[r]]
        rx, ry = _rel(poses, cos, sin, i, j)
        fx, fy = spring_term(rx, ry, inside[i], inside[j], lk, cp)
        force[i, 0] += fx
        force[i, 1] += fy
        if has_calls:
            key = calls[j]
            if not seen[i] or key < best[i]:
                seen[i] = True
                best[i] = key
                best_of[i] = j
    has_low = np.zeros(n, dtype=np.bool_)
    if has_calls:
        for i in range(n):
            has_low[i] = seen[i] and not inside[i] and best[i] < calls[i]
    world_force = np.empty((n, 2))
    driven = np.empty(n, dtype=np.bool_)
    xs = np.empty(n)
    ys = np.empty(n)
    speeds = np.empty(n)
    call_drift, contact_stop = cp.call_drift, cp.contact_stop
    with_drift = (has_calls and call_drift > 0.0) or has_extra or has_travel
    for i in range(n):
        c, s = cos[i], sin[i]
        fx, fy = force[i, 0], force[i, 1]
        if has_bend:
            fx = fx + bend[i, 0]
            fy = fy + bend[i, 1]
            force[i, 0], force[i, 1] = fx, fy
        world_force[i, 0] = c * fx - s * fy
        world_force[i, 1] = s * fx + c * fy
        dr = (inside[i] or flags[i]) if cp.beta else inside[i]
        driven[i] = dr
        if not dr:  # HOME (and LEAVE): towards the guide, the centre or the lowest call
            if has_calls and cp.call_guidance and has_low[i]:
                gx, gy = _rel(poses, cos, sin, i, best_of[i])
            else:
                ex = centre[0] - poses[i, 0]
                ey = centre[1] - poses[i, 1]
                gx = c * ex + s * ey
                gy = -s * ex + c * ey
            norm = np.hypot(gx, gy)
            if norm > 1e-9:
                q = cp.search_speed / norm
                hx, hy = gx * q, gy * q
            else:
                hx, hy = 0.0, 0.0
            xs[i], ys[i] = hx, hy
            speeds[i] = np.hypot(hx, hy)
            continue
        # the drift: call drift, then the extra drift, then the travel
        started = False
        dx, dy = 0.0, 0.0
        if has_calls and call_drift > 0.0:
            started = True
            if has_low[i]:
                rx, ry = _rel(poses, cos, sin, i, best_of[i])
                dist = np.hypot(rx, ry)
                if dist > 0.0:
                    q = call_drift / dist
                    dx, dy = rx * q, ry * q
        if has_extra:
            tx = c * extra[i, 0] + s * extra[i, 1]
            ty = -s * extra[i, 0] + c * extra[i, 1]
            if started:
                dx, dy = dx + tx, dy + ty
            else:
                dx, dy = tx, ty
            started = True
        if has_travel:
            tx = c * travel[i, 0] + s * travel[i, 1]
            ty = -s * travel[i, 0] + c * travel[i, 1]
            if started:
                dx, dy = dx + tx, dy + ty
            else:
                dx, dy = tx, ty
        vx = cp.gain * fx
        vy = cp.gain * fy
        if contact_stop > 0.0 and with_drift and not cp.contact_stop_drift:
            # the springs only: a drift may still push through a contact
            vx, vy = without_contacts(vx, vy, ir[i], cp.dirs, contact_stop)
        if with_drift:
            vx = vx + dx
            vy = vy + dy
        if contact_stop > 0.0 and (cp.contact_stop_drift or not with_drift):
            vx, vy = without_contacts(vx, vy, ir[i], cp.dirs, contact_stop)
        speed = np.hypot(vx, vy)
        if speed > cp.speed_max:
            cap = cp.speed_max / speed
            vx = vx * cap
            vy = vy * cap
            speed = np.hypot(vx, vy)
        # (else cap = 1.0: vx * 1.0 == vx, and the speed is the same)
        xs[i], ys[i] = vx, vy
        speeds[i] = speed
    return force, world_force, driven, xs, ys, speeds
