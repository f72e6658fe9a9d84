"""The scene build in leaves and mids (``arena.add_robots``) vs robot by robot."""

import os
import tempfile

import mujoco
import numpy as np
import pytest

from swarm_mj.world import World, WorldConfig, arena, robot


def _model_bytes(model: mujoco.MjModel) -> bytes:
    fd, path = tempfile.mkstemp(suffix=".mjb")
    os.close(fd)
    try:
        mujoco.mj_saveModel(model, path)
        with open(path, "rb") as f:
            return f.read()
    finally:
        os.remove(path)


def _spec(fidelity, poses, how):
    cfg = WorldConfig(n_robots=len(poses), fidelity=fidelity, arena_size=(3.0, 3.0))
    spec = arena.build_spec(cfg, np.zeros((0, 3)))
    if how is None:  # the reference: one robot after another into the scene's spec
        for i, (x, y, yaw) in enumerate(poses):
            robot.add_robot(spec, i, float(x), float(y), float(yaw), fidelity, cfg.ir_range)
    else:
        arena.add_robots(spec, poses, fidelity, cfg.ir_range, *how)
    if fidelity == "wheeled":
        robot.add_floor_pairs(spec, len(poses))
    return spec


@pytest.mark.parametrize("fidelity", ["planar", "wheeled"])
def test_leaf_build_compiles_to_the_same_model(fidelity):
    cfg = WorldConfig(n_robots=57, fidelity=fidelity, arena_size=(3.0, 3.0))
    poses = arena.place_robots(cfg, np.random.default_rng(5))
    ref = _model_bytes(_spec(fidelity, poses, None).compile())
    # leaves of 10 (robots 0-9, then groups 1..5 in mids of 1, 2 and 3 groups), one leaf
    for how in ((1, 1), (1, 2), (1, None), (2, None)):
        spec = _spec(fidelity, poses, how)
        assert _model_bytes(spec.compile()) == ref, how
        # the generated MJCF still loads, and has the same elements
        m = mujoco.MjModel.from_xml_string(spec.to_xml())
        assert (m.nbody, m.ngeom, m.nsite, m.nsensor, m.nu) == (
            57 * (1 if fidelity == "planar" else 3) + 5, *(
                getattr(spec.compile(), k) for k in ("ngeom", "nsite", "nsensor", "nu")))
        assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, "r56_ir7") >= 0


def test_memory_covers_the_measured_use():
    cfg = WorldConfig(n_robots=300, fidelity="planar", arena_size=(2.5, 2.5))
    world = World(cfg, np.random.default_rng(0))
    speeds = np.random.default_rng(1).uniform(-1, 1, (300, 2)) * world.max_wheel_speed
    for _ in range(5):
        world.step(speeds)
    assert world.model.narena == arena.memory_bytes(300, "planar")
    assert world.data.maxuse_arena < world.model.narena / 4
    # sensors are disabled only in the compiled model, not in the spec (its MJCF)
    spec, full, _, _ = world._full()
    assert not spec.option.disableflags & mujoco.mjtDisableBit.mjDSBL_SENSOR
    assert full.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_SENSOR
