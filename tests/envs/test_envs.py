"""The learning environments pass PettingZoo's and Gymnasium's checkers; the policy drives
the robots; the "grow" task runs the growth service."""

import numpy as np
import pytest

pytest.importorskip("pettingzoo")
gymnasium = pytest.importorskip("gymnasium")

import swarm_mj.envs as envs  # noqa: E402

SMALL = dict(world__n_robots=6, stop__max_time=5.0)


def test_parallel_api_test():
    from pettingzoo.test import parallel_api_test

    parallel_api_test(envs.parallel_env(None, "aggregation", **SMALL), num_cycles=60)


def test_parallel_seed_test():
    from pettingzoo.test import parallel_seed_test

    parallel_seed_test(lambda: envs.parallel_env(None, "aggregation", **SMALL))


def test_gymnasium_check_env_and_registration():
    from gymnasium.utils.env_checker import check_env

    env = gymnasium.make("swarm_mj/Aggregation-v0", render_mode="rgb_array",
                         overrides={"world.n_robots": 6, "stop.max_time": 5.0})
    check_env(env.unwrapped, skip_render_check=False)
    env.reset(seed=0)
    img = env.render()
    assert img.shape[2] == 3 and img.dtype == np.uint8


def test_observations_are_local_and_padded():
    env = envs.parallel_env(None, "aggregation", k=4, **SMALL)
    obs, _ = env.reset(seed=0)
    o = obs["robot_0"]
    assert o.shape == (12 + 3 * 4,) and o.dtype == np.float32
    mask = o[12 + 8:]
    rel = o[12:20].reshape(4, 2)
    assert set(np.unique(mask)) <= {0.0, 1.0}
    assert (rel[mask == 0] == 0).all()
    d = np.hypot(*rel[mask == 1].T)
    assert (np.diff(d) >= 0).all()  # nearest first


def test_the_policy_drives_the_robots():
    env = envs.parallel_env(None, "aggregation", **SMALL)
    env.reset(seed=0)
    spin = {a: np.array([-3.0, 3.0], np.float32) for a in env.agents}
    for _ in range(5):
        env.step(spin)
    yaw_rate = env.flock.sim.velocities[:, 2]
    assert (yaw_rate > 0.5).all()


def test_grow_runs_the_growth_service():
    env = envs.parallel_env(None, "grow", stop__max_time=2.0)
    env.reset(seed=0)
    still = {a: np.zeros(2, np.float32) for a in env.agents}
    for _ in range(15):
        _, rewards, _, _, _ = env.step(still)
    assert env.flock.sim.messages["sent"] > 0
    assert len(env.flock.sim.links) >= 0 and len(rewards) == 20
