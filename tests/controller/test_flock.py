"""Motion controller: springs, search, drive, on cases worked by hand."""

import numpy as np
import pytest

from swarm_mj.controller import (
    FOLLOW,
    HOME,
    LEAVE,
    WAIT,
    DriveParams,
    FlockController,
    MotionParams,
    Sensing,
)
from swarm_mj.controller.bending import chain_triples

ANGLES = np.radians([18, 54, 90, 144, -144, -90, -54, -18])
DRIVE = DriveParams(wheel_radius=0.015, axle_track=0.09, max_wheel_speed=13.0, turn_gain=3.0,
                    deadband=0.004)


def params(**kw) -> MotionParams:
    base = dict(springs="gamma", search="alpha", k_att=1.0, L_att=0.2, k_rep=0.5, L_rep=0.6,
                gain=2.0, speed_max=0.15, search_speed=0.1, follow_distance=0.02,
                wait_time=3.0, control_period=0.1, ir_range=0.05, ir_angles=ANGLES,
                robot_radius=0.054, drive=DRIVE)
    base.update(kw)
    return MotionParams(**base)


def sensing(poses, edges, linked, inside, ir=None, requests=None, flags=None):
    n = len(poses)
    return Sensing(
        poses=np.asarray(poses, float), edges=np.asarray(edges, np.int64).reshape(-1, 2),
        linked=np.asarray(linked, bool), in_structure=np.asarray(inside, bool),
        ir=np.full((n, 8), 0.05) if ir is None else ir,
        requests=np.zeros(n, bool) if requests is None else requests,
        flags=np.zeros(n, bool) if flags is None else flags,
        centre=np.asarray(poses, float)[:, :2].mean(axis=0),
    )


def test_linked_pair_beyond_free_length_attracts_and_closer_repels():
    p = params()
    fc = FlockController(p, 2)
    _, f = fc.step(sensing([[0, 0, 0], [0.3, 0, 0]], [[0, 1]], [True], [True, True]))
    assert f[0, 0] == pytest.approx(1.0 * (0.3 - 0.2)) and f[1, 0] == pytest.approx(-0.1)
    _, f = fc.step(sensing([[0, 0, 0], [0.1, 0, 0]], [[0, 1]], [True], [True, True]))
    assert f[0, 0] < 0 < f[1, 0]


def test_unlinked_structure_robots_repel_and_gamma_ignores_free_robots():
    p = params()
    _, f = FlockController(p, 2).step(
        sensing([[0, 0, 0], [0.3, 0, 0]], [[0, 1]], [False], [True, True]))
    assert f[0, 0] == pytest.approx(0.5 * (0.3 - 0.6))
    _, f = FlockController(p, 2).step(
        sensing([[0, 0, 0], [0.3, 0, 0]], [[0, 1]], [False], [True, False]))
    assert np.all(f == 0)
    _, f = FlockController(params(springs="delta", search="beta"), 2).step(
        sensing([[0, 0, 0], [0.3, 0, 0]], [[0, 1]], [False], [True, False],
                flags=np.array([True, True])))
    assert f[0, 0] == pytest.approx(-0.15) and f[1, 0] == pytest.approx(0.15)


def _driven_wheels(rel, p=None):
    """Wheels (2,) of robot 0 (in the structure, yaw 0) linked to robot 1 at ``rel``:
    its command is gain x k_att x (d - L_att) along ``rel`` (gain 2, k_att 1, L 0.2)."""
    p = params() if p is None else p
    poses = [[0.0, 0.0, 0.0], [rel[0], rel[1], 0.0]]
    wheels, _ = FlockController(p, 2).step(sensing(poses, [[0, 1]], [True], [True, True]))
    return wheels[0]


