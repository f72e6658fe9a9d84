"""The trial: a pipeline of stages (:mod:`~swarm_mj.sim.stages`, :mod:`~swarm_mj.sim.motion`)
that a small :class:`~swarm_mj.sim.trial.Trial` wires and runs, loop functions for what an
experiment adds (:mod:`~swarm_mj.sim.loop`: faults, a goal's travel, unfolding, the stop
rule, milestones), the camera (:mod:`~swarm_mj.sim.camera`), the trial's metrics record
(:mod:`~swarm_mj.sim.metrics`) and the run (:func:`~swarm_mj.sim.run.run_trial`).
"""

from swarm_mj.sim.loop import LoopFunction, TickInfo, TickState
from swarm_mj.sim.metrics import TrialMetrics, versions
from swarm_mj.sim.run import print_progress, run_trial
from swarm_mj.sim.stages import SEED_ROBOT
from swarm_mj.sim.trial import Trial
from swarm_mj.sim.unfolding import UNFOLD_HOLD_S

__all__ = ["LoopFunction", "SEED_ROBOT", "TickInfo", "TickState", "Trial", "TrialMetrics",
           "UNFOLD_HOLD_S", "print_progress", "run_trial", "versions"]
