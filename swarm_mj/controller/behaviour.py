"""Springs and search into wheel speeds, for M robots at once: :func:`behaviour`, the step
both paths of the motion controller end with (:mod:`swarm_mj.controller.flock`, the fast
path, and :mod:`swarm_mj.controller.one_robot`, the reference).

A robot under its springs (:func:`~swarm_mj.controller.springs.spring_driven`) turns its
summed force (and drifts) into a velocity command, capped, without what pushes into a
contact (``motion.contact_stop``, :mod:`swarm_mj.controller.contact_stop`); a free robot
runs the search state machine (HOME, FOLLOW, WAIT, LEAVE; described in
:mod:`swarm_mj.controller.flock`) on its IR ranges and the link requests that reach it.
"""

from __future__ import annotations

import numpy as np

from swarm_mj.controller.contact_stop import without_contacts
from swarm_mj.controller.drive import unicycle_to_wheels, velocity_to_unicycle
from swarm_mj.controller.motion_records import FOLLOW, HOME, LEAVE, WAIT, MotionParams


def behaviour(
    force: np.ndarray,
    driven: np.ndarray,
    ir: np.ndarray,
    requests: np.ndarray,
    centre_dir: np.ndarray,
    mode: np.ndarray,
    timer: np.ndarray,
    p: MotionParams,
    drift: np.ndarray | None = None,
    patience: np.ndarray | None = None,
    guide_dir: np.ndarray | None = None,
    undamped: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Turn springs and search into wheel speeds, for M robots at once.

    Args:
        force: (M, 2) summed spring force, robot frame.
        driven: (M,) bool, moves under springs (see :func:`spring_driven`).
        ir: (M, 8) IR ranges, m.
        requests: (M,) bool, a link request arrived this tick.
        centre_dir: (M, 2) direction to the flock centre, robot frame.
        mode, timer: (M,) the search state and its timer (s), from the last tick.
        drift: (M, 2) call drift velocity, robot frame, m/s, or None.
        patience: (M,) s spent following since the last request (None = zeros).
        guide_dir: (M, 2) where HOME and LEAVE head, robot frame (None = ``centre_dir``).
        undamped: (M,) bool, robots whose spring commands ignore the drive's deadband
            (``motion.unfold``; None = none).

    Returns:
        ``(wheels (M, 2) rad/s, mode (M,), timer (M,), patience (M,))`` for the next tick.
    """
    if patience is None:
        patience = np.zeros(len(mode))
    if guide_dir is None:
        guide_dir = centre_dir
    dt = p.control_period
    # reductions over the few sensor columns, column by column (numpy's reductions along
    # a short last axis are slow): the same booleans and minima
    front_seen = np.zeros(len(ir), dtype=bool)
    for col in np.flatnonzero(p.front):
        front_seen |= ir[:, col] < p.ir_range
    right_dist = np.full(len(ir), np.inf)
    for col in np.flatnonzero(p.right):
        right_dist = np.minimum(right_dist, ir[:, col])
    right_seen = right_dist < p.ir_range

    # search state machine, for robots that are not spring driven
    new_mode = mode.copy()
    new_timer = timer + dt
    if p.search == "alpha":  # (else no robot starts to wait: the two passes change nothing)
        to_wait = requests
        new_mode = np.where(to_wait, WAIT, new_mode)
        new_timer = np.where(to_wait, 0.0, new_timer)
    wait_over = (new_mode == WAIT) & (new_timer >= p.wait_time)
    new_mode = np.where(wait_over, FOLLOW, new_mode)
    start_follow = (new_mode == HOME) & front_seen
    new_mode = np.where(start_follow, FOLLOW, new_mode)
    # timer in FOLLOW counts the time the obstacle has been out of sight
    in_contact = front_seen | right_seen
    new_timer = np.where((new_mode == FOLLOW) & (in_contact | start_follow | wait_over), 0.0,
                         new_timer)
    lost = (new_mode == FOLLOW) & (new_timer >= p.lost_time)
    new_mode = np.where(lost, HOME, new_mode)
    # patience: time spent following since the last request; out of it -> LEAVE
    new_patience = np.where((new_mode == FOLLOW) & ~requests, patience + dt, 0.0)
    if p.follow_timeout > 0.0:  # (else nobody is impatient: the passes change nothing)
        impatient = (new_mode == FOLLOW) & (new_patience >= p.follow_timeout)
        new_mode = np.where(impatient, LEAVE, new_mode)
        new_timer = np.where(impatient, 0.0, new_timer)
        new_patience = np.where(impatient, 0.0, new_patience)
    left = (new_mode == LEAVE) & (new_timer >= p.leave_time)
    new_mode = np.where(left, HOME, new_mode)
    new_mode = np.where(driven, HOME, new_mode)
    new_timer = np.where(driven, 0.0, new_timer)
    new_patience = np.where(driven, 0.0, new_patience)

    # springs (+ drift) -> velocity command, capped
    vel = p.gain * force if drift is None else p.gain * force + drift
    if p.contact_stop > 0.0:
        if p.contact_stop_drift or drift is None:
            vel = without_contacts(vel, ir, p)
        else:  # the springs only: a drift may still push through a contact
            vel = without_contacts(p.gain * force, ir, p) + drift
    speed = np.hypot(vel[:, 0], vel[:, 1])
    cap = np.where(speed > p.speed_max, p.speed_max / np.maximum(speed, 1e-300), 1.0)
    # motion.unfold: no deadband for the ``undamped`` robots
    deadband = None if undamped is None else np.where(undamped, 0.0, p.drive.deadband)
    v_spring, w_spring = velocity_to_unicycle(vel * cap[:, None], p.drive, reverse=True,
                                              deadband=deadband)

    # HOME and LEAVE: forward towards the guide (the centre, or the lowest call)
    norm = np.hypot(guide_dir[:, 0], guide_dir[:, 1])
    home_vel = guide_dir * (p.search_speed / np.maximum(norm, 1e-12))[:, None]
    home_vel = np.where((norm > 1e-9)[:, None], home_vel, 0.0)
    v_home, w_home = velocity_to_unicycle(home_vel, p.drive, reverse=False)
    w_home = np.clip(w_home, -p.search_turn_rate, p.search_turn_rate)

    # FOLLOW: obstacle ahead -> turn left; on the right -> keep the distance; lost -> arc right
    turn = p.search_turn_rate
    w_track = np.clip(p.follow_gain * (p.follow_distance - right_dist), -turn, turn)
    v_follow = np.where(front_seen, 0.0, np.where(right_seen, p.search_speed,
                                                   0.5 * p.search_speed))
    w_follow = np.where(front_seen, turn, np.where(right_seen, w_track, -0.5 * turn))

    homing = (new_mode == HOME) | (new_mode == LEAVE)
    following = new_mode == FOLLOW
    # np.select([driven, homing, following], ..., 0.0): the first that holds
    v = np.where(driven, v_spring, np.where(homing, v_home, np.where(following, v_follow, 0.0)))
    w = np.where(driven, w_spring, np.where(homing, w_home, np.where(following, w_follow, 0.0)))
    wheels = unicycle_to_wheels(v, w, p.drive)
    return wheels, new_mode.astype(np.int8), new_timer, new_patience