def test_drive_forward_backward_turn_saturation_and_deadband():
    """r = 0.015 m, half axle 0.045 m, turn gain 3 /s, 13 rad/s at most, deadband
    0.004 m/s: 0.1 m/s ahead is 0.1 / r on both wheels; behind, backwards without a
    turn; to the left, a turn of 3 x pi/2 rad/s (wheels -+ 0.045 x 4.71 / 0.015 =
    14.1 rad/s, scaled down together to 13); 0.002 m/s: no motion."""
    np.testing.assert_allclose(_driven_wheels((0.25, 0.0)), [0.1 / 0.015] * 2)
    np.testing.assert_allclose(_driven_wheels((-0.25, 0.0)), [-0.1 / 0.015] * 2)
    left = _driven_wheels((0.0, 0.25))
    np.testing.assert_allclose(left, [-13.0, 13.0], rtol=1e-12)
    assert np.all(_driven_wheels((0.201, 0.0)) == 0.0)
    # over the speed cap (0.15 m/s): 0.4 m/s ahead drives at 0.15
    np.testing.assert_allclose(_driven_wheels((0.4, 0.0)), [0.15 / 0.015] * 2)


def test_undamped_robots_follow_spring_commands_below_the_deadband():
    # two linked robots of the structure 1 mm beyond the free length: a command of
    # gain * k_att * 0.001 = 0.002 m/s, below the 0.004 m/s deadband (motion.unfold)
    s = sensing([[0, 0, 0], [0.201, 0, 0]], [[0, 1]], [True], [True, True],
                flags=np.array([True, True]))
    p = params(springs="delta", search="beta")
    still, _ = FlockController(p, 2).step(s)
    assert np.all(still == 0)
    s.undamped = np.array([True, False])
    wheels, _ = FlockController(p, 2).step(s)
    assert wheels[0, 0] == pytest.approx(0.002 / 0.015) and wheels[0, 0] == wheels[0, 1]
    assert np.all(wheels[1] == 0)


def test_isolated_free_robot_heads_for_the_centre():
    p = params()
    fc = FlockController(p, 3)
    poses = [[0, 0, np.pi / 2], [1, 0, 0], [1, 0.1, 0]]  # robot 0 faces +y, centre at +x
    wheels, _ = fc.step(sensing(poses, np.zeros((0, 2)), [], [False, True, True]))
    assert wheels[0, 0] > wheels[0, 1]  # turns right, towards the centre
    assert fc.mode[0] == HOME


def test_alpha_follows_an_obstacle_then_waits_on_a_request():
    p = params()
    fc = FlockController(p, 2)
    ir = np.full((2, 8), 0.05)
    ir[0, 0] = ir[0, 7] = 0.01  # front sensors see something
    s = sensing([[0, 0, 0], [1, 0, 0]], np.zeros((0, 2)), [], [False, True], ir=ir)
    wheels, _ = fc.step(s)
    assert fc.mode[0] == FOLLOW and wheels[0, 1] > 0 > wheels[0, 0]  # turns left in place
    s.requests = np.array([True, False])
    wheels, _ = fc.step(s)
    assert fc.mode[0] == WAIT and np.all(wheels[0] == 0)
    s.requests = np.array([False, False])
    for _ in range(int(round(p.wait_time / p.control_period))):
        fc.step(s)
    assert fc.mode[0] == FOLLOW


def test_follow_timeout_leaves_then_homes_again():
    p = params(follow_timeout=1.0)
    fc = FlockController(p, 2)
    ir = np.full((2, 8), 0.05)
    ir[0, 5] = 0.02  # an obstacle on the right: follow it
    s = sensing([[0, 0, 0], [1, 0, 0]], np.zeros((0, 2)), [], [False, True], ir=ir)
    fc.mode[0] = FOLLOW
    for _ in range(11):  # 1 s of following without a request (+1 tick for rounding)
        fc.step(s)
    assert fc.mode[0] == LEAVE
    for _ in range(int(round(p.leave_time / p.control_period)) + 1):
        fc.step(s)
    assert fc.mode[0] == HOME


def test_call_drift_pulls_a_free_robot_towards_the_lowest_call():
    p = params(springs="delta", search="beta", call_drift=0.05, k_rep=0.0)
    s = sensing([[0, 0, 0], [0.3, 0, 0], [-0.3, 0, 0]], [[0, 1], [0, 2]], [False, False],
                [False, False, False], flags=np.array([True, True, True]))
    s.calls = np.array([3, 2, 1])
    wheels, _ = FlockController(p, 3).step(s)
    assert wheels[0, 0] < 0 and wheels[0, 1] < 0  # backs towards robot 2 (call 1), behind it


