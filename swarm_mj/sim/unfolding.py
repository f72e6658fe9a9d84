"""``motion.unfold`` and ``motion.unfold_straighten``: once no robot of the structure has
recruited for :data:`UNFOLD_HOLD_S` (the camera reports no recruiter), the structure drives
without the drive's deadband and, after the straightening window, without bending
(``docs/settling.md``). A loop function: it sets ``s.unfolding`` and ``s.straightening``
before the controller runs.
"""

from __future__ import annotations

from swarm_mj.sim.loop import LoopFunction, TickState

#: ``motion.unfold``: how long no robot must have recruited before the structure unfolds, s.
UNFOLD_HOLD_S = 2.0


class Unfolding(LoopFunction):
    """Counts the ticks since a robot of the structure last recruited.

    Args:
        straighten: ``motion.unfold_straighten``, s: for that long after unfolding starts,
            bending acts without its reaction on a chain's ends (0 = never).
        control_period: tick length, s.
    """

    def __init__(self, straighten: float, control_period: float):
        self.hold_ticks = int(round(UNFOLD_HOLD_S / control_period))
        self.straighten_ticks = int(round(straighten / control_period))
        self.no_callers = 0  # ticks since a robot of the structure last recruited

    def pre_motion(self, trial, s: TickState) -> None:
        self.no_callers = 0 if s.callers.any() else self.no_callers + 1
        s.unfolding = self.no_callers >= self.hold_ticks
        # motion.unfold_straighten: for its first ticks, unfolding bends without reaction
        s.straightening = s.unfolding and (self.no_callers - self.hold_ticks
                                           < self.straighten_ticks)
