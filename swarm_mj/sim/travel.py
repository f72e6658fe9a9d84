"""What a travelling structure did: the locomotion metrics of ``metrics.json``.

:class:`TravelTracker` is started when the goal is lit and records every tick of the
travel. Its :meth:`~TravelTracker.metrics` (``docs/locomotion.md``):

* ``t_travel_start_s``: when the goal was lit;
* ``centroid_travel_m``: the displacement of the centroid of the robots that were in the
  structure when the travel started, projected on the direction from that centroid to the
  goal, m;
* ``centroid_speed_mps``: ``centroid_travel_m`` over the travel time, m/s;
* ``match_fraction_moving``: the share of the travel's ticks with phenotype ``match``;
* ``links_lost``: links held when the travel started that are gone at its end;
* ``link_length_max_m``: the longest link seen during the travel, m (a link longer than
  the cutoff D has lost its connection);
* with an object and a goal zone (``[objects]``): ``object_goal_distance_m``, the final
  distance from the first object's centre to the first goal zone's centre, m, and
  ``t_object_in_goal_s``, when that centre first entered the zone (None if never);
* ``locomotion_success``: ``centroid_travel_m >= travel`` and
  ``match_fraction_moving >= min_match`` (and, with an object and a goal zone, the object
  in the zone); the run's ``completed`` is this value.
"""

from __future__ import annotations

import numpy as np

from swarm_mj import fpmath
from swarm_mj.sim.edges import linked_edges
from swarm_mj.sim.loop import LoopFunction, TickInfo, TickState


class TravelTracker:
    """Follows one travel. ``poses`` are (N, 3) arena poses, ``links`` (L, 3) rows
    ``(parent, child, port)``; times in s."""

    def __init__(self, goal: np.ndarray, travel: float, min_match: float, duration: float,
                 zone: dict | None = None):
        self.goal = np.asarray(goal, dtype=float)
        self.travel_needed = float(travel)
        self.min_match = float(min_match)
        self.duration = float(duration)
        self.t_start: float | None = None
        self.members = np.zeros(0, dtype=np.int64)
        self.c0 = np.zeros(2)
        self.u = np.zeros(2)
        self.links0: set[tuple[int, int, int]] = set()
        self.ticks = 0
        self.match_ticks = 0
        self.link_max = 0.0
        self.travel = 0.0
        self.t_last = 0.0
        self.links_now: set[tuple[int, int, int]] = set()
        self.zone = zone  # the goal zone {pos, radius} of the first object, or None
        self.object_distance: float | None = None
        self.t_in_goal: float | None = None

    @property
    def started(self) -> bool:
        return self.t_start is not None

    def start(self, t: float, poses: np.ndarray, inside: np.ndarray, links: np.ndarray) -> None:
        """The goal is lit at time ``t``; ``inside`` (N,) bool: robots of the structure."""
        self.t_start = self.t_last = float(t)
        self.members = np.flatnonzero(inside)
        if len(self.members) == 0:
            self.members = np.arange(len(poses))
        self.c0 = poses[self.members, :2].mean(axis=0)
        d = self.goal - self.c0
        norm = float(np.hypot(*d))
        self.u = d / norm if norm > 0.0 else np.zeros(2)
        self.links0 = self.links_now = {tuple(int(v) for v in r) for r in links}

    def record(self, t: float, poses: np.ndarray, links: np.ndarray, phenotype: str,
               objects: np.ndarray | None = None) -> None:
        """One tick of the travel; ``objects`` (K, 3) object poses, or None."""
        if self.zone is not None and objects is not None and len(objects):
            d = objects[0, :2] - np.asarray(self.zone["pos"], dtype=float)
            self.object_distance = float(np.hypot(d[0], d[1]))
            if self.t_in_goal is None and self.object_distance <= self.zone["radius"]:
                self.t_in_goal = float(t)
        self.ticks += 1
        self.match_ticks += phenotype == "match"
        self.t_last = float(t)
        if len(links):
            p, c = links[:, 0].astype(np.int64), links[:, 1].astype(np.int64)
            d = poses[p, :2] - poses[c, :2]
            self.link_max = max(self.link_max, float(np.max(np.hypot(d[:, 0], d[:, 1]))))
        self.links_now = {tuple(int(v) for v in r) for r in links}
        c = poses[self.members, :2].mean(axis=0)
        self.travel = float(fpmath.dot(c - self.c0, self.u))

    @property
    def match_fraction(self) -> float:
        return self.match_ticks / self.ticks if self.ticks else 0.0

    def in_goal(self) -> bool:
        """The first object is in its goal zone now (False without an object and a zone)."""
        return (self.object_distance is not None
                and self.object_distance <= self.zone["radius"])

    def reached(self) -> bool:
        """The travel is done: the object in its zone (with an object), else the travel
        needed (never, when ``travel`` is 0)."""
        if self.zone is not None:
            return self.in_goal() and self.travel >= self.travel_needed
        return self.travel_needed > 0.0 and self.travel >= self.travel_needed

    def over(self, t: float) -> bool:
        """The travel's time is up."""
        return self.started and t - self.t_start >= self.duration - 1e-9

    def success(self) -> bool:
        return (self.started and self.travel >= self.travel_needed
                and self.match_fraction >= self.min_match
                and (self.zone is None or self.in_goal()))

    def metrics(self) -> dict:
        """The metrics.json entries (module doc); times rounded to the microsecond."""
        objects = {} if self.zone is None else {
            "object_goal_distance_m": self.object_distance,
            "t_object_in_goal_s": None if self.t_in_goal is None else round(self.t_in_goal, 6)}
        if not self.started:
            return {"t_travel_start_s": None, "centroid_travel_m": 0.0,
                    "centroid_speed_mps": 0.0, "match_fraction_moving": 0.0,
                    "links_lost": 0, "link_length_max_m": 0.0, "locomotion_success": False,
                    **objects}
        span = self.t_last - self.t_start
        return {
            "t_travel_start_s": round(self.t_start, 6),
            "centroid_travel_m": self.travel,
            "centroid_speed_mps": self.travel / span if span > 0.0 else 0.0,
            "match_fraction_moving": self.match_fraction,
            "links_lost": len(self.links0 - self.links_now),
            "link_length_max_m": self.link_max,
            "locomotion_success": self.success(),
            **objects,
        }


