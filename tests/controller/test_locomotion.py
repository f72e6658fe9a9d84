"""Locomotion: the heading relay (one hop per tick, over linked connections only, the lowest
hop then the lowest index), travel velocities in the motion controller, the push steering
(carrying an object), and locality; cases worked by hand."""

import numpy as np

from swarm_mj.controller import FlockController
from swarm_mj.controller.locomotion import (
    NO_HEADING,
    HeadingRelay,
    Locomotion,
    LocomotionParams,
    push_bearing,
    square_turns,
)
from tests.controller.test_flock import params, sensing


def test_the_lowest_hop_wins_then_the_lowest_index_and_turn_and_pivot_go_with_it():
    """Leaders 1 and 2 (bearings 0.1, 0.2; turns 0.3, -0.3; pivots their positions); each
    robot takes last tick's hop of a linked connection, one more. Robot 0, linked to both
    leaders, takes leader 1's (the lower index); robot 3, linked to robot 0 and to robot 4,
    takes robot 0's a tick later, robot 4 robot 3's."""
    relay = HeadingRelay(5)
    linked = np.array([[0, 1], [0, 2], [0, 3], [3, 4]])
    leaders = np.array([False, True, True, False, False])
    bearing = np.array([9.0, 0.1, 0.2, 9.0, 9.0])
    turn = np.array([9.0, 0.3, -0.3, 9.0, 9.0])
    pivot = np.arange(10.0).reshape(5, 2)
    hops = []
    for _ in range(4):
        relay.step(leaders, bearing, linked, turn, pivot)
        hops.append(relay.hop.tolist())
    no = NO_HEADING
    assert hops == [[no, 0, 0, no, no], [1, 0, 0, no, no], [1, 0, 0, 2, no], [1, 0, 0, 2, 3]]
    np.testing.assert_array_equal(relay.heading, [0.1, 0.1, 0.2, 0.1, 0.1])
    np.testing.assert_array_equal(relay.turn, [0.3, 0.3, -0.3, 0.3, 0.3])
    np.testing.assert_array_equal(relay.pivot, [[2.0, 3.0], [2.0, 3.0], [4.0, 5.0],
                                                [2.0, 3.0], [2.0, 3.0]])
    relay.step(np.zeros(5, dtype=bool), bearing, linked)  # the leaders lose the goal
    assert relay.hop.tolist() == [1, 2, 2, 2, 3]
    np.testing.assert_array_equal(relay.heading, [0.1, 0.1, 0.1, 0.1, 0.1])


def test_a_held_turn_adds_a_rotation_about_the_pivot_to_the_travel():
    relay = HeadingRelay(3)
    chain = np.array([[0, 1], [1, 2]])
    leaders = np.array([True, False, False])
    pos = np.array([[0.0, 0.0], [0.0, 0.3], [0.0, 0.6]])
    for _ in range(3):
        relay.step(leaders, np.zeros(3), chain, np.full(3, 0.1), pos)
    vel = relay.velocities(0.05, pos)
    # the heading's 0.05 m/s along x, plus 0.1 rad/s counter-clockwise about robot 0
    np.testing.assert_allclose(vel, [[0.05, 0.0], [0.02, 0.0], [-0.01, 0.0]], atol=1e-12)
    np.testing.assert_allclose(relay.velocities(0.05), [[0.05, 0.0]] * 3)  # no positions


def square_turn(rel, heading, gain):
    """The turn rate of a leader at the origin whose linked connections are at ``rel``."""
    k = len(rel)
    pos = np.concatenate([[[0.0, 0.0]], rel])
    linked = np.array([[0, j] for j in range(1, k + 1)], dtype=np.int64).reshape(-1, 2)
    who = np.r_[True, np.zeros(k, dtype=bool)]
    turns = square_turns(pos, who, np.full(k + 1, heading), linked, gain)
    assert np.all(turns[1:] == 0.0)
    return turns[0]


