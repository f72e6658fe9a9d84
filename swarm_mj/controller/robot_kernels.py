"""One robot's kernels of the motion controller (numba, ``cache=True``, no ``fastmath``):
the spring term of one connection (:func:`spring_term`), the contact stop of one command
(:func:`without_contacts`), the search state machine (:func:`search_step`), the unicycle
command (:func:`unicycle`) and the wheel speeds (:func:`wheel_speeds`). Plain scalar
functions that the flock's kernels (:mod:`swarm_mj.controller.motion_kernels`) call per
robot or per connection; each one's ``.py_func`` is the same code run by Python, readable
and steppable, and the tests call them on cases worked by hand. The parameters come as
the records :class:`~swarm_mj.controller.motion_records.SpringParams` and
:class:`~swarm_mj.controller.motion_records.SearchParams`.

``motion.contact_stop`` (:func:`without_contacts`): a robot squeezed against a wall or
another robot keeps commanding a push into the contact and rocks in place, so large flocks
never come to rest (docs/settling.md). With ``contact_stop`` > 0 the IR readings below it
are contacts, and the spring command loses what pushes into them, as a bumper would make
it.
"""

from __future__ import annotations

import numba
import numpy as np

from swarm_mj.controller.motion_records import FOLLOW, HOME, LEAVE, WAIT


@numba.njit(cache=True)
def _clip(x, lo, hi):
    """``x`` clipped to ``[lo, hi]`` (NaN stays NaN)."""
    if x < lo:
        x = lo
    if x > hi:
        x = hi
    return x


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
        k = k * _clip((cp.cutoff - d) / cp.cutoff_band, 0.0, 1.0)
    if d > 0.0:
        mag = k * (d - length) / d
    else:
        mag = 0.0
    return rx * mag, ry * mag


@numba.njit(cache=True)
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


@numba.njit(cache=True)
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


@numba.njit(cache=True)
def wheel_speeds(v, w, sp):
    """Forward speed ``v`` (m/s) and yaw rate ``w`` (rad/s) to the wheel speeds (left,
    right), rad/s, scaled down together to ``max_wheel_speed`` (the ratio kept)."""
    left = (v - w * sp.half_axle) / sp.wheel_radius
    right = (v + w * sp.half_axle) / sp.wheel_radius
    peak = max(abs(left), abs(right))
    scale = sp.max_wheel_speed / peak if peak > sp.max_wheel_speed else 1.0
    return left * scale, right * scale
