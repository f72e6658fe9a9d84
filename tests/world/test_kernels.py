"""The compiled kernels of ``world/kernels.py`` against the numpy paths they replace: the
same bits (``tobytes``, so even the sign of a zero), on random scenes, robots touching or
overlapping, rays parallel to the walls, static boxes and cylinders, far-apart robots."""

from __future__ import annotations

import numpy as np
import pytest

from swarm_mj.world import World, WorldConfig, kernels, raycast
from swarm_mj.world.ir_sites import ir_site_frames, pose_sites_z
from swarm_mj.world.object_specs import check_item

R = 0.054  # robot radius
REACH = R + 1e-3


def _bodies(centres, yaw):
    """xpos (N, 3), xmat (N, 9), xquat (N, 4) of bodies at ``centres`` turned by ``yaw``
    about z, as MuJoCo would pose them (quaternion (cos, 0, 0, sin) of the half angle)."""
    n = len(centres)
    c, s = np.cos(yaw / 2), np.sin(yaw / 2)
    xquat = np.zeros((n, 4))
    xquat[:, 0], xquat[:, 3] = c, s
    xmat = np.zeros((n, 9))
    xmat[:, 0] = xmat[:, 4] = 1 - 2 * s * s
    xmat[:, 1], xmat[:, 3] = -2 * c * s, 2 * c * s
    xmat[:, 8] = 1.0
    xpos = np.column_stack([centres, np.full(n, 0.03)])
    return xpos, xmat, xquat


def _both(centres, yaw, max_range=0.1, rects=None, circles=None, xquat=None):
    """(kernel readings, org, dirs), (numpy readings, org, dirs) of one scene."""
    xpos, xmat, xq = _bodies(centres, yaw)
    xquat = xq if xquat is None else xquat
    sp, sq = ir_site_frames()
    rects = np.zeros((0, 4)) if rects is None else np.asarray(rects, dtype=float)
    circles = np.zeros((0, 3)) if circles is None else np.asarray(circles, dtype=float)
    n, s = len(centres), len(sp)
    ids = np.arange(n, dtype=np.int64)
    org, dirs, out = np.empty((n, s, 2)), np.empty((n, s, 2)), np.empty((n, s))
    assert kernels.sense(xpos, xmat, xquat, ids, xpos, ids, sp, sq, R, max_range, REACH,
                         rects, circles, org, dirs, out)
    org_r, dirs_r = pose_sites_z(xpos, xmat, xquat, sp, sq)
    ref = raycast.cast(org_r, dirs_r, xpos[:, :2], R, max_range, rects, circles,
                       reach=REACH)
    return (out, org, dirs), (ref, org_r, dirs_r)


def _same(a, b):
    assert a.shape == b.shape and a.tobytes() == b.tobytes()


WALLS = [[0.5, -0.55, 0.55, 0.55], [-0.55, -0.55, -0.5, 0.55],
         [-0.55, 0.5, 0.55, 0.55], [-0.55, -0.55, 0.55, -0.5]]
BOXES = [[0.1, -0.2, 0.2, -0.05], [-0.3, 0.1, -0.25, 0.15]]
CYLS = [[0.2, 0.25, 0.06], [-0.2, -0.3, 0.03]]


@pytest.mark.parametrize("seed", range(6))
def test_sense_equals_the_numpy_cast_on_random_scenes(seed):
    rng = np.random.default_rng(seed)
    n = [2, 30, 120, 300, 500, 700][seed]
    centres = rng.uniform(-0.5, 0.5, (n, 2))
    yaw = rng.uniform(-4, 4, n)
    if seed % 2:  # every third robot's yaw a multiple of pi/2: rays along the axes
        yaw[::3] = rng.integers(-4, 5, len(yaw[::3])) * (np.pi / 2)
    (a, org, dirs), (b, org_r, dirs_r) = _both(centres, yaw, 0.1, WALLS + BOXES, CYLS)
    _same(org, org_r)
    _same(dirs, dirs_r)
    _same(a, b)
    assert np.sum(a < 0.1) > n  # many rays hit something