def test_square_turn_brings_the_line_through_the_linked_connections_level():
    """The line through a leader's linked connections tilted by a from the normal of its
    heading: the leader turns the structure by -gain * a, whatever the neighbours' order,
    and not at all with fewer than two of them."""
    heading = 0.4
    normal = heading + np.pi / 2
    for tilt in (-1.2, -0.3, 0.0, 0.25, 1.0):
        d = np.array([np.cos(normal + tilt), np.sin(normal + tilt)])
        rel = np.array([0.12 * d, -0.1 * d]) + [0.02, -0.01]
        assert np.isclose(square_turn(rel, heading, 0.2), -0.2 * tilt)
        assert np.isclose(square_turn(rel[::-1], heading, 0.2), -0.2 * tilt)
        assert np.isclose(square_turn(rel, heading + np.pi, 0.2), -0.2 * tilt)
    # a U folded symmetrically round the heading is level
    fold = np.array([[0.1, 0.11], [0.1, -0.11], [0.2, 0.2], [0.2, -0.2]])
    assert np.isclose(square_turn(fold, 0.0, 0.2), 0.0, atol=1e-12)
    assert square_turn(rel[:1], heading, 0.2) == 0.0 and square_turn(rel, heading, 0.0) == 0.0


def test_heading_travels_one_hop_per_tick_along_the_links_and_not_beyond_a_cut():
    relay = HeadingRelay(5)
    chain = np.array([[0, 1], [1, 2], [2, 3]])  # robot 4 is not linked to anyone
    leaders = np.array([True, False, False, False, False])
    bearing = np.full(5, 0.7)
    for tick in range(1, 5):
        relay.step(leaders, bearing, chain)
        held = relay.hop < NO_HEADING
        assert held.tolist() == [k <= tick - 1 for k in range(4)] + [False]
    assert relay.hop.tolist()[:4] == [0, 1, 2, 3]
    assert np.allclose(relay.heading[:4], 0.7)
    vel = relay.velocities(0.05)
    assert np.allclose(vel[:4], 0.05 * np.array([np.cos(0.7), np.sin(0.7)]))
    assert np.all(vel[4] == 0.0)
    relay.step(leaders, bearing, chain[:1])  # links 1-2 and 2-3 lose their connection
    assert relay.hop.tolist()[:4] == [0, 1, NO_HEADING, NO_HEADING]
    assert np.all(relay.velocities(0.05)[2:] == 0.0)  # cut off: no travel, springs only


def test_leaders_head_for_the_goal_only_once_it_is_lit_and_free_robots_never_travel():
    poses = np.array([[0.0, 0.0, 0.0], [0.2, 0.0, 0.0], [1.0, 1.0, 0.0]])
    loco = Locomotion(LocomotionParams(np.array([3.0, 4.0]), leader=1, speed=0.1), 3)
    roles, inside = np.array([1, 0, 1]), np.array([True, True, False])
    linked = np.array([[0, 1]])
    assert loco.step(poses, roles, inside, linked) is None
    loco.active = True
    v1 = loco.step(poses, roles, inside, linked)
    v2 = loco.step(poses, roles, inside, linked)
    assert np.allclose(v1[0], [0.06, 0.08]) and np.all(v1[1] == 0)  # robot 1: a hop later
    assert np.allclose(v2[1], [0.06, 0.08]) and np.all(v2[2] == 0)  # free leader: never


def test_travel_adds_to_the_spring_velocity_of_driven_robots_only():
    """Two linked robots of the structure at their free length (no spring force) and a
    free robot far away: a travel velocity (0.06, 0.08) m/s (world frame) is driven as
    it is (0.1 m/s, heading atan2(0.08, 0.06) for a robot facing that way: straight on;
    facing +x: turning left); the free robot's travel does not move it."""
    p = params(springs="delta", search="beta")
    heading = np.arctan2(0.08, 0.06)
    poses = [[0.0, 0.0, heading], [0.2, 0.0, 0.0], [3.0, 3.0, 0.0]]
    s = sensing(poses, [[0, 1]], [True], [True, True, False],
                flags=np.array([True, True, False]))
    s.travel = np.tile([0.06, 0.08], (3, 1))
    wheels, _ = FlockController(p, 3).step(s)
    np.testing.assert_allclose(wheels[0], [0.1 / 0.015] * 2, rtol=1e-12)
    assert wheels[1, 1] > wheels[1, 0]  # facing +x: turns left towards the travel
    s.travel = None
    still, _ = FlockController(p, 3).step(s)
    assert np.all(still[:2] == 0.0)  # at rest without it
    s.travel = np.tile([0.06, 0.08], (3, 1))
    s.travel[2] = [1.0, 0.0]
    free, _ = FlockController(p, 3).step(s)
    assert np.array_equal(free[2], still[2])


