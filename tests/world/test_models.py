"""Every generated model compiles and runs with fixed controls, with no MuJoCo warning; the
MJCF templates in models/ agree with the code-built robot; `swarm-mj model` writes a
self-contained file."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from swarm_mj.cli import main as cli_main
from swarm_mj.world import World, WorldConfig, robot_specs

MODELS = Path(__file__).resolve().parents[2] / "models" / "psiswarm"


def _arena(n: int) -> tuple[float, float]:
    side = max(0.2 * np.sqrt(n), 0.5)
    return (side, side)


@pytest.mark.parametrize("fidelity", ["planar", "wheeled"])
@pytest.mark.parametrize("n", [1, 20, 200])
def test_runs_10s_without_warnings(fidelity, n):
    cfg = WorldConfig(n_robots=n, fidelity=fidelity, arena_size=_arena(n),
                      obstacles=({"kind": "cylinder", "pos": (0.0, 0.0), "radius": 0.05},))
    world = World(cfg, np.random.default_rng(n))
    speeds = np.random.default_rng(7).uniform(-1, 1, (n, 2)) * world.max_wheel_speed
    while world.time < 10.0 - 1e-9:
        world.step(speeds)  # raises RunError on any warning or non-finite qpos
    assert sum(w.number for w in world.data.warning) == 0
    assert np.all(np.isfinite(world.poses))
    r = world.ir_ranges()
    assert r.shape == (n, 8) and np.all((r >= 0) & (r <= cfg.ir_range))
    # robots stay inside the arena
    assert np.all(np.abs(world.poses[:, 0]) < cfg.arena_size[0] / 2)
    assert np.all(np.abs(world.poses[:, 1]) < cfg.arena_size[1] / 2)


@pytest.mark.parametrize("fidelity", ["planar", "wheeled"])
def test_template_matches_code_built_robot(fidelity):
    tpl = mujoco.MjModel.from_xml_path(str(MODELS / f"robot_{fidelity}.xml"))
    world = World(WorldConfig(n_robots=1, fidelity=fidelity, walls=False, arena_size=(1, 1)),
                  np.random.default_rng(0))
    m = world.visual()[0]  # the full model (the physics model lacks the visual-only parts)
    for name in ["shell"] + (["left_wheel", "right_wheel"] if fidelity == "wheeled" else []):
        a, b = tpl.geom(name), m.geom("r0_" + name)
        np.testing.assert_allclose(a.size, b.size, atol=1e-9)
        assert a.type == b.type and a.contype == b.contype and a.conaffinity == b.conaffinity
    body_pos = m.body("r0_robot").pos
    yaw = world.initial_poses[0, 2]
    rot = np.array([[np.cos(yaw), np.sin(yaw)], [-np.sin(yaw), np.cos(yaw)]])
    for k in range(8):
        local = m.site_pos[m.site(f"r0_ir{k}").id]
        np.testing.assert_allclose(tpl.site(f"ir{k}").pos, local, atol=1e-6)
        assert tpl.sensor(f"ir{k}").cutoff[0] == pytest.approx(robot_specs.IR_RANGE_DEFAULT)
    assert body_pos[2] == 0.0 and rot.shape == (2, 2)
    np.testing.assert_allclose(tpl.body("robot").mass, m.body("r0_robot").mass)
    assert tpl.opt.timestep == pytest.approx(world.cfg.dt)
    assert tpl.nu == m.nu and tpl.nsensor == m.nsensor


def test_scene_loads():
    m = mujoco.MjModel.from_xml_path(str(MODELS / "scene.xml"))
    d = mujoco.MjData(m)
    mujoco.mj_step(m, d, 100)
    assert sum(w.number for w in d.warning) == 0


def test_geometry_facts():
    """Wheels inside the shell's footprint and below the IR height; IR on the rim."""
    assert robot_specs.AXLE_TRACK / 2 + robot_specs.WHEEL_HALF_WIDTH < robot_specs.ROBOT_RADIUS
    assert 2 * robot_specs.WHEEL_RADIUS < robot_specs.IR_HEIGHT < robot_specs.SHELL_Z[1]
    assert robot_specs.MAX_WHEEL_SPEED * robot_specs.WHEEL_RADIUS == pytest.approx(0.2)
    assert len(robot_specs.IR_ANGLES) == 8


@pytest.mark.parametrize("fidelity", ["planar", "wheeled"])
def test_model_command_writes_loadable_mjcf(tmp_path, fidelity):
    out = tmp_path / "scene.xml"
    rc = cli_main(["model", "--robots", "30", "--fidelity", fidelity, "--seed", "3",
                   "--arena", "1.2,1.0", "--out", str(out)])
    assert rc == 0
    m = mujoco.MjModel.from_xml_path(str(out))
    rf = [i for i in range(m.nsensor) if m.sensor_type[i] == mujoco.mjtSensor.mjSENS_RANGEFINDER]
    assert len(rf) == 8 * 30
    assert m.camera("top") is not None
    d = mujoco.MjData(m)
    mujoco.mj_step(m, d, 50)
    assert sum(w.number for w in d.warning) == 0


def test_model_command_too_many_robots(tmp_path, capsys):
    rc = cli_main(["model", "--robots", "100000", "--out", str(tmp_path / "x.xml")])
    err = capsys.readouterr().err
    assert rc == 2
    assert err.count("\n") == 1 and "world.n_robots" in err and "robots fit" in err