def test_sense_equals_the_numpy_cast_when_robots_touch_or_overlap():
    rng = np.random.default_rng(7)
    base = rng.uniform(-0.3, 0.3, (40, 2))
    ang = rng.uniform(-np.pi, np.pi, 40)
    gap = np.where(np.arange(40) % 3 == 0, 2 * R, rng.uniform(0.0, 2.5 * R, 40))
    gap[5] = 0.0  # two robots at the same centre
    other = base + gap[:, None] * np.column_stack([np.cos(ang), np.sin(ang)])
    centres = np.concatenate([base, other, [[0.5 - R, 0.0], [-0.5 + R, 0.2]]])  # at walls
    yaw = np.concatenate([rng.uniform(-4, 4, 80), [0.0, np.pi]])
    (a, *_), (b, *_) = _both(centres, yaw, 0.1, WALLS, CYLS)
    _same(a, b)
    assert np.any(a < 1e-3)


def test_sense_equals_the_numpy_cast_on_degenerate_frames():
    """Identity, half-turn and zero quaternions (rays of zero length: NaN directions,
    which see nothing)."""
    rng = np.random.default_rng(8)
    centres = rng.uniform(-0.4, 0.4, (60, 2))
    xquat = np.zeros((60, 4))
    xquat[0::3, 0] = 1.0
    xquat[1::3, 3] = 1.0  # xquat[2::3] = 0: every direction (0, 0)
    with np.errstate(invalid="ignore"):
        (a, *_), (b, *_) = _both(centres, np.zeros(60), 0.1, WALLS + BOXES, CYLS,
                                 xquat=xquat)
    _same(a, b)
    assert np.all(a[2::3] == 0.1) and np.any(a[0::3] < 0.1)


@pytest.mark.parametrize("spread", [1.0, 1e3, 1e9])
def test_sense_finds_the_pairs_of_the_kd_tree_at_any_spread(spread):
    """Clusters far apart: the grid's cells grow until at most 4 N + 64 of them."""
    rng = np.random.default_rng(9)
    clusters = rng.uniform(-spread, spread, (8, 2))
    centres = (clusters[:, None, :] + rng.uniform(-0.3, 0.3, (8, 25, 2))).reshape(-1, 2)
    (a, *_), (b, *_) = _both(centres, rng.uniform(-4, 4, 200), 0.1)
    _same(a, b)
    assert np.sum(a < 0.1) > 50


@pytest.mark.parametrize("n, side", [(2, 0.2), (300, 3.0), (1000, 1.0), (500, 1e4)])
def test_grid_finds_the_pairs_of_the_kd_tree(n, side):
    """The same pairs as ``cKDTree.query_pairs``; at side 1e4, 10 clusters of 1 m far apart
    (the cells grow)."""
    from scipy.spatial import cKDTree

    rng = np.random.default_rng(n)
    centres = rng.uniform(-0.5, 0.5, (n, 2)) * min(side, 1.0)
    if side > 100:
        centres += rng.uniform(-side / 2, side / 2, (10, 2))[np.arange(n) % 10]
    else:
        centres *= side / min(side, 1.0)
    cut = REACH + 0.1 + R
    tree = cKDTree(centres).query_pairs(cut, output_type="ndarray")
    tree = tree[np.argsort(tree[:, 0] * n + tree[:, 1])]
    grid = kernels.grid_pairs(centres, cut)
    assert np.array_equal(grid, tree.astype(np.int64).reshape(-1, 2))
    assert len(grid) >= n // 4


def test_sense_small_and_refused_scenes():
    for n in (0, 1):
        (a, *_), (b, *_) = _both(np.zeros((n, 2)), np.zeros(n), 0.1, WALLS)
        _same(a, b)
    xpos, xmat, xquat = _bodies(np.array([[0.0, 0.0], [np.nan, 0.0]]), np.zeros(2))
    sp, sq = ir_site_frames()
    ids = np.arange(2, dtype=np.int64)
    out = np.empty((2, 8))
    assert not kernels.sense(xpos, xmat, xquat, ids, xpos, ids, sp, sq, R, 0.1, REACH,
                             np.zeros((0, 4)), np.zeros((0, 3)), np.empty((2, 8, 2)),
                             np.empty((2, 8, 2)), out)


