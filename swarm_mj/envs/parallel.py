"""A PettingZoo ``ParallelEnv``: one agent per robot (``robot_0`` ...), each observing its
local view as a fixed-size vector (:mod:`swarm_mj.envs.core`) and setting its two wheel
speeds, rad/s; reward and termination from a task (:mod:`swarm_mj.envs.tasks`)."""

from __future__ import annotations

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv

from swarm_mj.envs.core import Flock, experiment_dict
from swarm_mj.envs.tasks import make_task
from swarm_mj.world.robot_specs import MAX_WHEEL_SPEED


class SwarmParallelEnv(ParallelEnv):
    """One agent per robot. ``experiment``: a file's path or a dict (default: the task's);
    ``task``: ``"aggregation"``, ``"grow"`` or a task object; ``k``: connections observed;
    ``render_mode``: None or ``"rgb_array"``; ``overrides``: dotted keys -> values.

    Each ``step`` is one control period (``world.control_period`` s); an episode is
    truncated at ``stop.max_time``."""

    metadata = {"render_modes": ["rgb_array"], "name": "swarm_mj_v0", "render_fps": 10}

    def __init__(self, experiment=None, task="aggregation", k: int = 6,
                 render_mode: str | None = None, overrides: dict | None = None):
        self.task = make_task(task)
        data = experiment_dict(experiment or self.task.experiment, overrides)
        self.flock = Flock(data, self.task, k)
        self.render_mode = render_mode
        self.possible_agents = [f"robot_{i}" for i in range(self.flock.n)]
        self.agents: list[str] = []
        self._seed = 0
        self._obs_spaces = {a: spaces.Box(-1.0, 1.0, (self.flock.obs_dim,), np.float32)
                            for a in self.possible_agents}
        self._act_spaces = {a: spaces.Box(-MAX_WHEEL_SPEED, MAX_WHEEL_SPEED, (2,), np.float32)
                            for a in self.possible_agents}

    def observation_space(self, agent):
        """Box(-1, 1, (12 + 3K,)) float32 (:mod:`swarm_mj.envs.core`)."""
        return self._obs_spaces[agent]

    def action_space(self, agent):
        """Box(-w, w, (2,)) float32: left and right wheel speeds, rad/s (w the drive's
        limit)."""
        return self._act_spaces[agent]

    def reset(self, seed=None, options=None):
        if seed is not None:
            self._seed = int(seed)
        else:
            self._seed += 1
        obs = self.flock.reset(self._seed)
        self.agents = list(self.possible_agents)
        return ({a: obs[i] for i, a in enumerate(self.agents)},
                {a: {} for a in self.agents})

    def step(self, actions):
        idx = {a: i for i, a in enumerate(self.possible_agents)}
        wheels = np.zeros((self.flock.n, 2))
        for a, act in actions.items():
            wheels[idx[a]] = act
        obs, rewards, terminated, truncated = self.flock.step(wheels)
        agents = self.agents
        out = ({a: obs[idx[a]] for a in agents},
               {a: float(rewards[idx[a]]) for a in agents},
               {a: bool(terminated) for a in agents},
               {a: bool(truncated and not terminated) for a in agents},
               {a: {} for a in agents})
        if terminated or truncated:
            self.agents = []
        return out

    def render(self):
        if self.render_mode == "rgb_array":
            return self.flock.render()
        return None

    def close(self):
        pass
