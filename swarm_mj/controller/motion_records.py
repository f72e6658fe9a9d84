"""The records of the motion controller (:mod:`swarm_mj.controller.flock`): what it is
told and what it sees.

:class:`MotionParams` holds every parameter of the springs, the search and the drive;
:class:`Sensing` the bulk inputs of one tick, of which each robot's view
(:mod:`swarm_mj.controller.interface`) is a slice; ``HOME``, ``FOLLOW``,
``WAIT`` and ``LEAVE`` are the search modes a robot keeps from tick to tick.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from swarm_mj import fpmath
from swarm_mj.config.sections import MotionSettings
from swarm_mj.controller.drive import DriveParams

HOME, FOLLOW, WAIT, LEAVE = 0, 1, 2, 3
MODE_NAMES = ("home", "follow", "wait", "leave")


class SpringParams(NamedTuple):
    """What ``motion_kernels.commands`` needs of :class:`MotionParams`
    (built once per controller, :meth:`MotionParams.kernel_records`): lengths m,
    stiffnesses per s (force = stiffness x m), speeds m/s."""

    delta: bool  # springs = "delta": free robots feel the repulsion spring
    ignores_free: bool  # structure_ignores_free
    repulsion_only: bool  # structure_repulsion_only
    k_att: float
    L_att: float
    k_rep: float
    L_rep: float
    cutoff: float
    cutoff_band: float
    gain: float
    speed_max: float
    call_drift: float
    call_guidance: bool
    beta: bool  # search = "beta": a flagged free robot is under its springs
    search_speed: float
    contact_stop: float
    contact_stop_drift: bool
    dirs: np.ndarray  # (8, 2) the IR sensors' directions, robot frame (for contact_stop)


class SearchParams(NamedTuple):
    """What ``search_kernels.wheels_and_search`` needs of ``MotionParams`` (times s, speeds m/s,
    lengths m, rates rad/s)."""

    alpha: bool  # search = "alpha": a request makes a free robot WAIT
    dt: float  # the control period
    wait_time: float
    lost_time: float
    follow_timeout: float
    leave_time: float
    ir_range: float
    deadband: float
    turn_gain: float  # 1/s
    search_speed: float
    turn: float  # the search turn rate
    follow_gain: float  # rad/s per m
    follow_distance: float
    half_axle: float
    wheel_radius: float
    max_wheel_speed: float
    front_cols: np.ndarray  # int64 columns of the front sensors
    right_cols: np.ndarray  # int64 columns of the right-side sensors


@dataclass(frozen=True, kw_only=True)
class MotionParams(MotionSettings):
    """Everything the motion controller needs: the ``[motion]`` keys
    (:class:`~swarm_mj.config.sections.MotionSettings`, inherited), the recruiters' calls
    of ``[recruit]``, the cutoff D and the robot's sensors and drive; lengths m, times s,
    speeds m/s.

    ``ir_angles`` (8,) are the sensor directions in the robot frame (rad, 0 = forward,
    positive = left).
    """

    control_period: float
    ir_range: float
    ir_angles: np.ndarray
    robot_radius: float
    drive: DriveParams
    call_drift: float = 0.0  # m/s, [recruit] call_drift
    call_guidance: bool = False  # [recruit] call_guidance
    cutoff: float = np.inf  # D, m: connections are no longer than this
    leave_time: float = 3.0
    lost_time: float = 4.0
    follow_gain: float = 40.0  # rad/s per metre of distance error, FOLLOW

    @property
    def front(self) -> np.ndarray:
        """(8,) bool: sensors within 30 degrees of straight ahead."""
        return np.abs(self.ir_angles) <= np.radians(30.0)

    @property
    def right(self) -> np.ndarray:
        """(8,) bool: sensors on the right side, -135 to -30 degrees."""
        a = self.ir_angles
        return (a < -np.radians(30.0)) & (a >= -np.radians(135.0))

    @property
    def search_turn_rate(self) -> float:
        """Yaw rate of a search turn, rad/s: the search speed on the robot's rim."""
        return self.search_speed / self.robot_radius

    def kernel_records(self) -> tuple[SpringParams, SearchParams]:
        """``(SpringParams, SearchParams)``: these parameters as the records the motion
        kernels take (:mod:`swarm_mj.controller.motion_kernels`,
        :mod:`swarm_mj.controller.search_kernels`)."""
        a = np.asarray(self.ir_angles, dtype=float)
        dirs = np.ascontiguousarray(np.stack([fpmath.cos(a), fpmath.sin(a)], axis=1))
        springs = SpringParams(
            self.springs == "delta", bool(self.structure_ignores_free),
            bool(self.structure_repulsion_only), float(self.k_att), float(self.L_att),
            float(self.k_rep), float(self.L_rep), float(self.cutoff), float(self.cutoff_band),
            float(self.gain), float(self.speed_max), float(self.call_drift),
            bool(self.call_guidance), self.search == "beta", float(self.search_speed),
            float(self.contact_stop), bool(self.contact_stop_drift), dirs)
        d = self.drive
        search = SearchParams(
            self.search == "alpha", float(self.control_period), float(self.wait_time),
            float(self.lost_time), float(self.follow_timeout), float(self.leave_time),
            float(self.ir_range), float(d.deadband), float(d.turn_gain),
            float(self.search_speed), float(self.search_turn_rate), float(self.follow_gain),
            float(self.follow_distance), 0.5 * float(d.axle_track), float(d.wheel_radius),
            float(d.max_wheel_speed), np.flatnonzero(self.front).astype(np.int64),
            np.flatnonzero(self.right).astype(np.int64))
        return springs, search


@dataclass
class Sensing:
    """The bulk inputs of one tick, from which every robot's view is a slice.

    Attributes:
        poses: (N, 3) x, y, yaw.
        edges: (E, 2) int, connections i < j.
        linked: (E,) bool, the two ends of the edge are linked.
        in_structure: (N,) bool.
        ir: (N, 8) m.
        requests: (N,) bool.
        flags: (N,) bool.
        centre: (2,) the flock's centre of mass, world frame, m.
        calls: (N,) int, call hop counts (module docs); None = no call drift.
        bend: (B, 3) int rows (robot, parent, child) of chain triples
            (:func:`swarm_mj.controller.bending.chain_triples`); None = no bending.
        drift: (N, 2) extra drift velocities, world frame, m/s, added to the call drift
            (:mod:`swarm_mj.controller.closing_motion`); None = none.
        travel: (N, 2) travel velocities, arena frame, m/s, added to the spring velocity
            of spring-driven robots (:mod:`swarm_mj.controller.locomotion`); None = none.
        undamped: (N,) bool, robots whose spring commands ignore the drive's deadband
            (``motion.unfold``); None = none.
        bend_reaction: the ends of each chain triple take the reaction of its bend term
            (False: ``motion.unfold_straighten``, :mod:`swarm_mj.controller.bending`).
    """

    poses: np.ndarray
    edges: np.ndarray
    linked: np.ndarray
    in_structure: np.ndarray
    ir: np.ndarray
    requests: np.ndarray
    flags: np.ndarray
    centre: np.ndarray
    calls: np.ndarray | None = None
    bend: np.ndarray | None = None
    drift: np.ndarray | None = None
    travel: np.ndarray | None = None
    undamped: np.ndarray | None = None
    bend_reaction: bool = True
