"""The compiled kernels of ``world/kernels.py`` on cases computed by hand and against outside
oracles (``scipy.spatial.cKDTree`` for the grid's pairs; MuJoCo's rangefinders for whole
scenes are in test_raycast.py and test_objects.py): robots touching or overlapping, rays
parallel to the walls, degenerate frames, far-apart robots, wheel limits and yaw wraps."""

from __future__ import annotations

import math

import numpy as np
import pytest

from swarm_mj.world import kernels
from swarm_mj.world.ir_sites import ir_site_frames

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


def _sense(centres, yaw, max_range=0.1, rects=None, circles=None, xquat=None):
    """The readings (N, 8), ray origins and directions (N, 8, 2) of one scene."""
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
    return out, org, dirs


WALLS = [[0.5, -0.55, 0.55, 0.55], [-0.55, -0.55, -0.5, 0.55],
         [-0.55, 0.5, 0.55, 0.55], [-0.55, -0.55, 0.55, -0.5]]
CYLS = [[0.2, 0.25, 0.06], [-0.2, -0.3, 0.03]]


def _facing(yaw_of_ray0):
    """The yaw that points ir0 (at +18 degrees) along ``yaw_of_ray0``."""
    _, dirs = _sense(np.zeros((1, 2)), np.zeros(1))[1:]  # ir0 of a robot at yaw 0
    return yaw_of_ray0 - float(np.arctan2(dirs[0, 0, 1], dirs[0, 0, 0]))


@pytest.mark.parametrize("gap", [0.0, 0.01, 0.03])
def test_sense_reads_the_gap_to_a_robot_ahead_and_inside_an_overlap(gap):
    """Robot 0's ir0 points along +x at robot 1 (centres 2R + gap apart): its ray meets
    robot 1's shell ``gap`` past its own rim. Overlapping robots (centres R apart): the
    ray starts inside robot 1 and reads the exit, 1.5 R along it."""
    yaw = _facing(0.0)
    out, org, _ = _sense(np.array([[0.0, 0.0], [2 * R + gap, 0.0]]), np.full(2, yaw))
    start = org[0, 0, 0]  # ir0's origin on robot 0's rim (about R)
    assert org[0, 0, 1] == pytest.approx(0.0, abs=1e-12)
    assert out[0, 0] == pytest.approx(2 * R + gap - R - start, abs=1e-12)
    assert out[1, 0] == 0.1  # robot 1's ir0 points away: nothing
    out, org, _ = _sense(np.array([[0.0, 0.0], [R, 0.0]]), np.full(2, yaw))
    assert out[0, 0] == pytest.approx(R + R - org[0, 0, 0], abs=1e-12)


def test_sense_against_walls_boxes_and_cylinders_by_hand():
    """One robot at the origin, ir0 along each axis: the reading is the distance from its
    origin to the wall's inner face (an axis-parallel ray: the slab test's zero
    direction); a cylinder ahead: its near side."""
    for heading, face in ((0.0, 0.5), (np.pi / 2, 0.5), (np.pi, 0.5), (-np.pi / 2, 0.5)):
        out, org, _ = _sense(np.zeros((1, 2)), np.array([_facing(heading)]), 0.6, WALLS)
        along = org[0, 0] @ np.array([np.cos(heading), np.sin(heading)])
        assert out[0, 0] == pytest.approx(face - along, abs=1e-9)
    out, org, _ = _sense(np.array([[0.2, 0.25 - 0.06 - R - 0.02]]),
                         np.array([_facing(np.pi / 2)]), 0.1, None, CYLS)
    assert out[0, 0] == pytest.approx(0.25 - 0.06 - org[0, 0, 1], abs=1e-9)


def test_sense_on_degenerate_frames():
    """Identity, half-turn and zero quaternions (rays of zero length: NaN directions,
    which see nothing)."""
    rng = np.random.default_rng(8)
    centres = rng.uniform(-0.4, 0.4, (60, 2))
    xquat = np.zeros((60, 4))
    xquat[0::3, 0] = 1.0
    xquat[1::3, 3] = 1.0  # xquat[2::3] = 0: every direction (0, 0)
    with np.errstate(invalid="ignore"):
        a, *_ = _sense(centres, np.zeros(60), 0.1, WALLS, CYLS, xquat=xquat)
    assert np.all(a[2::3] == 0.1) and np.any(a[0::3] < 0.1)
    assert np.all((a >= 0.0) & (a <= 0.1))


