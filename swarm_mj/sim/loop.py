"""Loop functions: what an experiment adds to the trial, around the stages of a tick.

The shape of ARGoS's loop functions (``PreStep``, ``PostStep``, ``IsExperimentFinished``):
the trial (:class:`~swarm_mj.sim.trial.Trial`) calls every loop function's hooks in the
order they were registered, without knowing what they do. A new experiment feature is a
new :class:`LoopFunction`, registered in :func:`swarm_mj.sim.build.loop_functions`.

Hooks (each a no-op here; override those you need):

- :meth:`LoopFunction.start`: once, when a run starts (:func:`~swarm_mj.sim.run.run_trial`;
  a goal lit from the start);
- :meth:`LoopFunction.pre_step`: before the stages (faults strike here);
- :meth:`LoopFunction.pre_motion`: after the radio stage, before the controller runs:
  what the experiment adds to the robots' inputs (a goal's steering, unfolding);
- :meth:`LoopFunction.pre_actuate`: after the controller, before the physics (stalled
  wheels);
- :meth:`LoopFunction.post_step`: after the tick, with its :class:`TickInfo`;
- :meth:`LoopFunction.holds_open`: True keeps the structure from counting as settled (a
  fault still to come);
- :meth:`LoopFunction.finished`: True ends the run (the stop rule, a travel's end);
- :meth:`LoopFunction.report`: writes this loop function's part of the trial's
  :class:`~swarm_mj.sim.metrics.TrialMetrics`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class TickInfo:
    """What one tick produced, for the stop rule and the progress line."""

    links: int
    structure_size: int
    phenotype: str
    settled: bool  # no new link possible (complete, or no recruiter can meet an acceptor)
    faults: int = 0  # faults that struck in this tick


@dataclass
class TickState:
    """The values the stages of one tick hand on, in tick order (N robots, E connections,
    L links). Each stage reads what the stages before it wrote.

    Attributes:
        step: the tick's index (0 for the first); t: simulated time at its start, s.
        struck: the faults that struck at the tick's start (loop functions' pre_step).
        poses: (N, 3) x, y (m), yaw (rad) as the camera saw them; ir: (N, 8) IR ranges, m.
        graph: the pruned Delaunay graph of ``poses``; edges: (E, 2) int64 rows i < j.
        links: (L, 3) int64 rows (parent, child, port); phenotype: of the living links.
        half: (H, 3) half-made links (the recruiter committed, its CONFIRM not through).
        inside: (N,) bool, robots in the structure; callers: (N,) bool, recruiting robots.
        travel: (N, 2) travel velocities, m/s, or None; unfolding, straightening: the
            structure unfolds / bends without reaction this tick (``motion.unfold``).
        wheels: (N, 2) wheel speeds, rad/s; forces: (N, 2) spring forces.
    """

    step: int
    t: float
    struck: list = field(default_factory=list)
    poses: np.ndarray | None = None
    ir: np.ndarray | None = None
    graph: object = None
    edges: np.ndarray | None = None
    links: np.ndarray | None = None
    phenotype: str = "partial"
    half: np.ndarray | None = None
    inside: np.ndarray | None = None
    callers: np.ndarray | None = None
    travel: np.ndarray | None = None
    unfolding: bool = False
    straightening: bool = False
    wheels: np.ndarray | None = None
    forces: np.ndarray | None = None


#: The hooks the trial calls on the loop functions that override them, by name.
HOOKS = ("pre_step", "pre_motion", "pre_actuate", "post_step", "holds_open")


class LoopFunction:
    """Base class: every hook does nothing. ``trial`` is the
    :class:`~swarm_mj.sim.trial.Trial`, ``record`` its
    :class:`~swarm_mj.sim.metrics.TrialMetrics`."""

    def start(self, trial) -> None:
        """When a run starts, before its first tick."""

    def pre_step(self, trial, s: TickState) -> None:
        """Before the tick's stages."""

    def pre_motion(self, trial, s: TickState) -> None:
        """After the radio stage, before the controller."""

    def pre_actuate(self, trial, s: TickState) -> None:
        """After the controller, before the physics."""

    def post_step(self, trial, info: TickInfo) -> None:
        """After the tick."""

    def holds_open(self, trial) -> bool:
        """True: the structure does not count as settled yet."""
        return False

    def finished(self) -> bool:
        """True: the run ends after this tick."""
        return False

    def events(self) -> list[str]:
        """Lines for the observers' event log, from the last :meth:`post_step`."""
        return []

    def report(self, record) -> None:
        """Write this loop function's figures into ``record``."""
