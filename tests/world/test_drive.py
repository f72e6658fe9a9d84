"""Differential drive, both fidelities: straight lines and turning in place."""

from __future__ import annotations

import numpy as np
import pytest

from swarm_mj.world import World, WorldConfig


def _world(fidelity):
    cfg = WorldConfig(n_robots=1, fidelity=fidelity, walls=False, arena_size=(4.0, 4.0),
                      placement_size=(0.2, 0.2))
    return World(cfg, np.random.default_rng(5))


@pytest.mark.parametrize("fidelity", ["planar", "wheeled"])
def test_straight(fidelity):
    world = _world(fidelity)
    w, T = 10.0, 5.0
    p0 = world.poses[0].copy()
    while world.time < T - 1e-9:
        world.step(np.array([[w, w]]))
    p = world.poses[0]
    expected = world.wheel_radius * w * T
    dist = np.hypot(*(p[:2] - p0[:2]))
    assert dist == pytest.approx(expected, rel=0.02)
    heading = np.arctan2(p[1] - p0[1], p[0] - p0[0])
    assert abs((heading - p0[2] + np.pi) % (2 * np.pi) - np.pi) < 0.01
    v = world.velocities[0]
    assert np.hypot(v[0], v[1]) == pytest.approx(world.wheel_radius * w, rel=0.02)
    assert world.kinetic_energy() == pytest.approx(0.5 * 0.25 * (world.wheel_radius * w) ** 2,
                                                   rel=0.05)


@pytest.mark.parametrize("fidelity", ["planar", "wheeled"])
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_turn_in_place(fidelity, sign):
    world = _world(fidelity)
    w, T = 8.0, 3.0
    cmd = np.array([[-sign * w, sign * w]])
    p0 = world.poses[0].copy()
    turned, prev = 0.0, p0[2]
    while world.time < T - 1e-9:
        world.step(cmd)
        y = world.poses[0, 2]
        turned += (y - prev + np.pi) % (2 * np.pi) - np.pi
        prev = y
    rate = 2 * world.wheel_radius * w / world.axle_track
    assert turned == pytest.approx(sign * rate * T, rel=0.05)
    assert world.velocities[0, 2] == pytest.approx(sign * rate, rel=0.05)
    assert np.hypot(*(world.poses[0, :2] - p0[:2])) < 0.005


def test_speeds_are_clipped():
    world = _world("planar")
    world.step(np.array([[1000.0, 1000.0]]))
    assert np.hypot(*world.velocities[0, :2]) <= 0.2 * 1.001


def test_bad_shape():
    world = _world("planar")
    with pytest.raises(ValueError):
        world.step(np.zeros((2, 2)))


@pytest.mark.parametrize("fidelity", ["planar", "wheeled"])
def test_arc(fidelity):
    """Unequal wheel speeds: a circle of radius v / omega, followed to within 2 % of the path."""
    world = _world(fidelity)
    wl, wr, T = 6.0, 10.0, 4.0
    r, b = world.wheel_radius, world.axle_track
    v, om = r * (wl + wr) / 2, r * (wr - wl) / b
    x0, y0, th0 = world.poses[0]
    while world.time < T - 1e-9:
        world.step(np.array([[wl, wr]]))
    th = th0 + om * T
    expect = np.array([x0 + v / om * (np.sin(th) - np.sin(th0)),
                       y0 - v / om * (np.cos(th) - np.cos(th0))])
    assert np.hypot(*(world.poses[0, :2] - expect)) < 0.02 * v * T
