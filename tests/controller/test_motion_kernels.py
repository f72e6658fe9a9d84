"""The compiled motion kernels (controller/motion_kernels.py) give exactly (bit for bit) what
the numpy path of ``FlockController`` gives: wheels, forces and the search state, over
several ticks, for every option the kernels cover, on random and degenerate scenes."""

import numpy as np
import pytest

from swarm_mj.controller import DriveParams, FlockController, MotionParams, Sensing
from swarm_mj.controller import motion_kernels as mk
from swarm_mj.controller.bending import chain_triples

ANGLES = np.radians([18, 54, 90, 144, -144, -90, -54, -18])
DRIVE = DriveParams(wheel_radius=0.015, axle_track=0.09, max_wheel_speed=13.0, turn_gain=3.0,
                    deadband=0.004)

OPTIONS = [
    dict(springs="gamma", search="alpha"),
    dict(springs="delta", search="beta"),
    dict(springs="delta", search="beta", call_drift=0.1),  # the paper scenarios' fig5
    dict(springs="gamma", search="alpha", call_guidance=True, follow_timeout=0.75,
         cutoff=0.5, cutoff_band=0.1),  # fig4
    dict(springs="delta", search="beta", cutoff=0.5, cutoff_band=0.1,
         structure_ignores_free=True, structure_repulsion_only=True, k_bend=0.6),
    dict(springs="delta", search="beta", structure_repulsion_only=True, call_drift=0.05,
         call_guidance=True),
    dict(springs="delta", search="beta", k_bend=2.0, undamped=True, drift=True, travel=True),
    dict(springs="gamma", search="alpha", call_drift=0.05, drift=True),
]


def params(**kw) -> MotionParams:
    base = dict(springs="gamma", search="alpha", k_att=1.0, L_att=0.2, k_rep=0.5, L_rep=0.6,
                gain=2.0, speed_max=0.15, search_speed=0.1, follow_distance=0.02,
                wait_time=0.375, control_period=0.125, ir_range=0.05, ir_angles=ANGLES,
                robot_radius=0.054, drive=DRIVE, lost_time=0.5, leave_time=0.375)
    base.update(kw)
    return MotionParams(**base)