def test_travel_decisions_ignore_robots_outside_the_linked_connections():
    """Locality: moving robots that are not linked-connected to a group changes neither the
    group's heading nor its wheels (the goal bearing of a leader is its own sensing)."""
    p = params(springs="delta", search="beta")
    rng = np.random.default_rng(2)
    n = 10
    poses = np.column_stack([rng.uniform(0, 1, (n, 2)), rng.uniform(-np.pi, np.pi, n)])
    edges = np.array([[0, 1], [1, 2], [3, 4], [5, 6]])
    linked = np.array([True, True, True, False])
    inside = np.array([True, True, True, True, True] + [False] * 5)
    roles = np.array([1, 0, 0, 1, 0, 0, 0, 0, 0, 0])
    out = []
    for moved in (False, True):
        q = poses.copy()
        if moved:
            q[3:, :2] += rng.uniform(-3, 3, (n - 3, 2))
        loco = Locomotion(LocomotionParams(np.array([2.0, 0.0]), leader=1, speed=0.05), n)
        loco.active = True
        for _ in range(3):
            travel = loco.step(q, roles, inside, edges[linked])
        s = sensing(q, edges, linked, inside)
        s.centre, s.travel = np.array([0.5, 0.5]), travel
        out.append((travel[:3].copy(), FlockController(p, n).step(s)[0][:3]))
    assert np.array_equal(out[0][0], out[1][0]) and np.array_equal(out[0][1], out[1][1])


def push_params(carry, **kw):
    return LocomotionParams(np.array([3.0, 0.0]), leader=1, speed=0.05, steer="object",
                            object_radius=0.14, contact=0.21, carry=carry, **kw)


def pushing_as_others_move(prm, poses, roles, inside, edges, obj, rng, read):
    """``read(loco, travel)`` after 3 ticks of a ``Locomotion(prm)`` whose robot 0 pushes,
    on ``poses`` (N, 3), then on them with robots 3.. moved by up to 3 m (drawn from
    ``rng``): the two readings, for the locality tests."""
    n = len(poses)
    out = []
    for moved in (False, True):
        q = poses.copy()
        if moved:
            q[3:, :2] += rng.uniform(-3, 3, (n - 3, 2))
        loco = Locomotion(prm, n)
        loco.active = True
        loco.pushing[0] = True
        for _ in range(3):
            travel = loco.step(q, roles, inside, edges, obj)
        out.append(read(loco, travel))
    return out


def test_a_leader_carrying_the_object_beside_it_heads_straight_from_the_object_to_the_goal():
    """With ``carry``, a pushing leader whose object sits beside it in the fold (not on its
    line to the goal) keeps pushing and heads along the object-to-goal direction; without,
    it stops pushing and backs off behind the object, turning the structure sideways."""
    obj, goal = np.array([1.0, 0.5]), np.array([3.0, 0.0])
    u = (goal - obj) / np.hypot(*(goal - obj))
    perp = np.array([-u[1], u[0]])
    pos = np.array([obj - 0.05 * u - 0.3 * perp,     # beside the object, pushing
                    obj - 0.3 * u - 0.1 * perp,      # behind it, pushing, near
                    obj - 1.0 * u - 0.2 * perp,      # far behind it, pushing
                    obj - 0.05 * u - 0.3 * perp])    # beside it, not pushing
    was = np.array([True, True, True, False])
    off, push_off = push_bearing(pos, obj, goal, push_params(0.0), was)
    on, push_on = push_bearing(pos, obj, goal, push_params(0.45), was)
    straight = np.arctan2(u[1], u[0])
    assert not push_off[0] and abs(off[0] - straight) > np.radians(45)
    assert push_on.tolist() == [True, True, True, False]
    assert np.allclose(on[:2], straight)
    # farther than carry, and not pushing: the steering without carry
    assert on[2] == off[2] and on[3] == off[3] and not np.isclose(on[2], straight)
    # carry_turn: turned from u towards the aim beyond the object, by at most that much
    turned = LocomotionParams(**{**push_params(0.45).__dict__, "carry_turn": np.radians(10)})
    t, _ = push_bearing(pos, obj, goal, turned, was)
    assert np.isclose(t[0], straight + np.radians(10))  # the aim is 41 degrees to its left
    assert straight < t[1] < straight + np.radians(10) and t[1] == off[1]  # aim within 10
    # each leader decides from its own position and state: rows are independent
    for i in range(len(pos)):
        b, a = push_bearing(pos[i:i + 1], obj, goal, push_params(0.45), was[i:i + 1])
        assert b[0] == on[i] and a[0] == push_on[i]


