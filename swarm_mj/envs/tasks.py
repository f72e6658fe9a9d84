"""Tasks of the learning environments: reward and termination, from the trial's true state.

A task has ``name``, ``reset(sim)`` at the start of an episode and ``step(sim) ->
(rewards (N,) float, terminated bool)`` after every tick (``sim`` a
:class:`~swarm_mj.api.Simulation`). The experiments they default to are
``experiments/controllers/aggregation.toml`` and ``experiments/fig5h_chain9.toml``.
"""

from __future__ import annotations

import numpy as np

from swarm_mj.plugins.checks import EXPERIMENTS, ROOT, THRESHOLD


class Aggregation:
    """Gather into one cluster (robots closer than two diameters joined, transitively).
    Reward: 1 a tick for each robot in the largest cluster, 0 for the others; the episode
    ends when the largest cluster holds ``threshold`` of the robots."""

    name = "aggregation"
    experiment = EXPERIMENTS["aggregation"]

    def __init__(self, threshold: float = THRESHOLD):
        self.threshold = float(threshold)

    def reset(self, sim) -> None:
        self.join = 4 * sim.trial.world.robot_radius

    def step(self, sim) -> tuple[np.ndarray, bool]:
        from scipy.sparse.csgraph import connected_components
        from scipy.spatial.distance import pdist, squareform

        xy = sim.poses[:, :2]
        _, label = connected_components(squareform(pdist(xy)) < self.join, directed=False)
        counts = np.bincount(label)
        mine = (label == counts.argmax()).astype(float)
        return mine, bool(counts.max() >= self.threshold * len(xy))


class Grow:
    """Grow the experiment's phenotype: the growth service runs, the policy drives the
    motion. Reward (shared): +1 for each new link, -1 for each lost one, +10 when the
    phenotype matches, which ends the episode."""

    name = "grow"
    experiment = ROOT / "experiments" / "fig5h_chain9.toml"

    def reset(self, sim) -> None:
        self.links = len(sim.links)

    def step(self, sim) -> tuple[np.ndarray, bool]:
        links = len(sim.links)
        done = sim.phenotype == "match"
        r = float(links - self.links) + (10.0 if done else 0.0)
        self.links = links
        return np.full(sim.n, r), done


TASKS = {"aggregation": Aggregation, "grow": Grow}


def make_task(task):
    """A task object from a name (``"aggregation"``, ``"grow"``) or a task object."""
    if isinstance(task, str):
        if task not in TASKS:
            from swarm_mj.errors import UserError

            raise UserError("task", "", repr(task), "one of " + ", ".join(TASKS))
        return TASKS[task]()
    return task