def test_decisions_ignore_robots_outside_the_connections():
    p = params(springs="delta", search="beta")
    rng = np.random.default_rng(0)
    n = 12
    poses = np.column_stack([rng.uniform(0, 1, (n, 2)), rng.uniform(-np.pi, np.pi, n)])
    edges = np.array([[0, 1], [0, 2], [1, 2], [3, 4], [5, 6]])
    inside = np.array([True] * 3 + [False] * 9)
    base = sensing(poses, edges, [True, False, True, False, False], inside)
    moved = poses.copy()
    moved[3:, :2] += rng.uniform(-5, 5, (n - 3, 2))
    other = sensing(moved, edges, [True, False, True, False, False], inside)
    for s in (base, other):
        s.centre = np.array([0.5, 0.5])  # the camera's flock direction is given, not derived
    w1, _ = FlockController(p, n).step(base)
    w2, _ = FlockController(p, n).step(other)
    assert np.array_equal(w1[:3], w2[:3])


def _force_on_0(x, p, inside=(True, True), linked=False, flags=(True, True)):
    """The spring force (2,) on robot 0 at the origin from robot 1 at (x, 0), world frame
    (= robot frame: yaw 0)."""
    poses = [[0.0, 0.0, 0.0], [x, 0.0, 0.0]]
    _, f = FlockController(p, 2).step(sensing(poses, [[0, 1]], [linked], list(inside),
                                              flags=np.array(flags)))
    return f[0]


def test_cutoff_band_fades_non_link_springs_to_zero_at_the_cutoff():
    """With a band, a repulsion spring is continuous at D; a link's spring is not faded."""
    p = params(springs="delta", search="beta", cutoff=0.4, cutoff_band=0.1)
    for x, fade in ((0.25, 1.0), (0.35, 0.5), (0.45, 0.0)):
        assert _force_on_0(x, p)[0] == pytest.approx(fade * p.k_rep * (x - p.L_rep))
    assert abs(_force_on_0(0.3999, p)[0]) < 2e-3 * abs(p.k_rep * (0.3999 - p.L_rep))
    for x in (0.25, 0.35, 0.45):
        assert _force_on_0(x, p, linked=True)[0] == pytest.approx(p.k_att * (x - p.L_att))


def test_structure_ignores_free_robots_but_free_robots_keep_away():
    p = params(springs="delta", search="beta", structure_ignores_free=True)
    assert np.all(_force_on_0(0.2, p, inside=(True, False)) == 0.0)
    # the free robot 0 is pushed away from robot 1 of the structure (-x)
    assert _force_on_0(0.2, p, inside=(False, True))[0] == pytest.approx(
        p.k_rep * (0.2 - p.L_rep))
    # structure pairs: as before
    assert _force_on_0(0.2, p)[0] == pytest.approx(p.k_rep * (0.2 - p.L_rep))


def test_structure_repulsion_only_pushes_unlinked_structure_pairs_and_never_pulls():
    p = params(springs="delta", search="beta", structure_repulsion_only=True)
    assert _force_on_0(0.3, p)[0] == pytest.approx(p.k_rep * (0.3 - p.L_rep))  # < L_rep
    assert np.all(_force_on_0(0.7, p) == 0.0)  # beyond L_rep: no pull
    assert _force_on_0(0.7, p, linked=True)[0] == pytest.approx(p.k_att * (0.7 - p.L_att))
    # a free robot's delta spring still pulls it towards L_rep
    assert _force_on_0(0.7, p, inside=(False, True))[0] == pytest.approx(
        p.k_rep * (0.7 - p.L_rep))


