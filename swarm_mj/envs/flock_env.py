"""A Gymnasium ``Env`` in which one agent controls the whole flock (a centralised
baseline): observation = every robot's local observation, concatenated (N x (12 + 3K),
:mod:`swarm_mj.envs.core`); action = every robot's two wheel speeds, rad/s (2N, left and
right of robot 0 first); reward = the task's, summed over the robots."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from swarm_mj.envs.core import Flock, experiment_dict
from swarm_mj.envs.tasks import make_task
from swarm_mj.world.robot_specs import MAX_WHEEL_SPEED


class FlockEnv(gym.Env):
    """Args as :class:`~swarm_mj.envs.parallel.SwarmParallelEnv`'s."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 10}

    def __init__(self, experiment=None, task="aggregation", k: int = 6,
                 render_mode: str | None = None, overrides: dict | None = None):
        self.task = make_task(task)
        self.flock = Flock(experiment_dict(experiment or self.task.experiment, overrides),
                           self.task, k)
        n = self.flock.n
        self.render_mode = render_mode
        self.observation_space = spaces.Box(-1.0, 1.0, (n * self.flock.obs_dim,), np.float32)
        self.action_space = spaces.Box(-MAX_WHEEL_SPEED, MAX_WHEEL_SPEED, (2 * n,), np.float32)

    def reset(self, seed=None, options=None):
        super().reset(seed=seed)
        trial_seed = int(self.np_random.integers(2**31 - 1))
        return self.flock.reset(trial_seed).reshape(-1), {}

    def step(self, action):
        obs, rewards, terminated, truncated = self.flock.step(np.asarray(action))
        return obs.reshape(-1), float(np.sum(rewards)), bool(terminated), \
            bool(truncated and not terminated), {}

    def render(self):
        if self.render_mode == "rgb_array":
            return self.flock.render()
        return None
