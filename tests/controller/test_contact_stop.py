"""``motion.contact_stop``: springs do not push a robot into what its IR sensors touch."""

import numpy as np
import pytest

from swarm_mj.controller import FlockController
from swarm_mj.controller import motion_kernels as mk
from tests.controller.test_flock import ANGLES, params, sensing

DIRS = np.stack([np.cos(ANGLES), np.sin(ANGLES)], axis=1)


def without_contacts(vel, ir, p):
    """The contact stop of each command (M, 2) with its IR row (M, 8), by the kernel's
    ``py_func`` (the compiled function is the flock's, tested through FlockController)."""
    return np.array([mk.without_contacts.py_func(v[0], v[1], r, DIRS, p.contact_stop)
                     for v, r in zip(vel, ir, strict=True)])


def test_the_component_into_a_touching_sensor_is_removed_and_the_rest_kept():
    p = params(contact_stop=0.015)
    ir = np.full((3, 8), 0.05)
    ir[0, 0] = 0.005  # sensor at +18 deg touches something
    ir[2, 0] = 0.03  # seen, but not touching
    vel = np.array([[0.1, 0.02], [0.1, 0.02], [0.1, 0.02]])
    out = without_contacts(vel, ir, p)
    n = np.array([np.cos(ANGLES[0]), np.sin(ANGLES[0])])
    assert out[0] @ n == pytest.approx(0.0, abs=1e-12)  # no push towards the contact
    assert out[0] == pytest.approx(vel[0] - (vel[0] @ n) * n)  # the tangential part stays
    assert out[1] == pytest.approx(vel[1]) and out[2] == pytest.approx(vel[2])
    away = without_contacts(np.array([[-0.1, 0.0]]), ir[:1], p)  # moving away: untouched
    assert away == pytest.approx(np.array([[-0.1, 0.0]]))


def test_a_robot_pushed_into_a_wall_stops_with_contact_stop_and_not_without():
    # robot 0, facing +x, is pushed towards +x by robot 1's repulsion; its front sensors
    # touch a wall
    poses = [[0.0, 0.0, 0.0], [-0.2, 0.0, 0.0]]
    ir = np.full((2, 8), 0.05)
    ir[0, 0] = ir[0, 7] = 0.002
    for stop, moving in ((0.0, True), (0.015, False)):
        p = params(springs="delta", search="beta", contact_stop=stop)
        wheels, _ = FlockController(p, 2).step(sensing(
            poses, [[0, 1]], [False], [True, True], ir=ir, flags=np.array([True, True])))
        assert (np.abs(wheels[0]).max() > 0.0) == moving


def test_two_contacts_ahead_stop_the_robot_and_a_command_away_is_kept():
    p = params(contact_stop=0.015)
    ir = np.full((3, 8), 0.05)
    ir[:, 0] = ir[:, 7] = 0.002  # both front sensors (+-18 deg) touch a wall
    out = without_contacts(np.array([[0.1, 0.0], [-0.05, 0.1], [0.1, 0.1]]), ir, p)
    assert out[0] == pytest.approx([0.0, 0.0])  # straight into the wall: nothing left
    assert out[1] == pytest.approx([-0.05, 0.1])  # along and away from it: unchanged
    # half into it: only the part along the +18 deg sensor's edge is left
    n = np.array([np.cos(ANGLES[0]), np.sin(ANGLES[0])])
    assert out[2] == pytest.approx(np.array([0.1, 0.1]) - (np.array([0.1, 0.1]) @ n) * n)


def test_with_contact_stop_drift_off_a_call_drift_still_pushes_through_a_contact():
    # robot 0 is free, flagged, touching robot 1 (in the structure, a recruiter) ahead;
    # the call drift pulls it towards 1, the repulsion pushes it away
    poses = [[0.0, 0.0, 0.0], [0.12, 0.0, 0.0]]
    ir = np.full((2, 8), 0.05)
    ir[0, 0] = ir[0, 7] = 0.005
    forward = {}
    for keep in (True, False):
        p = params(springs="delta", search="beta", call_drift=0.1, contact_stop=0.015,
                   contact_stop_drift=keep, k_rep=0.05)
        s = sensing(poses, [[0, 1]], [False], [False, True], ir=ir,
                    flags=np.array([True, True]))
        s.calls = np.array([3, 0])
        wheels, _ = FlockController(p, 2).step(s)
        forward[keep] = wheels[0].mean()
    assert forward[True] == pytest.approx(0.0, abs=1e-9)  # held at the contact
    assert forward[False] > 0.0  # the drift pushes on
