"""Robot faults: deaths, stalled wheels and dead radios, on a schedule or at a rate.

One :class:`Faults` per trial, built from the ``[faults]`` section and the trial's
``"faults"`` random stream (who is hit is drawn from it, nothing else is). Every tick the
loop function :class:`FaultsLoop` calls :meth:`Faults.step` (through :func:`strike`) with
the time and who is in the structure; it returns the faults that strike in this tick.
The state it keeps, all ``(N,)`` bool:

* ``dead``: sends and answers nothing, wheels stopped; its body stays as an obstacle
  unless ``faults.remove_dead`` (then the simulator parks it outside the arena);
* ``stalled``: wheels stuck, radio alive (it stays in the growth protocol);
* ``mute``: radio dead, wheels alive (out of the growth protocol, still moving).

Scheduled faults: ``kill_count`` robots die at ``kill_time`` s, ``stall_count`` stall at
``stall_time``, ``mute_count`` lose their radio at ``mute_time``; each group is drawn
without replacement, at that moment, among the robots ``kill_from`` makes eligible:
``structure`` (in the structure, not the seed), ``free`` (not in the structure), ``any``
(any robot but the seed) or ``seed`` (the seed only), always among robots not yet hit. If
fewer are eligible than asked, all of them are hit and the shortfall is logged.

Deaths at a rate: ``kill_rate`` deaths per robot per hour, a constant hazard: every tick
each eligible robot still alive dies with probability ``1 - exp(-rate * dt / 3600)``
(one uniform draw per robot per tick, so the stream's use does not depend on the state).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from swarm_mj.sim.loop import LoopFunction, TickInfo, TickState
from swarm_mj.sim.stop_rule import round_time

KILL_FROM = ("structure", "free", "any", "seed")
#: Fault kinds as they appear in events and metrics.
DEATH, STALL, MUTE = "death", "stall", "mute"


@dataclass(frozen=True)
class Fault:
    """One fault that struck: its kind, the robot, and the simulated time (s)."""

    kind: str
    robot: int
    time: float


class Faults:
    """The fault schedule and state of one trial.

    Args:
        section: the validated ``[faults]`` section (attribute access to its keys).
        n: number of robots.
        seed_robot: index of the seed.
        control_period: tick length, s (for the hazard of ``kill_rate``).
        rng: the trial's ``"faults"`` generator.
    """

    def __init__(self, section, n: int, seed_robot: int, control_period: float,
                 rng: np.random.Generator):
        self.n, self.seed_robot, self.rng = int(n), int(seed_robot), rng
        self.kill_from = section.kill_from
        self.remove_dead = bool(section.remove_dead)
        self.rate = float(section.kill_rate)
        self.p_tick = -math.expm1(-self.rate * control_period / 3600.0) if self.rate else 0.0
        self._scheduled = sorted(
            (float(t), kind, int(c)) for kind, t, c in (
                (DEATH, section.kill_time, section.kill_count),
                (STALL, section.stall_time, section.stall_count),
                (MUTE, section.mute_time, section.mute_count)) if c > 0)
        self._enabled = bool(self._scheduled) or self.rate > 0.0
        self.dead = np.zeros(n, dtype=bool)
        self.stalled = np.zeros(n, dtype=bool)
        self.mute = np.zeros(n, dtype=bool)
        self.history: list[Fault] = []
        self.events: list[str] = []  # events of the last step

    @property
    def enabled(self) -> bool:
        """Any fault can happen in this trial (else the simulator skips the stage)."""
        return self._enabled

    @property
    def to_come(self) -> bool:
        """A scheduled fault has not struck yet."""
        return bool(self._scheduled)

    @property
    def silent(self) -> np.ndarray:
        """(N,) bool: robots out of the radio protocol (dead or mute)."""
        return self.dead | self.mute

    @property
    def frozen(self) -> np.ndarray:
        """(N,) bool: robots whose wheels do not turn (dead or stalled)."""
        return self.dead | self.stalled

    def eligible(self, in_structure: np.ndarray) -> np.ndarray:
        """(N,) bool: robots ``kill_from`` allows that no fault has hit yet."""
        idx = np.arange(self.n)
        not_seed = idx != self.seed_robot
        allowed = {
            "structure": in_structure & not_seed,
            "free": ~in_structure,
            "any": not_seed,
            "seed": ~not_seed,
        }[self.kill_from]
        return allowed & ~(self.dead | self.stalled | self.mute)

    def step(self, t: float, in_structure: np.ndarray) -> list[Fault]:
        """The faults striking at time ``t`` (s; the tick's start), given ``in_structure``
        (N,) bool. Updates the state and ``events``."""
        self.events = []
        new: list[Fault] = []
        while self._scheduled and self._scheduled[0][0] <= t + 1e-9:
            when, kind, count = self._scheduled.pop(0)
            pool = np.flatnonzero(self.eligible(in_structure))
            k = min(count, len(pool))
            if k < count:
                self.events.append(f"fault: {count} {kind}s asked at t={when:g}s, "
                                   f"{len(pool)} robots eligible ({self.kill_from})")
            hit = np.sort(self.rng.choice(pool, size=k, replace=False)) if k else []
            new.extend(Fault(kind, int(r), t) for r in hit)
        if self.rate > 0.0:
            u = self.rng.random(self.n)
            for r in np.flatnonzero((u < self.p_tick) & self.eligible(in_structure)):
                new.append(Fault(DEATH, int(r), t))
        for f in new:
            {DEATH: self.dead, STALL: self.stalled, MUTE: self.mute}[f.kind][f.robot] = True
            self.events.append(f"fault: robot {f.robot} {f.kind} at t={f.time:.1f}s")
        self.history.extend(new)
        return new

    def summary(self) -> dict:
        """The faults that happened, for metrics.json: kind -> [{robot, time}]."""
        out: dict[str, list[dict]] = {"killed": [], "stalled": [], "muted": []}
        key = {DEATH: "killed", STALL: "stalled", MUTE: "muted"}
        for f in self.history:
            out[key[f.kind]].append({"robot": f.robot, "time": round(f.time, 6)})
        return out

    def state_bytes(self) -> bytes:
        return b"".join([self.dead.tobytes(), self.stalled.tobytes(), self.mute.tobytes()])


def strike(faults: Faults, t: float, growth, world) -> list[Fault]:
    """The faults stage of a tick: draw the faults striking at ``t`` (s) and apply them:
    dead and mute robots leave the radio protocol (:meth:`Growth.silence`), dead robots are
    parked outside the arena if ``remove_dead``. Wheels are stopped by the caller, from
    :attr:`Faults.frozen`."""
    new = faults.step(t, growth.in_structure())
    for f in new:
        if f.kind in (DEATH, MUTE):
            growth.silence(f.robot)
        if f.kind == DEATH and faults.remove_dead:
            world.park(f.robot)
    return new


class FaultsLoop(LoopFunction):
    """Faults as a loop function: they strike before the tick's stages, stalled and dead
    robots' wheels stop before the physics, a fault still to come (or its repair under way)
    keeps the structure from counting as settled, and ``t_repaired_s`` is the first time
    the structure matched again after the last fault.

    Args:
        faults: the trial's :class:`Faults`; growth: its :class:`~swarm_mj.growth.Growth`;
            world: its :class:`~swarm_mj.world.World`.
    """

    def __init__(self, faults: Faults, growth, world):
        self.faults, self.growth, self.world = faults, growth, world
        self.faulted = False
        self.t_repaired: float | None = None

    def pre_step(self, trial, s: TickState) -> None:
        if self.faults.enabled:
            s.struck = strike(self.faults, s.t, self.growth, self.world)

    def pre_actuate(self, trial, s: TickState) -> None:
        if self.faults.enabled:
            s.wheels[self.faults.frozen] = 0.0

    def holds_open(self, trial) -> bool:
        return self.faults.enabled and (self.faults.to_come or self.growth.repair_pending())

    def post_step(self, trial, info: TickInfo) -> None:
        if info.faults:  # repaired = match again after the last fault
            self.faulted, self.t_repaired = True, None
        if self.faulted and info.phenotype == "match" and self.t_repaired is None:
            self.t_repaired = trial.sim_time

    def report(self, record) -> None:
        record.faults = self.faults.summary()
        record.t_repaired_s = round_time(self.t_repaired)
