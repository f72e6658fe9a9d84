"""IR sensing: distances to a wall and to another robot computed by hand; the culled ray
cast (``World.ir_ranges``) against MuJoCo's rangefinders, the oracle."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from swarm_mj.world import World, WorldConfig


def _set_pose(world: World, i: int, x: float, y: float, yaw: float) -> None:
    d = world.data
    d.qpos[world._q[i]] = (x, y, yaw)  # both robots: slide x, slide y, hinge yaw
    mujoco.mj_forward(world.model, world.data)


@pytest.mark.parametrize("fidelity", ["planar", "wheeled"])
@pytest.mark.parametrize("gap", [0.0123, 0.03, 0.049])
def test_sensor_facing_wall(fidelity, gap):
    cfg = WorldConfig(n_robots=1, fidelity=fidelity, arena_size=(1.0, 1.0))
    world = World(cfg, np.random.default_rng(0))
    for read in (world.ir_ranges, world.ir_ranges_mujoco):
        k = 0  # ir0 at +18 deg: yaw -18 deg points it along +x, at the east wall
        x = 0.5 - world.robot_radius - gap
        _set_pose(world, 0, x, 0.1, -world.ir_angles[k])
        r = read()
        assert r[0, k] == pytest.approx(gap, abs=1e-3)
        # every sensor: the analytic distance to the east wall along its ray (or nothing)
        theta = -world.ir_angles[k] + world.ir_angles
        sx = x + world.robot_radius * np.cos(theta)
        with np.errstate(divide="ignore"):
            expect = np.where(np.cos(theta) > 0, (0.5 - sx) / np.cos(theta), np.inf)
        np.testing.assert_allclose(r[0], np.minimum(expect, world.ir_range), atol=1e-3)


def test_nothing_seen_reads_ir_range():
    world = World(WorldConfig(n_robots=1, walls=False, ir_range=0.08),
                  np.random.default_rng(0))
    assert np.all(world.ir_ranges_mujoco() == 0.08)
    assert np.all(world.ir_ranges() == 0.08)


@pytest.mark.parametrize("gap", [0.001, 0.004, 0.021, 0.049])
def test_a_robot_in_front_reads_the_gap_between_the_shells(gap):
    """Two robots on the x axis, ir0 of robot 0 pointing along +x at robot 1: its ray
    starts on robot 0's rim, (x0 + R, 0), and meets robot 1's shell at x1 - R; the reading
    is the gap between the shells (by hand), and robot 1's ir0 (pointing away) sees
    nothing."""
    world = World(WorldConfig(n_robots=2, walls=False, ir_range=0.05),
                  np.random.default_rng(0))
    R = world.robot_radius
    x1 = 2 * R + gap
    _set_pose(world, 0, 0.0, 0.0, -world.ir_angles[0])
    _set_pose(world, 1, x1, 0.0, -world.ir_angles[0])
    for r in (world.ir_ranges(), world.ir_ranges_mujoco()):
        assert r[0, 0] == pytest.approx(gap, abs=1e-9)
        assert r[1, 0] == 0.05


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
    fast = world.ir_ranges()
    ref = world.ir_ranges_mujoco()
    assert np.sum(ref < cfg.ir_range) > 100  # a dense scene: many rays hit
    np.testing.assert_allclose(fast, ref, atol=1e-6, rtol=0)
