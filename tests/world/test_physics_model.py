"""The physics model ``World`` steps (no visual-only geoms, no rangefinders, no IR
sites) against the full model (``World.visual``), the reference: same masses and inertias,
the same trajectory bit for bit, and the IR sites posed from the body pose with
exactly MuJoCo's numbers."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from swarm_mj.world import World, WorldConfig, kernels


def _world(fidelity, n=40, seed=3):
    cfg = WorldConfig(n_robots=n, fidelity=fidelity, arena_size=(1.4, 1.4),
                      obstacles=({"kind": "cylinder", "pos": (0.1, 0.0), "radius": 0.06},))
    return World(cfg, np.random.default_rng(seed))


@pytest.mark.parametrize("fidelity", ["planar", "wheeled"])
def test_physics_model_steps_like_the_full_model(fidelity):
    world = _world(fidelity)
    full, fdata = world.visual()
    m = world.model
    assert m.ngeom < full.ngeom and m.nsensor == 0 < full.nsensor
    assert (m.nbody, m.njnt, m.nq, m.nv, m.nu) == (full.nbody, full.njnt, full.nq, full.nv,
                                                   full.nu)
    for key in ("body_mass", "body_inertia", "body_ipos", "body_iquat", "dof_invweight0",
                "body_invweight0", "actuator_acc0", "dof_armature", "jnt_qposadr"):
        assert np.array_equal(getattr(m, key), getattr(full, key)), key
    # the same controls on both, step by step: the same state, bit for bit
    # (constant random controls: robots run into each other, the walls and the obstacle)
    world.data.ctrl[:] = np.random.default_rng(1).uniform(-1, 1, m.nu) * (
        0.2 if fidelity == "planar" else 13)
    fdata.ctrl[:] = world.data.ctrl
    contacts = 0
    for _ in range(300):
        mujoco.mj_step(m, world.data)
        mujoco.mj_step(full, fdata)
        assert np.array_equal(world.data.qpos, fdata.qpos)
        assert np.array_equal(world.data.qvel, fdata.qvel)
        contacts = max(contacts, world.data.ncon - (0 if fidelity == "planar" else 2 * 40))
    assert contacts > 0


@pytest.mark.parametrize("fidelity", ["planar", "wheeled"])
def test_ir_origins_are_the_full_models_sites(fidelity):
    world = _world(fidelity, n=60, seed=5)
    speeds = np.random.default_rng(2).uniform(-1, 1, (60, 2)) * world.max_wheel_speed
    for _ in range(15):
        world.step(speeds)
    org, dirs = world.ir_origins()
    full, fdata = world.visual()
    sites = np.array([[mujoco.mj_name2id(full, mujoco.mjtObj.mjOBJ_SITE, f"r{i}_ir{k}")
                       for k in range(8)] for i in range(60)])
    assert np.array_equal(org, fdata.site_xpos[sites][..., :2])
    assert np.array_equal(dirs, fdata.site_xmat[sites][..., [2, 5]])
    # and the geoms the ray cast reads are where the full model has them
    shells = [mujoco.mj_name2id(full, mujoco.mjtObj.mjOBJ_GEOM, f"r{i}_shell") for i in range(60)]
    assert np.array_equal(world.data.geom_xpos[world._shell], fdata.geom_xpos[shells])


def test_pose_sites_is_mujocos_arithmetic_for_any_yaw():
    world = _world("planar", n=1)
    full, fdata = world.visual()
    yaws = np.concatenate([np.random.default_rng(0).uniform(-4, 4, 300),
                           np.arange(-4, 5) * np.pi / 2])  # and axis-aligned rays
    site = [mujoco.mj_name2id(full, mujoco.mjtObj.mjOBJ_SITE, f"r0_ir{k}") for k in range(8)]
    body = world._body[0]
    org, dirs = np.empty((1, 8, 2)), np.empty((1, 8, 2))
    for yaw in yaws:
        fdata.qpos[:] = (0.123, -0.31, yaw)
        mujoco.mj_kinematics(full, fdata)
        kernels.pose_sites(fdata.xpos, fdata.xmat, fdata.xquat, np.array([body]),
                           full.site_pos[site], full.site_quat[site], org, dirs)
        assert np.array_equal(org[0], fdata.site_xpos[site][:, :2])
        assert np.array_equal(dirs[0], fdata.site_xmat[site][:, [2, 5]])


def test_the_physics_model_has_no_visual_only_geoms():
    world = _world("planar", n=10)
    m = world.model
    robot_geoms = [g for g in range(m.ngeom) if m.body_weldid[m.geom_bodyid[g]] != 0]
    assert len(robot_geoms) == 10 and m.nsite == 0
    assert all(m.geom_contype[g] or m.geom_conaffinity[g] for g in robot_geoms)
