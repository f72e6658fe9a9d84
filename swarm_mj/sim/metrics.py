"""A trial's figures: one typed record (:class:`TrialMetrics`) that the loop functions fill,
each its own part, and that becomes ``metrics.json`` (:meth:`TrialMetrics.as_dict`); the
final state's hash and the versions a bit-identical comparison depends on.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field

import numpy as np

from swarm_mj import __version__


def versions() -> dict[str, str]:
    """Versions that a bit-identical comparison of results depends on: the package, MuJoCo,
    numpy, numba, scipy and Python (``platform.python_version()``). Results are the same
    bits on every x86-64 CPU for the same versions (:mod:`swarm_mj.fpmath`)."""
    import platform

    import mujoco
    import numba
    import scipy

    return {"swarm_mj": __version__, "mujoco": mujoco.__version__, "numpy": np.__version__,
            "numba": numba.__version__, "scipy": scipy.__version__,
            "python": platform.python_version()}


def state_hash(trial) -> str:
    """sha256 of the final poses and the growth state (and the faults', when on) of a
    :class:`~swarm_mj.sim.trial.Trial`."""
    h = hashlib.sha256()
    h.update(np.ascontiguousarray(trial.world.data.qpos).tobytes())
    h.update(trial.growth.state_bytes())
    if trial.faults.enabled:
        h.update(trial.faults.state_bytes())
    return h.hexdigest()


@dataclass
class TrialMetrics:
    """What one trial measured (times in s of simulated time, rounded to the microsecond).

    The run fills the trial's identity, the phenotype, the times, the links, the shape,
    the hash and the versions; :class:`~swarm_mj.sim.stop_rule.StopRule` ``completed`` and
    ``t_equilibrium_s``; :class:`~swarm_mj.sim.stop_rule.Milestones` ``t_complete_s``,
    ``t_local_stop_s``, ``robots_done``; :class:`~swarm_mj.sim.faults.FaultsLoop` ``faults``
    and ``t_repaired_s``; :class:`~swarm_mj.sim.travel.Travel` ``travel``.
    """

    experiment: str
    seed: int
    fidelity: str
    n_robots: int
    genome: str = ""  # the genome's name (campaign reports size structures from it)
    target_size: int = 0  # robots in the target structure
    completed: bool = False
    phenotype: str = "partial"
    t_complete_s: float | None = None
    t_equilibrium_s: float | None = None
    t_local_stop_s: float | None = None
    robots_done: int = 0
    sim_time_s: float = 0.0
    #: ``{"killed": [...], "stalled": [...], "muted": [...]}``, each ``{robot, time}``
    faults: dict = field(default_factory=lambda: {"killed": [], "stalled": [], "muted": []})
    t_repaired_s: float | None = None
    wall_time_s: float = 0.0
    links: list = field(default_factory=list)  # [{parent, child, port}]
    shape: dict = field(default_factory=dict)  # swarm_mj.sim.shape.shape_metrics
    travel: dict | None = None  # the travel's figures (docs/locomotion.md), with a goal
    #: further figures of loop functions an experiment adds: name -> JSON value
    extra: dict = field(default_factory=dict)
    state_hash: str = ""
    versions: dict = field(default_factory=dict)
    error: str | None = None  # a run that failed or was interrupted says why
    interrupted: bool = False

    def as_dict(self) -> dict:
        """The ``metrics.json`` dict (its keys in this order; ``error`` and
        ``interrupted`` only when set)."""
        out = {
            "experiment": self.experiment, "seed": self.seed, "fidelity": self.fidelity,
            "n_robots": self.n_robots, "genome": self.genome,
            "target_size": self.target_size, "completed": self.completed,
            "phenotype": self.phenotype, "t_complete_s": self.t_complete_s,
            "t_equilibrium_s": self.t_equilibrium_s, "t_local_stop_s": self.t_local_stop_s,
            "robots_done": self.robots_done, "sim_time_s": self.sim_time_s, **self.faults,
            "t_repaired_s": self.t_repaired_s, "wall_time_s": self.wall_time_s,
            "links": self.links, "shape": self.shape, **(self.travel or {}), **self.extra,
            "state_hash": self.state_hash, "versions": self.versions,
        }
        if self.error is not None:
            out["error"] = self.error
        if self.interrupted:
            out["interrupted"] = True
        return out