def test_call_guidance_homes_towards_the_lowest_call():
    """A free robot facing +x with the centre ahead (+x) and its connection with the lower
    call behind it (-x): with call guidance it turns round (in place, at the search turn
    rate, left or right), without it it drives ahead."""
    poses = [[0.0, 0.0, 0.0], [-0.3, 0.0, 0.0], [5.0, 0.0, 0.0]]
    s = sensing(poses, [[0, 1]], [False], [False, True, True])
    s.centre = np.array([5.0, 0.0])
    s.calls = np.array([4, 1, 0])
    ahead, _ = FlockController(params(), 3).step(s)
    assert ahead[0, 0] == pytest.approx(ahead[0, 1]) and ahead[0, 0] > 0
    back, _ = FlockController(params(call_guidance=True), 3).step(s)
    turn = 0.1 / 0.054  # search speed on the rim, rad/s
    v = 0.1 * np.cos(np.pi)  # heading error pi: no reversing for HOME
    np.testing.assert_allclose(sorted(back[0]), sorted([(v - turn * 0.045) / 0.015,
                                                        (v + turn * 0.045) / 0.015]))


def test_bending_pulls_an_inner_robot_to_its_partners_midpoint_and_sums_to_zero():
    links = np.array([[0, 1, 0], [1, 2, 0], [1, 3, 1], [3, 4, 1]])
    assert chain_triples(links).tolist() == [[1, 0, 2], [3, 1, 4]]  # 1 is not inside port 1
    p = params(k_bend=0.5)
    fc = FlockController(p, 3)
    s = sensing([[0, 0, 0], [0.1, 0.1, 0], [0.2, 0, 0]], np.zeros((0, 2)), [], [True] * 3)
    s.bend = chain_triples(links[:2])
    _, force = fc.step(s)
    np.testing.assert_allclose(force[1], [0.0, -0.05])  # 0.5 x (midpoint - itself)
    np.testing.assert_allclose(force[[0, 2]], [[0.0, 0.025], [0.0, 0.025]])  # reactions
    np.testing.assert_allclose(force.sum(axis=0), 0.0, atol=1e-15)  # no self-propulsion


#: Angles (51,) of a chain of 51 robots on an arc (links 0.178 m, radius 1.3 m: a
#: 151-robot creature's curled body), rad.
ARC_RADIUS = 1.3
ARC_ANGLES = np.arange(51) * 0.178 / ARC_RADIUS


def _arc_forces(reaction: bool) -> np.ndarray:
    """(51, 2) bend forces on the chain on the arc (:data:`ARC_ANGLES`), k_bend = 2."""
    n = len(ARC_ANGLES)
    poses = np.column_stack([ARC_RADIUS * np.cos(ARC_ANGLES), ARC_RADIUS * np.sin(ARC_ANGLES),
                             np.zeros(n)])
    s = sensing(poses, np.zeros((0, 2)), [], [True] * n)
    s.bend = chain_triples(np.array([(i, i + 1, 0) for i in range(n - 1)]))
    s.bend_reaction = reaction
    _, force = FlockController(params(k_bend=2.0), n).step(s)
    return force


def test_bending_with_reaction_cancels_inside_an_even_arc_and_without_it_straightens_it():
    with_reaction, without = _arc_forces(True), _arc_forces(False)
    inner = np.linalg.norm(with_reaction[3:-3], axis=1)
    one_sided = np.linalg.norm(without[1:-1], axis=1)
    # the midpoint is 0.178^2 / 1.3 = 0.0244 m off every inner robot: k_bend / 2 x 2 x that
    np.testing.assert_allclose(one_sided, 0.0244, rtol=0.01)
    assert inner.max() < 0.01 * one_sided.min()  # cancels to ~1 %: the arc stays curled
    np.testing.assert_allclose(without[[0, -1]], 0.0)  # the chain's ends take no reaction
    # every inner robot drives towards the arc's centre (poses' yaw 0: robot frame = world)
    inward = -np.column_stack([np.cos(ARC_ANGLES), np.sin(ARC_ANGLES)])[1:-1]
    np.testing.assert_allclose(np.sum(without[1:-1] * inward, axis=1), one_sided, rtol=1e-3)
    np.testing.assert_allclose(with_reaction.sum(axis=0), 0.0, atol=1e-12)
