"""The stop rule and the trial's milestones, as loop functions.

:class:`StopRule`: the run ends when no new link can be made (the tick's ``settled``) and
every robot has moved less than ``stop.speed_threshold x stop.hold_time`` over the last
``stop.hold_time`` (the net displacement over that window: robots that jitter in place at
a connection's cutoff count as still); with a goal (:class:`~swarm_mj.sim.travel.Travel`),
that moment lights the goal instead, and the travel decides the end.
:class:`Milestones`: when the structure was first complete, and when every robot judged by
itself that it was done.
"""

from __future__ import annotations

import numpy as np

import swarm_mj.sim.kernels as kernels
from swarm_mj.sim.loop import LoopFunction, TickInfo


def round_time(t: float | None) -> float | None:
    """Simulated times to the microsecond (they are sums of physics timesteps)."""
    return None if t is None else round(t, 6)


class StopRule(LoopFunction):
    """Settled and still: ``finished()``; ``t_equilibrium_s`` = the start of the still window.

    Args:
        stop: the validated ``[stop]`` section; control_period: s; poses: (N, 3) at the
            start; travel: the trial's :class:`~swarm_mj.sim.travel.Travel`, or None.
    """

    def __init__(self, stop, control_period: float, poses: np.ndarray, travel=None):
        self.window = max(1, int(round(stop.hold_time / control_period)))
        self.hold = self.window * control_period  # the hold time, in whole ticks
        self.max_move = stop.speed_threshold * self.hold
        self.history = np.empty((self.window + 1, len(poses), 2))  # ring buffer of positions
        self.history[0] = poses[:, :2]
        kernels.still(self.history, 0, self.window, self.max_move)  # load the kernel now
        self.travel = travel
        self.t_equilibrium: float | None = None
        self.done = False
        self._events: list[str] = []

    def post_step(self, trial, info: TickInfo) -> None:
        k = trial.step_index
        self.history[k % (self.window + 1)] = trial.world.poses[:, :2]
        if self._events:
            self._events = []
        if self.travel is not None and self.travel.started:
            return  # the travel decides the end
        if info.settled and k >= self.window and kernels.still(self.history, k, self.window,
                                                               self.max_move):
            t = trial.sim_time
            self.t_equilibrium = t - self.hold
            if self.travel is None:
                self.done = True
                self._events.append(f"stop: settled and still since t={self.t_equilibrium:.1f}s")
            else:  # settled and still: the goal is lit
                self.travel.light(trial)
                self._events.append(f"goal lit at t={t:.1f}s: the travel starts")

    def finished(self) -> bool:
        return self.done

    def events(self) -> list[str]:
        return self._events

    def report(self, record) -> None:
        record.t_equilibrium_s = round_time(self.t_equilibrium)


class Milestones(LoopFunction):
    """``t_complete_s``: the first tick the phenotype matched; ``t_local_stop_s``: the
    first tick every robot judged itself done; ``robots_done`` at the end."""

    def __init__(self, local_stop):
        self.local_stop = local_stop  # the trial's LocalStopStage (its ``done`` (N,) bool)
        self.t_complete: float | None = None
        self.t_local: float | None = None

    def post_step(self, trial, info: TickInfo) -> None:
        if self.t_complete is None and info.phenotype == "match":
            self.t_complete = trial.sim_time
        if self.t_local is None and self.local_stop.done.all():
            self.t_local = trial.sim_time  # every robot judges by itself that it is done

    def report(self, record) -> None:
        record.t_complete_s = round_time(self.t_complete)
        record.t_local_stop_s = round_time(self.t_local)
        record.robots_done = int(self.local_stop.done.sum())