def scene(rng, n, p, extra, degenerate=False):
    """A random Sensing of n robots: connections, links, IR contacts, requests, flags."""
    xy = rng.uniform(0, 1.2, (n, 2))
    if degenerate and n > 2:  # coincident robots, robots on the axes, zero yaws
        xy[1] = xy[0]
        xy[2] = xy[0] + [0.3, 0.0]
    yaw = rng.uniform(-np.pi, np.pi, n)
    if degenerate:
        yaw[: n // 2] = rng.choice([0.0, np.pi / 2, -np.pi, np.pi], n // 2)
    poses = np.column_stack([xy, yaw])
    pairs = np.array([(i, j) for i in range(n) for j in range(i + 1, n)
                      if rng.random() < 0.25], dtype=np.int64).reshape(-1, 2)
    ir = np.where(rng.random((n, 8)) < 0.25, rng.uniform(0, 0.05, (n, 8)), 0.05)
    s = Sensing(poses=poses, edges=pairs, linked=rng.random(len(pairs)) < 0.4,
                in_structure=rng.random(n) < 0.4, ir=ir, requests=rng.random(n) < 0.15,
                flags=rng.random(n) < 0.6, centre=xy.mean(axis=0))
    if p.call_drift > 0 or p.call_guidance:
        s.calls = rng.integers(0, 6, n)
    if p.k_bend > 0:
        chain = rng.permutation(n)
        links = np.array([(a, b, 0) for a, b in zip(chain[:-1], chain[1:], strict=True)])
        s.bend = chain_triples(links)
    if extra.get("undamped"):
        s.undamped = rng.random(n) < 0.5
    if extra.get("drift"):
        s.drift = np.where(rng.random((n, 1)) < 0.3, rng.normal(0, 0.05, (n, 2)), 0.0)
    if extra.get("travel"):
        s.travel = np.tile(rng.normal(0, 0.05, 2), (n, 1))
    return s


def assert_same_steps(p, n, scenes, rng):
    """Both paths from the same search state over the scenes: equal bit for bit. The
    timers start on multiples of the control period (exact in binary), so that they meet
    the thresholds exactly."""
    a, b = FlockController(p, n, compiled=True), FlockController(p, n, compiled=False)
    a.mode = rng.integers(0, 4, n).astype(np.int8)
    a.timer = rng.integers(0, 5, n) * p.control_period
    a.patience = rng.integers(0, 10, n) * p.control_period
    b.mode, b.timer, b.patience = a.mode.copy(), a.timer.copy(), a.patience.copy()
    for s in scenes:
        wa, fa = a.step(s)
        wb, fb = b.step(s)
        for x, y in ((wa, wb), (fa, fb), (a.mode, b.mode), (a.timer, b.timer),
                     (a.patience, b.patience)):
            assert x.dtype == y.dtype and x.shape == y.shape
            assert np.array_equal(x, y)
            assert np.array_equal(np.signbit(x), np.signbit(y))


@pytest.mark.parametrize("k", range(len(OPTIONS)))
def test_kernels_equal_the_numpy_path_on_random_scenes(k):
    extra = dict(OPTIONS[k])
    kw = {key: v for key, v in extra.items() if key not in ("undamped", "drift", "travel")}
    p = params(**kw)
    rng = np.random.default_rng(10 + k)
    for trial in range(12):
        n = int(rng.integers(1, 40))
        scenes = [scene(rng, n, p, extra, degenerate=trial % 3 == 0) for _ in range(6)]
        assert_same_steps(p, n, scenes, rng)


def test_kernels_equal_the_numpy_path_on_unsorted_and_empty_connections():
    p = params(springs="delta", search="beta", call_drift=0.1)
    rng = np.random.default_rng(5)
    n = 25
    s = scene(rng, n, p, {})
    shuffled = Sensing(**{**s.__dict__})
    order = rng.permutation(len(s.edges))
    shuffled.edges, shuffled.linked = s.edges[order][:, ::-1].copy(), s.linked[order]
    assert not mk.sorted_distinct(shuffled.edges, n) and mk.sorted_distinct(s.edges, n)
    empty = Sensing(**{**s.__dict__})
    empty.edges, empty.linked = np.zeros((0, 2), dtype=np.int64), np.zeros(0, dtype=bool)
    assert_same_steps(p, n, [s, shuffled, empty, s], rng)


def test_kernels_equal_the_numpy_path_on_fast_commands_and_at_the_thresholds():
    """Commands over the speed cap, at the deadband, exactly behind the robot, zero."""
    p = params(springs="delta", search="beta", gain=50.0, speed_max=0.15, call_drift=0.1)
    rng = np.random.default_rng(8)
    n = 30
    scenes = []
    for _ in range(4):
        s = scene(rng, n, p, {})
        s.flags[:] = True
        scenes.append(s)
    # one robot exactly behind another (angle +-pi), and robots with no connection
    s = scene(rng, n, p, {})
    s.poses[:4] = [[0.0, 0.0, 0.0], [-0.3, 0.0, 0.0], [0.5, 0.5, np.pi], [0.5, 0.5, 0.0]]
    s.edges = np.array([[0, 1], [2, 3]], dtype=np.int64)
    s.linked = np.array([True, False])
    scenes.append(s)
    assert_same_steps(p, n, scenes, rng)
    p_slow = params(springs="delta", search="beta", gain=0.004 / 0.12, speed_max=0.15)
    assert_same_steps(p_slow, n, scenes, rng)


def test_numpy_rules_of_the_helpers():
    """maximum/minimum: NaN wins, the second on a tie (-0.0 vs 0.0); clip keeps -0.0."""
    vals = [np.nan, -0.0, 0.0, 1.0, -1.0, np.inf, -np.inf, 1e-300]
    for a in vals:
        for b in vals:
            for f, g in ((mk._maximum, np.maximum), (mk._minimum, np.minimum)):
                want = g(np.array([a] * 9), np.array([b] * 9))[0]
                got = f(a, b)
                assert (np.isnan(want) and np.isnan(got)) or (
                    want == got and np.signbit(want) == np.signbit(got))
        for lo, hi in ((0.0, 1.0), (-1.0, -0.0), (-2.0, 2.0)):
            want = np.clip(np.array([a] * 9), lo, hi)[0]
            got = mk._clip(a, lo, hi)
            assert (np.isnan(want) and np.isnan(got)) or (
                want == got and np.signbit(want) == np.signbit(got))