@pytest.mark.parametrize("spread", [1.0, 1e3, 1e9])
def test_sense_sees_the_same_neighbours_at_any_spread(spread):
    """Eight copies of one cluster far apart: the grid's cells grow, and every copy reads
    what the cluster alone reads."""
    rng = np.random.default_rng(9)
    cluster = rng.uniform(-0.3, 0.3, (25, 2))
    yaw = rng.uniform(-4, 4, 25)
    alone, *_ = _sense(cluster, yaw)
    offsets = np.arange(8)[:, None] * np.array([3.0 * spread, 0.0])
    centres = (offsets[:, None, :] + cluster).reshape(-1, 2)
    many, *_ = _sense(centres, np.tile(yaw, 8))
    np.testing.assert_allclose(many.reshape(8, 25, 8), np.broadcast_to(alone, (8, 25, 8)),
                               atol=1e-9 * max(spread, 1.0))
    assert np.sum(alone < 0.1) > 5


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
        a, *_ = _sense(np.zeros((n, 2)), np.zeros(n), 0.1)
        assert a.shape == (n, 8) and np.all(a == 0.1)
    xpos, xmat, xquat = _bodies(np.array([[0.0, 0.0], [np.nan, 0.0]]), np.zeros(2))
    sp, sq = ir_site_frames()
    ids = np.arange(2, dtype=np.int64)
    out = np.empty((2, 8))
    assert not kernels.sense(xpos, xmat, xquat, ids, xpos, ids, sp, sq, R, 0.1, REACH,
                             np.zeros((0, 4)), np.zeros((0, 3)), np.empty((2, 8, 2)),
                             np.empty((2, 8, 2)), out)


def test_planar_kernels_by_hand():
    """r = 0.016 m, track 0.09 m, limit 12 rad/s: v = r (wl + wr) / 2, omega = r (wr - wl)
    / track of the clipped speeds, into the actuators ``act`` (any order); NaN stays NaN;
    then v cos(yaw), v sin(yaw) at the joints ``q``."""
    r, track, wmax = 0.016, 0.09, 12.0
    w = np.array([[1.0, 3.0], [20.0, -20.0], [np.nan, 1.0], [-0.0, 0.0]])
    act = np.array([[9, 10, 11], [0, 1, 2], [3, 4, 5], [6, 7, 8]], dtype=np.int64)
    v, ctrl = np.empty(4), np.full(12, 7.0)
    kernels.planar_wheels(w, wmax, r, track, act, v, ctrl)
    assert v[0] == pytest.approx(0.032) and ctrl[11] == pytest.approx(0.016 * 2 / 0.09)
    assert v[1] == 0.0 and ctrl[2] == pytest.approx(-0.016 * 24 / 0.09)
    assert np.isnan(v[2]) and np.isnan(ctrl[5])
    assert v[3] == 0.0 and ctrl[8] == 0.0
    q = np.array([[0, 1, 2], [3, 4, 5], [6, 7, 8], [9, 10, 11]], dtype=np.int64)
    qpos = np.zeros(12)
    qpos[[2, 5, 8, 11]] = [np.pi / 2, 0.0, 0.0, np.pi]
    kernels.planar_ctrl(v, qpos, q, act, ctrl)
    assert ctrl[9] == pytest.approx(0.0, abs=1e-17) and ctrl[10] == pytest.approx(0.032)
    assert ctrl[0] == 0.0 and ctrl[1] == 0.0
    assert ctrl[6] == -0.0 or ctrl[6] == 0.0


def test_poses_kernel_wraps_the_yaw_into_minus_pi_to_pi():
    """x, y copied from their addresses; yaw wrapped as ``(yaw + pi) % (2 pi) - pi`` (the
    sign of the divisor): pi and -pi read -pi, 3 pi/2 reads -pi/2, 1e6 reads its
    remainder, NaN and inf read NaN."""
    yaw = np.array([0.5, np.pi, -np.pi, 1.5 * np.pi, -2.5 * np.pi, 1e6, np.inf, np.nan, -0.0])
    n = len(yaw)
    qpos = np.arange(3.0 * n + 2)
    q = (np.arange(3 * n).reshape(n, 3) + 2).astype(np.int64)
    qpos[q[:, 2]] = yaw
    out = np.empty((n, 3))
    with np.errstate(invalid="ignore"):
        kernels.poses(qpos, q, out)
    assert np.array_equal(out[:, 0], qpos[q[:, 0]]) and np.array_equal(out[:, 1], qpos[q[:, 1]])
    want = [0.5, -np.pi, -np.pi, -0.5 * np.pi, -0.5 * np.pi, math.remainder(1e6, 2 * math.pi)]
    np.testing.assert_allclose(out[:6, 2], want, rtol=0, atol=1e-9)
    assert np.all(np.isnan(out[6:8, 2])) and out[8, 2] == 0.0
    assert np.all((out[:6, 2] >= -np.pi) & (out[:6, 2] < np.pi))