def test_planar_kernels_equal_the_numpy_step():
    rng = np.random.default_rng(10)
    n, wmax, r, track = 500, 12.0, 0.016, 0.09
    w = rng.uniform(-20, 20, (n, 2))
    w[:5] = [[np.nan, 1.0], [1.0, np.inf], [-np.inf, -0.0], [0.0, -0.0], [12.0, -12.0]]
    v, ctrl = np.empty(n), np.zeros(3 * n)
    kernels.planar_wheels(w, wmax, r, track, v, ctrl)
    wc = np.minimum(np.maximum(w, -wmax), wmax)
    _same(v, r * (wc[:, 0] + wc[:, 1]) / 2)
    _same(ctrl[2::3], r * (wc[:, 1] - wc[:, 0]) / track)
    qpos = rng.uniform(-50, 50, 3 * n)
    kernels.planar_ctrl(v, qpos, ctrl)
    _same(ctrl[0::3], v * np.cos(qpos[2::3]))
    _same(ctrl[1::3], v * np.sin(qpos[2::3]))


def test_poses_kernel_wraps_the_yaw_as_numpy():
    rng = np.random.default_rng(12)
    yaw = np.concatenate([rng.uniform(-10, 10, 3000), rng.uniform(-1e6, 1e6, 300),
                          [np.pi, -np.pi, 3 * np.pi, 0.0, -0.0, 1e300, -1e-300, np.inf,
                           np.nan, np.nextafter(np.pi, 0), np.nextafter(-np.pi, 0)]])
    n = len(yaw)
    qpos = rng.normal(size=3 * n + 5)
    q = rng.permutation(3 * n + 5)[:3 * n].reshape(n, 3).astype(np.int64)
    qpos[q[:, 2]] = yaw
    out = np.empty((n, 3))
    with np.errstate(invalid="ignore"):
        kernels.poses(qpos, q, out)
        ref = qpos[q]
        ref[:, 2] = (ref[:, 2] + np.pi) % (2 * np.pi) - np.pi
    _same(out, ref)


OBSTACLES = ({"kind": "box", "pos": (0.2, -0.15), "size": (0.06, 0.1)},
             {"kind": "cylinder", "pos": (-0.2, 0.2), "radius": 0.07})


@pytest.mark.parametrize("fidelity, objects", [("planar", False), ("wheeled", False),
                                               ("planar", True)])
def test_world_with_kernels_equals_the_numpy_world(fidelity, objects):
    """Two worlds from one seed, the same wheel speeds (beyond the limits too), one on the
    kernels and one on the numpy paths: the same state and readings, tick after tick."""
    items = ()
    if objects:
        items = (check_item("t.toml", "objects.items[0]",
                            {"kind": "box", "pos": [0.0, -0.3], "size": [0.1, 0.06, 0.04],
                             "mass": 0.6, "yaw": 0.4}),)
    cfg = WorldConfig(n_robots=40, fidelity=fidelity, arena_size=(1.0, 1.0),
                      obstacles=OBSTACLES, objects=items, ir_range=0.08)
    a, b = World(cfg, np.random.default_rng(1)), World(cfg, np.random.default_rng(1))
    b.kernels = False
    assert getattr(a, "_packed", False) == (fidelity == "planar" and not objects)
    rng = np.random.default_rng(11)
    hits = 0
    for _ in range(12):
        speeds = rng.uniform(-1.5, 1.5, (40, 2)) * a.max_wheel_speed
        a.step(speeds)
        b.step(speeds)
        _same(a.data.qpos, b.data.qpos)
        _same(a.data.ctrl, b.data.ctrl)
        _same(a.poses, b.poses)
        ra, rb = a.ir_ranges(), b.ir_ranges()
        _same(ra, rb)
        hits += int(np.sum(ra < cfg.ir_range))
    assert hits > 100