def test_push_steering_ignores_robots_outside_the_linked_connections():
    """Locality with ``steer = "object"`` and ``carry``: moving robots that are not
    linked-connected to the pusher's group changes neither its headings nor its travel."""
    rng = np.random.default_rng(5)
    n = 8
    poses = np.column_stack([rng.uniform(0, 1, (n, 2)), rng.uniform(-np.pi, np.pi, n)])
    poses[0, :2] = [0.85, 0.2]  # the pusher, beside the object
    obj = np.array([[1.0, 0.45, 0.0]])
    edges = np.array([[0, 1], [1, 2], [3, 4], [5, 6]])
    inside = np.array([True] * 5 + [False] * 3)
    roles = np.array([1, 0, 0, 1, 0, 0, 0, 0])
    out = pushing_as_others_move(push_params(0.45), poses, roles, inside, edges, obj, rng,
                                 lambda loco, travel: (travel[:3].copy(),
                                                       loco.pushing[:3].copy()))
    assert np.array_equal(out[0][0], out[1][0]) and np.array_equal(out[0][1], out[1][1])
    assert out[0][1][0]  # the pusher carries the object


def test_approach_aims_ahead_on_the_line_to_the_goal_not_beyond_the_object():
    """With ``approach``, a pushing leader far behind the object and off its line to the goal
    aims ``approach`` ahead of its own foot on that line (it joins the line before it
    reaches the object); near the object, no farther than the aim beyond it."""
    obj, goal = np.array([1.0, 0.0]), np.array([3.0, 0.0])
    pos = np.array([[-0.5, -0.4], [0.9, -0.02], [-0.5, 0.4]])
    was = np.array([True, True, True])
    old, _ = push_bearing(pos, obj, goal, push_params(0.0), was)
    new, pushing = push_bearing(pos, obj, goal, push_params(0.0, approach=0.3), was)
    assert pushing.all()
    assert np.isclose(new[0], np.arctan2(0.4, 0.3)) and np.isclose(new[2], -new[0])
    assert np.isclose(old[0], np.arctan2(0.4, 1.8))  # the aim 0.3 m beyond the object
    # 0.1 m behind the object's centre: 0.3 m ahead on the line, 0.2 m beyond the centre
    assert np.isclose(new[1], np.arctan2(0.02, 0.3)) and np.isclose(old[1], np.arctan2(0.02, 0.4))
    # no farther than the aim beyond the object (lookahead 0.3 m)
    far, _ = push_bearing(pos, obj, goal, push_params(0.0, approach=5.0), was)
    np.testing.assert_allclose(far, old)


def test_square_turns_the_structure_from_the_pushers_own_view_only():
    """Locality with ``square``: the pusher's turn comes from its linked connections'
    positions; moving robots that are not linked-connected to its group changes neither
    the group's turn nor its travel, and a pusher whose body trails turns it level."""
    n = 8
    poses = np.zeros((n, 3))
    poses[:3, :2] = [[0.0, 0.0], [0.1, 0.2], [-0.1, -0.2]]  # the body trails on one side
    rng = np.random.default_rng(3)
    poses[3:, :2] = rng.uniform(-1, 1, (n - 3, 2))
    obj = np.array([[0.4, 0.0, 0.0]])
    edges = np.array([[0, 1], [0, 2], [3, 4], [5, 6]])
    inside = np.array([True] * 5 + [False] * 3)
    roles = np.array([1, 0, 0, 1, 0, 0, 0, 0])
    out = pushing_as_others_move(push_params(0.45, square=0.2, approach=0.3), poses, roles,
                                 inside, edges, obj, rng,
                                 lambda loco, travel: (travel[:3].copy(),
                                                       loco.relay.turn[:3].copy()))
    assert np.array_equal(out[0][0], out[1][0]) and np.array_equal(out[0][1], out[1][1])
    # the line 1-2 is 26.6 degrees clockwise of the normal of the heading (+x): the
    # structure turns counter-clockwise about the pusher, robot 1 (ahead) held back
    assert np.allclose(out[0][1], 0.2 * np.arctan2(0.1, 0.2))
    assert out[0][0][2, 0] > out[0][0][0, 0] > out[0][0][1, 0]
