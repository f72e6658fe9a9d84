"""motion.closing_make_way: robots between two closing partners make way (cases by hand)."""

import numpy as np

from swarm_mj.controller import (
    DriveParams,
    FlockController,
    MotionParams,
    Sensing,
)
from swarm_mj.controller.closing_motion import closing_partners, make_way
from swarm_mj.growth import OPEN, load_genome
from swarm_mj.growth.ports import CLOSED

ANGLES = np.radians([18, 54, 90, 144, -144, -90, -54, -18])


def params(**kw) -> MotionParams:
    base = dict(springs="delta", search="beta", k_att=1.0, L_att=0.2, k_rep=0.5, L_rep=0.6,
                gain=2.0, speed_max=0.15, search_speed=0.1, follow_distance=0.02,
                wait_time=3.0, control_period=0.1, ir_range=0.05, ir_angles=ANGLES,
                robot_radius=0.054, drive=DriveParams(0.015, 0.09, 13.0, 3.0, 0.004))
    base.update(kw)
    return MotionParams(**base)


def sensing(poses, edges, linked, inside, flags):
    n = len(poses)
    return Sensing(poses=poses, edges=edges, linked=linked, in_structure=inside,
                   ir=np.full((n, 8), 0.05), requests=np.zeros(n, bool), flags=flags,
                   centre=poses[:, :2].mean(axis=0))


def ring_state(n=6, xn=4):
    """A ring genome's state: agents 0..xn-1 in the structure, the seed's C_in and the
    tip's C_out open (tip c_g = xn - 1), the rest free."""
    genome = load_genome("ring", {"xN": xn})
    p = genome.n_ports
    inside = np.arange(n) < xn
    grad = np.full((n, p), -1, dtype=np.int32)
    grad[:xn, 0] = np.arange(xn)
    grad[xn - 1, 1] = xn - 1
    in_state = np.full((n, p), CLOSED, dtype=np.int8)
    out_state = np.full((n, p), CLOSED, dtype=np.int8)
    in_state[0, 1] = OPEN
    out_state[xn - 1, 1] = OPEN
    return genome, inside, grad, in_state, out_state


def test_partners_respect_the_condition_and_the_structure():
    genome, inside, grad, in_state, out_state = ring_state()
    assert closing_partners(genome, inside, grad, in_state, out_state).tolist() == [[3, 0]]
    grad[3, 1] = 2  # the condition (peer == xN - 1) refuses it
    assert len(closing_partners(genome, inside, grad, in_state, out_state)) == 0
    grad[3, 1] = 3
    inside[3] = False  # a free robot's ports do not count
    assert len(closing_partners(genome, inside, grad, in_state, out_state)) == 0


def test_a_robot_between_the_partners_steps_off_their_line():
    pos = np.array([[0.0, 0.0], [0.1, 0.02], [0.2, 0.0], [0.1, -0.3]])
    edges = np.array([[0, 1], [1, 2], [0, 3], [2, 3], [1, 3]])
    v = make_way(pos, edges, np.array([[2, 0]]), 0.2)
    np.testing.assert_allclose(v[1], [0.0, 0.2])  # away from the line, at the speed
    assert not v[[0, 2, 3]].any()  # the partners, and a robot outside the circle: still
    # on the line: to the left of a -> b (from 2 to 0, i.e. -x: left is -y)
    pos[1] = [0.1, 0.0]
    np.testing.assert_allclose(make_way(pos, edges, np.array([[2, 0]]), 0.2)[1], [0.0, -0.2])
    # a robot that sees only one of them does nothing
    assert not make_way(pos, edges[[0, 2, 3, 4]], np.array([[2, 0]]), 0.2)[1].any()


def test_two_pairs_add_up_and_the_sum_is_capped():
    """Robot 1 at the origin between partners (0, 2) on the x axis and (3, 4) on the y
    axis, a little off both lines: it drifts (+1, +1) x speed / sqrt(2) (the sum of two
    unit steps, capped at the speed); with one pair, a unit step at the speed."""
    pos = np.array([[-0.1, 0.01], [0.0, 0.0], [0.1, 0.01], [0.01, -0.1], [0.01, 0.1]])
    pos[1] = [0.0, 0.0]
    pos[[0, 2], 1] = -0.01  # the line 0-2 runs below robot 1: away is +y
    pos[[3, 4], 0] = -0.01  # the line 3-4 runs left of it: away is +x
    edges = np.array([[0, 1], [1, 2], [1, 3], [1, 4]])
    v = make_way(pos, edges, np.array([[0, 2], [3, 4]]), 0.2)
    np.testing.assert_allclose(v[1], [0.2 / np.sqrt(2)] * 2, rtol=1e-12)
    v = make_way(pos, edges, np.array([[0, 2]]), 0.2)
    np.testing.assert_allclose(v[1], [0.0, 0.2], atol=1e-15)
    assert not make_way(pos, edges, np.array([[0, 2]]), 0.0).any()


def test_the_drift_moves_only_its_robot():
    rng = np.random.default_rng(8)
    p = params(call_drift=0.05)
    n = 12
    poses = np.column_stack([rng.uniform(0, 1, (n, 2)), rng.uniform(-np.pi, np.pi, n)])
    edges = np.array([(i, j) for i in range(n) for j in range(i + 1, n)
                      if rng.random() < 0.3], dtype=np.int64)
    s = sensing(poses, edges, rng.random(len(edges)) < 0.5, rng.random(n) < 0.5,
                flags=np.ones(n, bool))
    s.calls = rng.integers(0, 5, n)
    still, _ = FlockController(p, n).step(s)
    s.drift = np.zeros((n, 2))
    s.drift[3] = [0.1, 0.0]
    moved, _ = FlockController(p, n).step(s)
    assert not np.array_equal(moved[3], still[3])
    assert np.array_equal(np.delete(moved, 3, 0), np.delete(still, 3, 0))


