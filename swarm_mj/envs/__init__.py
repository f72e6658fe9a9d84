"""Learning environments over the simulator (optional extra ``envs``: pettingzoo,
gymnasium).

    swarm_mj.envs.parallel_env(experiment, task="aggregation", **kwargs)   PettingZoo
    swarm_mj.envs.flock_env(experiment, task="aggregation", **kwargs)      Gymnasium
    gymnasium.make("swarm_mj/Aggregation-v0"), gymnasium.make("swarm_mj/Grow-v0")

``experiment``: an experiment file's path or a dict (None: the task's default); keyword
arguments: ``k`` (connections observed), ``render_mode`` (``"rgb_array"``), and any other
``name=value`` as an override of the dotted key with ``__`` for the dots
(``world__n_robots=20``). The policy drives the robots through a batched controller plugin
(:mod:`swarm_mj.envs.driver`); with a genome (task ``"grow"``), the growth service runs.
Importing this package registers the Gymnasium ids when gymnasium is installed.
"""

from __future__ import annotations

ENV_IDS = {"swarm_mj/Aggregation-v0": "aggregation", "swarm_mj/Grow-v0": "grow"}
_OWN = ("k", "render_mode", "overrides")


def _split(kwargs: dict) -> dict:
    own = {k: v for k, v in kwargs.items() if k in _OWN}
    extra = {k.replace("__", "."): v for k, v in kwargs.items() if k not in _OWN}
    if extra:
        own["overrides"] = {**(own.get("overrides") or {}), **extra}
    return own


def parallel_env(experiment=None, task="aggregation", **kwargs):
    """A PettingZoo ParallelEnv (:class:`~swarm_mj.envs.parallel.SwarmParallelEnv`)."""
    from swarm_mj.envs.parallel import SwarmParallelEnv

    return SwarmParallelEnv(experiment, task=task, **_split(kwargs))


def flock_env(experiment=None, task="aggregation", **kwargs):
    """A Gymnasium Env controlling the whole flock (:class:`~swarm_mj.envs.flock_env.FlockEnv`)."""
    from swarm_mj.envs.flock_env import FlockEnv

    return FlockEnv(experiment, task=task, **_split(kwargs))


def _make(task: str):
    def make(experiment=None, **kwargs):
        return flock_env(experiment, task=task, **kwargs)
    return make


def register_envs() -> None:
    """Register :data:`ENV_IDS` with Gymnasium (also its ``gymnasium.envs`` entry point)."""
    import gymnasium

    for env_id, task in ENV_IDS.items():
        if env_id not in gymnasium.registry:
            gymnasium.register(env_id, entry_point="swarm_mj.envs.flock_env:FlockEnv",
                               kwargs={"task": task})


try:
    register_envs()
except ImportError:  # the envs extra is not installed
    pass
