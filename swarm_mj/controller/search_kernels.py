"""The motion controller's second stage, compiled (numba, ``cache=True``, no ``fastmath``):
the heading errors (:func:`heading_errors`), the search state machine, the unicycle
commands and the wheel speeds of every robot (:func:`wheels_and_search`), from the velocity
commands of the first stage (:mod:`swarm_mj.controller.motion_kernels`).

Per robot, :func:`wheels_and_search` calls :func:`search_step`, :func:`unicycle` and
:func:`wheel_speeds`: plain scalar functions whose ``.py_func`` is the same code run by
Python, readable and steppable (the tests call them on cases worked by hand). The
parameters travel as a record, :class:`~swarm_mj.controller.motion_records.SearchParams`.
A kernel calls only functions of its own file (numba's cache does not see a change in
another file's function that a cached kernel compiled in).
"""

from __future__ import annotations

import numba
import numpy as np

from swarm_mj.controller.motion_records import FOLLOW, HOME, LEAVE, WAIT


@numba.njit(cache=True, inline="always")
def _clip(x, lo, hi):
    """``x`` clipped to ``[lo, hi]`` (NaN stays NaN)."""
    if x < lo:
        x = lo
    if x > hi:
        x = hi
    return x


@numba.njit(cache=True, inline="always")
def search_step(md, tm, pt, req, front_seen, right_seen, driven, sp):
    """One robot's search state machine: ``(mode, timer, patience)`` this tick from last
    tick's ``md`` (HOME, FOLLOW, WAIT, LEAVE), ``tm`` and ``pt`` (s), whether a link
    request reached it (``req``), whether its front or right-side sensors see something,
    and whether it is under its springs (``driven``: HOME, timers 0). ``sp``: a
    :class:`~swarm_mj.controller.motion_records.SearchParams`.

    alpha: a request makes it WAIT (timer 0); after ``wait_time`` it FOLLOWs. HOME with
    something ahead: FOLLOW. In FOLLOW the timer counts the time the obstacle has been out
    of sight (``lost_time``: HOME) and the patience the time followed since the last
    request (``follow_timeout`` > 0: LEAVE for ``leave_time``, then HOME)."""
    tm = tm + sp.dt
    if sp.alpha and req:
        md = WAIT
        tm = 0.0
    wait_over = md == WAIT and tm >= sp.wait_time
    if wait_over:
        md = FOLLOW
    start_follow = md == HOME and front_seen
    if start_follow:
        md = FOLLOW
    if md == FOLLOW and (front_seen or right_seen or start_follow or wait_over):
        tm = 0.0
    if md == FOLLOW and tm >= sp.lost_time:
        md = HOME
    pt = pt + sp.dt if (md == FOLLOW and not req) else 0.0
    if sp.follow_timeout > 0.0 and md == FOLLOW and pt >= sp.follow_timeout:
        md = LEAVE
        tm = 0.0
        pt = 0.0
    if md == LEAVE and tm >= sp.leave_time:
        md = HOME
    if driven:
        md = HOME
        tm = 0.0
        pt = 0.0
    return md, tm, pt


@numba.njit(cache=True, inline="always")
def unicycle(md, driven, undamped, err, back, along, speed, front_seen, right_seen,
             right_dist, sp):
    """One robot's forward speed (m/s) and yaw rate (rad/s) in mode ``md``.

    Under its springs, in HOME or in LEAVE it drives along its velocity command (its
    ``speed`` m/s, heading error ``err`` rad, ``along = cos(err)``, ``back``: backwards)
    at ``turn_gain * err`` rad/s, unless slower than the deadband (none for a driven
    ``undamped`` robot); a free robot's turn is capped at the search turn rate. FOLLOW:
    something ahead, turn left in place; on the right (``right_dist`` m), keep
    ``follow_distance`` from it; lost, arc right. WAIT: stand still."""
    if driven or md == HOME or md == LEAVE:
        db = 0.0 if (driven and undamped) else sp.deadband
        if speed >= db:
            v = -speed * along if back else speed * along
            w = sp.turn_gain * err
        else:
            v, w = 0.0, 0.0
        if not driven:
            w = _clip(w, -sp.turn, sp.turn)
    elif md == FOLLOW:
        if front_seen:
            v, w = 0.0, sp.turn
        elif right_seen:
            v = sp.search_speed
            w = _clip(sp.follow_gain * (sp.follow_distance - right_dist), -sp.turn, sp.turn)
        else:
            v, w = 0.5 * sp.search_speed, -0.5 * sp.turn
    else:
        v, w = 0.0, 0.0
    return v, w


@numba.njit(cache=True, inline="always")
def wheel_speeds(v, w, sp):
    """Forward speed ``v`` (m/s) and yaw rate ``w`` (rad/s) to the wheel speeds (left,
    right), rad/s, scaled down together to ``max_wheel_speed`` (the ratio kept)."""
    left = (v - w * sp.half_axle) / sp.wheel_radius
    right = (v + w * sp.half_axle) / sp.wheel_radius
    peak = max(abs(left), abs(right))
    scale = sp.max_wheel_speed / peak if peak > sp.max_wheel_speed else 1.0
    return left * scale, right * scale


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
    front_cols, right_cols, ir_range = sp.front_cols, sp.right_cols, sp.ir_range
    for i in range(n):
        front_seen = False
        for c in front_cols:
            if ir[i, c] < ir_range:
                front_seen = True
        right_dist = np.inf
        for c in right_cols:
            if ir[i, c] < right_dist:
                right_dist = ir[i, c]
        right_seen = right_dist < ir_range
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
