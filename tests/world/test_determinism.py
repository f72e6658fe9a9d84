"""Seeding, determinism, placement and errors."""

from __future__ import annotations

import numpy as np
import pytest

from swarm_mj.errors import RunError, UserError
from swarm_mj.seeding import trial_rngs
from swarm_mj.world import World, WorldConfig
from swarm_mj.world.arena import lattice_sites, place_robots


def _run(seed: int, fidelity: str) -> np.ndarray:
    cfg = WorldConfig(n_robots=20, fidelity=fidelity, arena_size=(1.0, 1.0))
    world = World(cfg, trial_rngs(seed)["placement"])
    speeds = np.random.default_rng(99).uniform(-1, 1, (20, 2)) * world.max_wheel_speed
    for _ in range(2000 // cfg.substeps):
        world.step(speeds)
    assert round(world.time / cfg.dt) == 2000
    return world.data.qpos.copy()


@pytest.mark.parametrize("fidelity", ["planar", "wheeled"])
def test_same_seed_bit_identical(fidelity):
    a, b = _run(4, fidelity), _run(4, fidelity)
    assert a.tobytes() == b.tobytes()


def test_different_seed_different_placement():
    cfg = WorldConfig(n_robots=20)
    a = place_robots(cfg, trial_rngs(1)["placement"])
    b = place_robots(cfg, trial_rngs(2)["placement"])
    assert not np.array_equal(a, b)


@pytest.mark.parametrize("n", [10, 150, 261])
def test_placement_no_overlap_inside_region(n):
    cfg = WorldConfig(n_robots=n, obstacles=({"kind": "cylinder", "pos": (0, 0), "radius": 0.1},)
                      if n < 261 else ())
    p = place_robots(cfg, np.random.default_rng(0))
    assert p.shape == (n, 3)
    d = np.hypot(*(p[:, None, :2] - p[None, :, :2]).transpose(2, 0, 1))
    np.fill_diagonal(d, np.inf)
    assert d.min() >= 2 * 0.054
    w, h = cfg.region
    assert np.all(np.abs(p[:, 0]) <= w / 2 - 0.054 + 1e-12)
    assert np.all(np.abs(p[:, 1]) <= h / 2 - 0.054 + 1e-12)
    if n < 261:
        assert np.all(np.hypot(p[:, 0], p[:, 1]) >= 0.1 + 0.054)


def test_placement_region():
    cfg = WorldConfig(n_robots=5, placement_size=(0.4, 0.3))
    p = place_robots(cfg, np.random.default_rng(0))
    assert np.all(np.abs(p[:, 0]) <= 0.2 - 0.054) and np.all(np.abs(p[:, 1]) <= 0.15 - 0.054)


def test_too_many_robots_is_one_line_user_error():
    cfg = WorldConfig(n_robots=10_000)
    k = len(lattice_sites(cfg))
    with pytest.raises(UserError) as err:
        World(cfg, np.random.default_rng(0))
    msg = str(err.value)
    assert "\n" not in msg
    assert err.value.where == "world.n_robots" and err.value.found == "10000"
    assert f"at most {k} robots fit" in msg


@pytest.mark.parametrize("kw", [
    {"fidelity": "legs"}, {"n_robots": -1}, {"n_robots": 2.5},
    {"arena_size": (1.0,)}, {"ir_range": 0}, {"control_period": 0.105},
    {"obstacles": ({"kind": "cone", "pos": (0, 0)},)},
    {"obstacles": ({"kind": "box", "pos": (0, 0), "size": (0.1, 0.1), "radius": 1},)},
])
def test_bad_config(kw):
    with pytest.raises(UserError):
        WorldConfig(**kw)


def test_blow_up_raises_run_error():
    world = World(WorldConfig(n_robots=2), np.random.default_rng(0))
    world.data.qvel[0] = np.nan
    with pytest.raises(RunError, match="physics blow-up at t="):
        world.step(np.zeros((2, 2)))


def test_api_attributes():
    world = World(WorldConfig(n_robots=3), np.random.default_rng(0))
    assert world.poses.shape == (3, 3) and world.velocities.shape == (3, 3)
    assert world.ir_ranges().shape == (3, 8) and world.ir_angles.shape == (8,)
    assert world.robot_radius == 0.054 and world.wheel_radius == 0.015
    assert world.axle_track == 0.09 and world.max_wheel_speed == pytest.approx(0.2 / 0.015)
    assert world.ir_range == 0.05 and world.time == 0.0
    assert "<mujoco" in world.spec_xml()
    p = world.poses
    p[:] = 0
    assert not np.all(world.poses == 0)  # a fresh array
    world.step(np.zeros((3, 2)))
    assert world.time == pytest.approx(0.1)
    assert world.kinetic_energy() == pytest.approx(0.0, abs=1e-9)
