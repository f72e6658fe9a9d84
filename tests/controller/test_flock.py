"""Motion controller: springs, search, drive; the fast path equals the per-robot reference."""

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
    robot_step,
    robot_view,
)
from swarm_mj.controller.bending import chain_triples
from swarm_mj.controller.drive import unicycle_to_wheels, velocity_to_unicycle
from swarm_mj.controller.flock import directed_edges, spring_terms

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


def test_drive_forward_backward_turn_and_deadband():
    v, w = velocity_to_unicycle(np.array([[0.1, 0.0], [-0.1, 0.0], [0.0, 0.1], [0.001, 0]]),
                                DRIVE)
    assert v[0] == pytest.approx(0.1) and w[0] == 0
    assert v[1] == pytest.approx(-0.1) and w[1] == pytest.approx(0)  # backwards, no turn
    assert w[2] == pytest.approx(3.0 * np.pi / 2) and v[2] == pytest.approx(0, abs=1e-12)
    assert v[3] == 0 and w[3] == 0
    wheels = unicycle_to_wheels(np.array([0.1, 1.0]), np.array([0.0, 0.0]), DRIVE)
    assert wheels[0] == pytest.approx([0.1 / 0.015] * 2)
    assert np.abs(wheels[1]).max() == pytest.approx(13.0)  # saturated, ratio kept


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


@pytest.mark.parametrize(
    "extra",
    [dict(springs="gamma", search="alpha"), dict(springs="delta", search="beta"),
     dict(springs="delta", search="beta", call_drift=0.05),
     dict(springs="gamma", search="alpha", call_guidance=True, follow_timeout=1.0),
     dict(springs="delta", search="beta", cutoff=0.5, cutoff_band=0.1,
          structure_ignores_free=True, structure_repulsion_only=True, k_bend=0.6),
     dict(springs="delta", search="beta", call_drift=0.05, contact_stop=0.02),
     dict(springs="delta", search="beta", call_drift=0.05, contact_stop=0.02,
          contact_stop_drift=False),
     dict(springs="delta", search="beta", structure_repulsion_only=True),
     dict(springs="delta", search="beta", k_bend=2.0, contact_stop=0.02, undamped=True),
     dict(springs="delta", search="beta", k_bend=2.0, undamped=True, no_reaction=True)],
)
def test_fast_path_equals_per_robot_reference_on_random_scenes(extra):
    rng = np.random.default_rng(3)
    extra = dict(extra)
    undamped = extra.pop("undamped", False)
    no_reaction = extra.pop("no_reaction", False)
    p = params(**extra)
    uses_calls = p.call_drift > 0 or p.call_guidance
    for _ in range(20):
        n = int(rng.integers(2, 30))
        poses = np.column_stack([rng.uniform(0, 1, (n, 2)), rng.uniform(-np.pi, np.pi, n)])
        pairs = np.array([(i, j) for i in range(n) for j in range(i + 1, n)
                          if rng.random() < 0.2], dtype=np.int64).reshape(-1, 2)
        s = sensing(poses, pairs, rng.random(len(pairs)) < 0.5, rng.random(n) < 0.5,
                    ir=np.where(rng.random((n, 8)) < 0.3, rng.uniform(0, 0.05, (n, 8)), 0.05),
                    requests=rng.random(n) < 0.2, flags=rng.random(n) < 0.5)
        if uses_calls:
            s.calls = rng.integers(0, 5, n)
        if p.k_bend > 0:
            chain = rng.permutation(n)
            links = np.array([(a, b, 0) for a, b in zip(chain[:-1], chain[1:], strict=True)])
            s.bend = chain_triples(links)
            s.bend_reaction = not no_reaction
        if undamped:
            s.undamped = rng.random(n) < 0.5
        fc = FlockController(p, n)
        fc.mode = rng.integers(0, 4, n).astype(np.int8)
        fc.timer = rng.uniform(0, 5, n)
        fc.patience = rng.uniform(0, 2, n)
        modes, timers, patience = fc.mode.copy(), fc.timer.copy(), fc.patience.copy()
        wheels, _ = fc.step(s)
        owner, other, eidx = directed_edges(s.edges, n)
        for i in range(n):
            w, _, m, t, pa = robot_step(robot_view(s, i, owner, other, eidx), int(modes[i]),
                                        float(timers[i]), p, float(patience[i]))
            np.testing.assert_allclose(w, wheels[i], rtol=1e-12, atol=1e-12)
            assert m == fc.mode[i]
            assert t == pytest.approx(fc.timer[i]) and pa == pytest.approx(fc.patience[i])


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


def test_cutoff_band_fades_non_link_springs_to_zero_at_the_cutoff():
    """With a band, a repulsion spring is continuous at D; a link's spring is not faded."""
    p = params(springs="delta", search="beta", cutoff=0.4, cutoff_band=0.1)
    rel = np.array([[0.25, 0.0], [0.35, 0.0], [0.3999, 0.0], [0.45, 0.0]])
    yes, no = np.ones(4, bool), np.zeros(4, bool)
    rep = spring_terms(rel, yes, yes, no, p)[:, 0]
    full = p.k_rep * (rel[:, 0] - p.L_rep)
    assert rep[0] == pytest.approx(full[0])  # outside the band: the paper's spring
    assert rep[1] == pytest.approx(0.5 * full[1])  # half way through the band
    assert abs(rep[2]) < 2e-3 * abs(full[2]) and rep[3] == 0.0
    att = spring_terms(rel, yes, yes, yes, p)[:, 0]
    np.testing.assert_allclose(att, p.k_att * (rel[:, 0] - p.L_att))


def test_structure_ignores_free_robots_but_free_robots_keep_away():
    p = params(springs="delta", search="beta", structure_ignores_free=True)
    rel = np.array([[0.2, 0.0]])
    on_structure = spring_terms(rel, np.array([True]), np.array([False]), np.array([False]), p)
    on_free = spring_terms(-rel, np.array([False]), np.array([True]), np.array([False]), p)
    assert np.all(on_structure == 0.0)
    assert on_free[0, 0] == pytest.approx(-p.k_rep * (0.2 - p.L_rep))  # pushed away (+x)
    inside = spring_terms(rel, np.array([True]), np.array([True]), np.array([False]), p)
    assert inside[0, 0] == pytest.approx(p.k_rep * (0.2 - p.L_rep))  # structure pairs: as before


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
