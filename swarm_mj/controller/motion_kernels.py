"""The motion controller's kernels (:meth:`FlockController.step
<swarm_mj.controller.flock.FlockController>`): springs, drifts, search and wheel speeds
of every robot, compiled (numba, ``cache=True``, no ``fastmath``). The behaviour is
described in :mod:`swarm_mj.controller.flock`.

One loop over the directed connections sums the springs per robot in (owner, neighbour)
order from 0.0; loops over the robots do the rest, each robot from its own row and its
connections' rows only. The transcendental functions (``atan2``, ``cos``, ``sin``) run
between the kernels, through :mod:`swarm_mj.fpmath` (the C library's values on every
CPU); ``np.hypot`` is the C library's ``hypot``.

Kernels (N robots, E connections, D = 2E directed rows):

- :func:`sorted_distinct`: whether the connections are sorted distinct rows ``i < j``:
  then the rows ``(j, i)``, ``(i, j)`` of each connection in turn visit every robot's
  neighbours in increasing order, the order of
  :func:`~swarm_mj.controller.springs.directed_edges`;
- :func:`commands`: spring forces, call drift and guidance, contact stop, and the velocity
  command of every robot: the capped spring velocity of a spring-driven robot, else its
  HOME velocity;
- :func:`heading_errors`: the heading errors of the drive (:mod:`swarm_mj.controller.drive`)
  from the commands' angles;
- :func:`wheels_and_search`: the search state machine, the unicycle commands and the wheel
  speeds.

Per robot or per connection, the kernels call the scalar functions of
:mod:`swarm_mj.controller.robot_kernels` (the spring term, the contact stop, the search
state machine, the unicycle command, the wheel speeds), whose ``.py_func`` is the readable
reference. The parameters travel as records,
:class:`~swarm_mj.controller.motion_records.SpringParams` and
:class:`~swarm_mj.controller.motion_records.SearchParams`, built once per controller
(``MotionParams.kernel_records``).
"""

from __future__ import annotations

import numba
import numpy as np

from swarm_mj.controller.robot_kernels import (
    search_step,
    spring_term,
    unicycle,
    wheel_speeds,
    without_contacts,
)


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


@numba.njit(cache=True)
def _rel(poses, cos, sin, i, j):
    """Robot ``j``'s position in robot ``i``'s frame (``cos``, ``sin`` (N,) of the yaws)."""
    dx = poses[j, 0] - poses[i, 0]
    dy = poses[j, 1] - poses[i, 1]
    c, s = cos[i], sin[i]
    return c * dx + s * dy, -s * dx + c * dy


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


@numba.njit(cache=True)
def heading_errors(angle, reverse):
    """The drive's heading errors (M,) rad and ``backwards`` (M,) bool from the command
    angles (M,) (``fpmath.arctan2(vy, vx)``); where ``reverse`` (M,) bool, a command behind
    the robot is followed backwards (the error to the reversed heading)."""
    m = angle.shape[0]
    err = np.empty(m)
    back = np.zeros(m, dtype=np.bool_)
    half_pi = 0.5 * np.pi
    for i in range(m):
        a = angle[i]
        if reverse[i] and abs(a) > half_pi:
            back[i] = True
            err[i] = a - np.copysign(np.pi, a)
        else:
            err[i] = a
    return err, back


@numba.njit(cache=True)
def wheels_and_search(driven, err, back, along, speeds, ir, requests, mode, timer, patience,
                      undamped, has_undamped, sp):
    """The search state machine (:func:`search_step`), the unicycle commands
    (:func:`unicycle`) and the wheel speeds (:func:`wheel_speeds`) of N robots.

    Args:
        driven: (N,) bool; ``err``, ``back``, ``along`` (= ``fpmath.cos(err)``), ``speeds``:
            (N,), of the spring command of a driven robot, else of its HOME command
            (:func:`commands`, :func:`heading_errors`).
        ir: (N, 8) m; requests: (N,) bool; mode (N,) int8, timer, patience (N,) s.
        undamped: (N,) bool (used with ``has_undamped``).
        sp: the :class:`~swarm_mj.controller.motion_records.SearchParams`.

    Returns:
        ``(wheels (N, 2) rad/s, mode (N,) int8, timer (N,), patience (N,))``.
    """
    n = driven.shape[0]
    wheels = np.empty((n, 2))
    new_mode = np.empty(n, dtype=np.int8)
    new_timer = np.empty(n)
    new_patience = np.empty(n)
    for i in range(n):
        front_seen = False
        for c in sp.front_cols:
            if ir[i, c] < sp.ir_range:
                front_seen = True
        right_dist = np.inf
        for c in sp.right_cols:
            if ir[i, c] < right_dist:
                right_dist = ir[i, c]
        right_seen = right_dist < sp.ir_range
        dr = driven[i]
        md, tm, pt = search_step(np.int64(mode[i]), timer[i], patience[i], requests[i],
                                 front_seen, right_seen, dr, sp)
        new_mode[i] = md
        new_timer[i] = tm
        new_patience[i] = pt
        v, w = unicycle(md, dr, has_undamped and undamped[i], err[i], back[i], along[i],
                        speeds[i], front_seen, right_seen, right_dist, sp)
        wheels[i, 0], wheels[i, 1] = wheel_speeds(v, w, sp)
    return wheels, new_mode, new_timer, new_patience
