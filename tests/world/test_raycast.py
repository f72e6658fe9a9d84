"""IR sensing: distances to a wall; the culled ray cast against MuJoCo's rangefinder and
against the per-ray reference."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from swarm_mj.world import World, WorldConfig, raycast


def _set_pose(world: World, i: int, x: float, y: float, yaw: float) -> None:
    d = world.data
    d.qpos[world._q[i]] = (x, y, yaw)  # both robots: slide x, slide y, hinge yaw
    mujoco.mj_forward(world.model, world.data)


@pytest.mark.parametrize("fidelity", ["planar", "wheeled"])
@pytest.mark.parametrize("gap", [0.0123, 0.03, 0.049])
def test_sensor_facing_wall(fidelity, gap):
    cfg = WorldConfig(n_robots=1, fidelity=fidelity, arena_size=(1.0, 1.0))
    for mode in ("fast", "mujoco"):
        world = World(WorldConfig(**{**cfg.__dict__, "ir_mode": mode}), np.random.default_rng(0))
        k = 0  # ir0 at +18 deg: yaw -18 deg points it along +x, at the east wall
        x = 0.5 - world.robot_radius - gap
        _set_pose(world, 0, x, 0.1, -world.ir_angles[k])
        r = world.ir_ranges()
        assert r[0, k] == pytest.approx(gap, abs=1e-3)
        # every sensor: the analytic distance to the east wall along its ray (or nothing)
        theta = -world.ir_angles[k] + world.ir_angles
        sx = x + world.robot_radius * np.cos(theta)
        with np.errstate(divide="ignore"):
            expect = np.where(np.cos(theta) > 0, (0.5 - sx) / np.cos(theta), np.inf)
        np.testing.assert_allclose(r[0], np.minimum(expect, world.ir_range), atol=1e-3)


def test_nothing_seen_reads_ir_range():
    world = World(WorldConfig(n_robots=1, walls=False, ir_mode="mujoco", ir_range=0.08),
                  np.random.default_rng(0))
    assert np.all(world.ir_ranges() == 0.08)
    assert np.all(world.ir_ranges_fast() == 0.08)


OBSTACLES = (
    {"kind": "box", "pos": (0.2, -0.15), "size": (0.06, 0.1)},
    {"kind": "cylinder", "pos": (-0.2, 0.2), "radius": 0.07},
    {"kind": "box", "pos": (-0.25, -0.25), "size": (0.03, 0.03)},
)


@pytest.mark.parametrize("fidelity", ["planar", "wheeled"])
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_fast_matches_rangefinder(fidelity, seed):
    cfg = WorldConfig(n_robots=50, fidelity=fidelity, arena_size=(1.0, 0.95),
                      obstacles=OBSTACLES, ir_range=0.06)
    world = World(cfg, np.random.default_rng(seed))
    if fidelity == "planar":  # move them about so poses are off the placement lattice
        speeds = np.random.default_rng(seed + 10).uniform(-1, 1, (50, 2)) * world.max_wheel_speed
        for _ in range(10):
            world.step(speeds)
    fast = world.ir_ranges_fast()
    ref = world.ir_ranges_mujoco()
    assert np.sum(ref < cfg.ir_range) > 100  # a dense scene: many rays hit
    np.testing.assert_allclose(fast, ref, atol=1e-6, rtol=0)


def test_cast_matches_reference():
    rng = np.random.default_rng(3)
    n, s = 40, 8
    centres = rng.uniform(-0.4, 0.4, (n, 2))
    ang = rng.uniform(-np.pi, np.pi, (n, s))
    dirs = np.stack([np.cos(ang), np.sin(ang)], -1)
    origins = centres[:, None, :] + 0.054 * dirs
    rects = np.array([[0.45, -0.5, 0.5, 0.5], [-0.1, -0.1, 0.0, 0.05]])
    circles = np.array([[0.2, 0.2, 0.05]])
    a = raycast.cast(origins, dirs, centres, 0.054, 0.1, rects, circles)
    b = raycast.cast_reference(origins, dirs, centres, 0.054, 0.1, rects, circles)
    np.testing.assert_allclose(a, b, atol=1e-12)
    assert np.sum(a < 0.1) > 20


def _cast_unculled(origins, dirs, centres, radius, max_range, rects, circles):
    """cast() as it was before the wall/obstacle culling: every ray against every shape."""
    d = dirs / np.linalg.norm(dirs, axis=-1, keepdims=True)
    out = np.full(origins.shape[:2], np.inf)
    t = raycast._ray_rect(origins[:, :, None, :], d[:, :, None, :], rects[:, :2], rects[:, 2:])
    out = np.minimum(out, t.min(axis=-1))
    t = raycast._ray_circle(origins[:, :, None, :], d[:, :, None, :], circles[:, :2],
                            circles[:, 2])
    out = np.minimum(out, t.min(axis=-1))
    robots = raycast.cast(origins, dirs, centres, radius, max_range)
    return np.minimum(np.minimum(out, max_range), robots)


@pytest.mark.parametrize("seed", range(5))
def test_culling_changes_nothing(seed):
    rng = np.random.default_rng(seed)
    n, s, r = 200, 8, 0.054
    centres = rng.uniform(-1.0, 1.0, (n, 2))
    ang = rng.uniform(-np.pi, np.pi, (n, s))
    ang[:10] = 0.0  # axis-parallel rays
    ang[10:20] = np.pi / 2
    dirs = np.stack([np.cos(ang), np.sin(ang)], -1)
    origins = centres[:, None, :] + r * dirs
    rects = np.array([[-1.1, -1.1, 1.1, -1.05], [-1.1, 1.05, 1.1, 1.1], [-1.1, -1.1, -1.05, 1.1],
                      [1.05, -1.1, 1.1, 1.1], [0.1, 0.1, 0.3, 0.2]])
    circles = np.array([[-0.5, 0.5, 0.1], [0.5, -0.5, 0.2]])
    a = raycast.cast(origins, dirs, centres, r, 0.1, rects, circles)
    b = _cast_unculled(origins, dirs, centres, r, 0.1, rects, circles)
    assert a.tobytes() == b.tobytes()
