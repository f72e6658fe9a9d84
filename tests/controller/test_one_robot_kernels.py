"""One robot's kernels through their ``.py_func``, the readable form of the functions the
flock's kernels call (controller/motion_kernels.py, search_kernels.py), on cases worked by
hand: the spring term, the search state machine, the unicycle command and the wheel
speeds."""

import numpy as np
import pytest

from swarm_mj.controller import FOLLOW, HOME, LEAVE, WAIT
from swarm_mj.controller import motion_kernels as mk
from swarm_mj.controller import search_kernels as sk
from tests.controller.test_flock import params

spring_term = mk.spring_term.py_func
search_step = sk.search_step.py_func
unicycle = sk.unicycle.py_func
wheel_speeds = sk.wheel_speeds.py_func


def test_spring_term_by_hand():
    """k_att 1, L_att 0.2, k_rep 0.5, L_rep 0.6: a link 0.3 m ahead pulls 0.1; an unlinked
    structure pair 0.3 m apart pushes 0.5 x -0.3; gamma: nothing from a free robot, delta:
    the repulsion; a connection at the robot's own position: nothing."""
    gamma, _ = params().kernel_records()
    delta, _ = params(springs="delta").kernel_records()
    assert spring_term(0.3, 0.0, True, True, True, gamma) == pytest.approx((0.1, 0.0))
    assert spring_term(0.0, -0.3, True, True, False, gamma) == pytest.approx((0.0, 0.15))
    assert spring_term(0.3, 0.0, True, False, False, gamma) == (0.0, 0.0)
    assert spring_term(0.3, 0.0, False, True, True, delta) == pytest.approx((-0.15, 0.0))
    fx, fy = spring_term(0.3, 0.4, True, True, True, gamma)  # d = 0.5: 0.3 along (0.6, 0.8)
    assert (fx, fy) == pytest.approx((0.18, 0.24))
    assert spring_term(0.0, 0.0, True, True, True, gamma) == (0.0, 0.0)


def test_search_step_by_hand():
    """control period 0.1 s, wait 3 s, lost 4 s, follow timeout 20 s, leave 3 s."""
    _, alpha = params().kernel_records()
    _, beta = params(search="beta").kernel_records()
    # HOME, something ahead: FOLLOW, timer 0, patience one period
    assert search_step(HOME, 1.0, 0.0, False, True, False, False, alpha) == (FOLLOW, 0.0, 0.1)
    # a request: alpha WAITs (timer 0, no patience), beta does not
    assert search_step(FOLLOW, 1.0, 5.0, True, False, False, False, alpha) == (WAIT, 0.0, 0.0)
    md, tm, pt = search_step(FOLLOW, 1.0, 5.0, True, False, False, False, beta)
    assert (md, pt) == (FOLLOW, 0.0) and tm == pytest.approx(1.1)
    # the wait is over: FOLLOW from timer 0
    assert search_step(WAIT, 2.9, 0.0, False, False, False, False, alpha)[:2] == (FOLLOW, 0.0)
    # followed out of sight for lost_time: HOME
    assert search_step(FOLLOW, 3.9, 1.0, False, False, False, False, alpha)[0] == HOME
    # out of patience: LEAVE, then HOME after leave_time
    assert search_step(FOLLOW, 0.0, 19.9, False, False, True, False, alpha) == (LEAVE, 0.0, 0.0)
    assert search_step(LEAVE, 2.9, 0.0, False, False, False, False, alpha)[0] == HOME
    # under the springs: HOME, timers 0, whatever it saw
    assert search_step(FOLLOW, 1.0, 5.0, False, True, True, True, alpha) == (HOME, 0.0, 0.0)


def test_unicycle_and_wheel_speeds_by_hand():
    """turn gain 3 /s, deadband 0.004 m/s, search speed 0.1 m/s, turn rate 0.1 / 0.054
    rad/s, follow gain 40, follow distance 0.02 m; r 0.015 m, half axle 0.045 m, 13 rad/s."""
    _, sp = params().kernel_records()
    turn = 0.1 / 0.054
    args = dict(front_seen=False, right_seen=False, right_dist=np.inf)
    # driven, 0.1 m/s at 0.2 rad: cos(0.2) x 0.1 forward, 0.6 rad/s
    v, w = unicycle(HOME, True, False, 0.2, False, np.cos(0.2), 0.1, **args, sp=sp)
    assert (v, w) == pytest.approx((0.1 * np.cos(0.2), 0.6))
    v, w = unicycle(HOME, True, False, 0.2, True, np.cos(0.2), 0.1, **args, sp=sp)
    assert v == pytest.approx(-0.1 * np.cos(0.2))  # backwards
    assert unicycle(HOME, True, False, 0.2, False, 1.0, 0.003, **args, sp=sp) == (0.0, 0.0)
    v, _ = unicycle(HOME, True, True, 0.0, False, 1.0, 0.003, **args, sp=sp)  # undamped
    assert v == pytest.approx(0.003)
    # a free robot's HOME turn is capped at the search turn rate
    assert unicycle(HOME, False, False, 1.5, False, 0.0, 0.1, **args, sp=sp)[1] == turn
    # FOLLOW: ahead, turn left in place; on the right at 0.03 m, steer right 0.4 rad/s
    assert unicycle(FOLLOW, False, False, 0.0, False, 1.0, 0.1, True, False, np.inf,
                    sp) == (0.0, turn)
    v, w = unicycle(FOLLOW, False, False, 0.0, False, 1.0, 0.1, False, True, 0.03, sp)
    assert (v, w) == pytest.approx((0.1, -0.4))
    assert unicycle(FOLLOW, False, False, 0.0, False, 1.0, 0.1, **args, sp=sp) == (
        0.05, -0.5 * turn)
    assert unicycle(WAIT, False, False, 0.0, False, 1.0, 0.1, **args, sp=sp) == (0.0, 0.0)
    # wheels: (v -+ w 0.045) / 0.015, scaled together to 13 rad/s
    assert wheel_speeds(0.1, 0.0, sp) == pytest.approx((0.1 / 0.015, 0.1 / 0.015))
    assert wheel_speeds(0.0, 1.0, sp) == pytest.approx((-3.0, 3.0))
    left, right = wheel_speeds(0.3, 1.0, sp)  # 17 and 23 rad/s: scaled by 13 / 23
    assert (left, right) == pytest.approx((17.0 * 13.0 / 23.0, 13.0))