class Travel(LoopFunction):
    """A goal (``[locomotion]``) as a loop function: the leaders steer towards it once it
    is lit (:class:`~swarm_mj.controller.locomotion.Locomotion`, whose travel velocities
    the controller adds to the springs), and :class:`TravelTracker` measures the travel
    from then on; the run ends when the travel is reached or its time is up.

    The goal is lit at the start of the run (``locomotion.start = "always"``) or when the
    grown structure is settled and still (:class:`~swarm_mj.sim.stop_rule.StopRule`).
    """

    def __init__(self, loco, tracker: TravelTracker, start: str):
        self.loco, self.tracker, self.start_mode = loco, tracker, start
        self.done = False
        self._events: list[str] = []

    @property
    def started(self) -> bool:
        return self.tracker.started

    def start(self, trial) -> None:
        if self.start_mode == "always":
            self.light(trial)

    def light(self, trial) -> None:
        """Light the goal: the leaders start steering and the tracker starts measuring."""
        self.loco.active = True
        self.tracker.start(trial.sim_time, trial.world.poses, trial.growth.in_structure(),
                           trial.growth.links())

    def pre_motion(self, trial, s: TickState) -> None:
        s.travel = self.loco.step(s.poses, trial.roles, s.inside,
                                  s.edges[linked_edges(s.edges, s.links, trial.n)],
                                  trial.object_poses())

    def post_step(self, trial, info: TickInfo) -> None:
        self._events = []
        if not self.tracker.started:
            return
        t = trial.sim_time
        self.tracker.record(t, trial.world.poses, trial.growth.links(), info.phenotype,
                            trial.object_poses())
        self.done = self.tracker.reached() or self.tracker.over(t)
        if self.done:
            self._events.append(f"stop: travel over at t={t:.1f}s")

    def finished(self) -> bool:
        return self.done

    def events(self) -> list[str]:
        return self._events

    def report(self, record) -> None:
        record.travel = self.tracker.metrics()
        record.completed = record.completed and self.tracker.success()
