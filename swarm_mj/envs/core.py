"""What both environments share: the experiment with the policy as its controller, the
local observation vector, the tick, and the picture.

Observation of robot i (float32, every entry in [-1, 1]): its 8 IR ranges / ``ir_range``;
its wheel speeds of the last tick / the drive's limit (2); the direction of the flock's
centre (the camera's), a unit vector in its frame (2); then its K nearest connections
(robots closer than the cutoff D), nearest first: their positions in its frame / D (2K)
and a mask (K: 1 = a connection, 0 = padding). Length ``12 + 3K``.
"""

from __future__ import annotations

import copy
from pathlib import Path

import numpy as np

from swarm_mj import fpmath
from swarm_mj.envs.driver import DRIVER


def experiment_dict(experiment, overrides) -> dict:
    """The experiment (a path or a dict) as a dict with the :class:`Driver` as its
    controller (other controller keys dropped) and ``overrides`` (dotted keys) applied; a
    genome path made absolute."""
    from swarm_mj.config import read_toml, set_dotted

    if isinstance(experiment, str | Path):
        path = Path(experiment)
        data = read_toml(path, "an experiment TOML file")
        genome = data.get("genome", {})
        if genome.get("path"):
            genome["path"] = str((path.parent / genome["path"]).resolve())
    else:
        data = copy.deepcopy(dict(experiment))
    data["controller"] = {"class": DRIVER}
    for key, value in (overrides or {}).items():
        set_dotted(data, key.split("."), copy.deepcopy(value), "overrides")
    return data


class Flock:
    """A trial driven by actions, observed locally. ``data``: the experiment dict
    (:func:`experiment_dict`); ``k``: K nearest connections; ``task``: a task object."""

    def __init__(self, data: dict, task, k: int = 6):
        from swarm_mj.api import load

        self.cfg = load(data)
        self.task, self.k = task, int(k)
        self.sim = None
        self.n = self.cfg.world.n_robots
        self.obs_dim = 12 + 3 * self.k
        self.max_steps = max(1, int(round(self.cfg.stop.max_time /
                                          self.cfg.world.control_period)))

    def reset(self, seed: int) -> np.ndarray:
        from swarm_mj.api import Simulation

        self.sim = Simulation(self.cfg, seed=int(seed))
        w = self.sim.trial.world
        self.max_wheel = float(w.max_wheel_speed)
        self.cutoff = float(self.cfg.medium.cutoff)
        self.driver = self.sim.trial._stage("motion").plugins[0]
        self.task.reset(self.sim)
        self.steps = 0
        return self.observe()

    def step(self, action: np.ndarray):
        """Tick once with wheels ``action`` (N, 2) rad/s: ``(obs (N, d), rewards (N,),
        terminated, truncated)``."""
        a = np.clip(np.asarray(action, dtype=float).reshape(self.n, 2), -self.max_wheel,
                    self.max_wheel)
        self.driver.action = a
        self.sim.step()
        self.steps += 1
        rewards, terminated = self.task.step(self.sim)
        return self.observe(), rewards, terminated, self.steps >= self.max_steps

    def observe(self) -> np.ndarray:
        """(N, 12 + 3K) float32: every robot's local observation (module docs)."""
        from scipy.spatial import cKDTree

        w, n, k = self.sim.trial.world, self.n, self.k
        poses = self.sim.poses
        xy, yaw = poses[:, :2], poses[:, 2]
        c, s = fpmath.cos(yaw), fpmath.sin(yaw)

        def frame(v):  # (N, ..., 2) world vectors in each robot's frame
            cc, ss = c.reshape(-1, *([1] * (v.ndim - 2))), s.reshape(-1, *([1] * (v.ndim - 2)))
            return np.stack([cc * v[..., 0] + ss * v[..., 1],
                             -ss * v[..., 0] + cc * v[..., 1]], axis=-1)

        out = np.zeros((n, self.obs_dim))
        out[:, :8] = w.ir_ranges() / w.ir_range
        out[:, 8:10] = self.sim.wheels / self.max_wheel if self.sim.tick else 0.0
        centre = frame(xy.mean(axis=0) - xy)
        norm = np.hypot(centre[:, 0], centre[:, 1])[:, None]
        out[:, 10:12] = np.divide(centre, norm, out=np.zeros_like(centre), where=norm > 0)
        if k and n > 1:
            dist, idx = cKDTree(xy).query(xy, k=min(k + 1, n), distance_upper_bound=self.cutoff)
            dist, idx = dist[:, 1:], idx[:, 1:]  # (the robot itself first)
            mask = np.isfinite(dist)
            m = dist.shape[1]
            rel = np.zeros((n, m, 2))
            rel[mask] = xy[idx[mask]] - np.repeat(xy, m, axis=0).reshape(n, m, 2)[mask]
            rel = frame(rel) / self.cutoff
            rel[~mask] = 0.0
            out[:, 12:12 + 2 * m] = rel.reshape(n, 2 * m)
            out[:, 12 + 2 * k:12 + 2 * k + m] = mask
        return np.clip(out, -1.0, 1.0).astype(np.float32)

    def render(self, size=(480, 480)) -> np.ndarray:
        """(H, W, 3) uint8: the 2D picture of the arena now."""
        from swarm_mj.observe.draw2d import TopDownCanvas

        trial = self.sim.trial
        canvas = getattr(self, "_canvas", None)
        if canvas is None:
            canvas = self._canvas = TopDownCanvas(trial.scene_info(), size, framing="arena",
                                                  overlay=None)
        if self.sim.info is None:
            return canvas.draw_empty()
        return canvas.draw(trial.frame(self.sim.info))
