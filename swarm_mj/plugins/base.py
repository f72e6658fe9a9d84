"""What a controller plugin gets and what it returns (one robot, one tick).

A plugin is a class. The trial makes one instance per robot (the per-robot form) with
``Cls(params, spec, rng)``: ``params`` its ``Params`` dataclass filled from the
``[controller]`` section (None without one), ``spec`` the robot's :class:`RobotSpec`,
``rng`` its own ``numpy.random.Generator`` (from the trial's ``"controller"`` seed stream,
one child per robot). Each tick it calls ``step(view) -> (wheels, messages)``:

- ``view``: the robot's :class:`LocalView` (what it may know: nothing global);
- ``wheels``: (2,) left and right wheel speeds, rad/s (clipped to the drive's limit);
- ``messages``: an iterable of ``(to, payload)``: ``to`` a connection's id
  (``view.nbr_id``) or None for every connection; ``payload`` any picklable value. They
  travel over a radio medium with the experiment's ``[medium]`` loss, latency and
  duplication, and are received by connections only (``view.messages`` later).

A class with ``batched = True`` is made once for all robots, ``Cls(params, spec, rngs)``
(``rngs`` a list of N generators), and gets one :class:`BatchView` a tick:
``step(batch) -> (wheels (N, 2), messages)``, messages ``(src, to, payload)`` triples.
Row ``i`` of what it returns must depend on row ``i`` of the batch only (the locality test
checks it).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class RobotSpec:
    """The robot's fixed facts. ir_angles: (8,) the IR sensors' bearings, rad (robot frame,
    x forward, y left); ir_range: m; robot_radius, wheel_radius, axle_track: m;
    max_wheel_speed: rad/s; control_period: s; n_robots: flock size (a robot's id is in
    ``0..n_robots-1``); arena_size: (2,) m, the arena's width and height, centred on 0."""

    ir_angles: np.ndarray
    ir_range: float
    robot_radius: float
    wheel_radius: float
    axle_track: float
    max_wheel_speed: float
    control_period: float
    n_robots: int
    arena_size: tuple[float, float]


@dataclass
class GrowthView:
    """The growth service's state of one robot (experiments with a ``[genome]``; P port
    types, k connections). in_structure: bool; linked: (k,) bool, the connection is linked
    to it; in_ports, out_ports: (P,) int8 port states (0 closed, 1 open, 2 linked); grad:
    (P,) int32 its gradients; role: int, its role code (0 without roles)."""

    in_structure: bool
    linked: np.ndarray
    in_ports: np.ndarray
    out_ports: np.ndarray
    grad: np.ndarray
    role: int = 0


@dataclass
class LocalView:
    """One robot's local view for one tick (robot frame: x forward, y left).

    Attributes:
        id: its radio id; tick: the tick's index; t: its start, s.
        ir: (8,) IR ranges, m (``spec.ir_range`` = nothing seen).
        rel: (k, 2) positions of its k connections relative to it, m (as the camera told).
        nbr_id: (k,) int64 their radio ids (what ``messages`` are addressed to).
        messages: ``(sender id, payload)`` received this tick, in delivery order.
        wheels: (2,) the wheel speeds it commanded last tick, rad/s.
        odometry: (2,) each wheel's total rotation since the start, rad.
        centre: (2,) direction of the flock's centre the camera reports (any length).
        growth: its :class:`GrowthView` where the experiment has a genome, else None.
    """

    id: int
    tick: int
    t: float
    ir: np.ndarray
    rel: np.ndarray
    nbr_id: np.ndarray
    messages: list = field(default_factory=list)
    wheels: np.ndarray = field(default_factory=lambda: np.zeros(2))
    odometry: np.ndarray = field(default_factory=lambda: np.zeros(2))
    centre: np.ndarray = field(default_factory=lambda: np.zeros(2))
    growth: GrowthView | None = None


@dataclass
class BatchView:
    """Every robot's local view as arrays (N robots, K = the most connections any robot
    has this tick, rows padded where ``mask`` is False).

    Attributes:
        tick, t: as in :class:`LocalView`.
        ir: (N, 8) m; wheels, odometry: (N, 2) rad/s, rad; centre: (N, 2) robot frames.
        rel: (N, K, 2) m, robot frames; nbr_id: (N, K) int64 (-1 padding); mask: (N, K).
        messages: N lists of ``(sender id, payload)``.
        in_structure: (N,) bool, or None without a genome.
    """

    tick: int
    t: float
    ir: np.ndarray
    wheels: np.ndarray
    odometry: np.ndarray
    centre: np.ndarray
    rel: np.ndarray
    nbr_id: np.ndarray
    mask: np.ndarray
    messages: list
    in_structure: np.ndarray | None = None


class Plugin:
    """A convenient base class (not required): keeps ``params``, ``spec`` and ``rng``, and
    offers :meth:`drive`. Subclasses define ``Params`` and :meth:`step`."""

    Params = None
    batched = False

    def __init__(self, params, spec: RobotSpec, rng):
        self.params, self.spec, self.rng = params, spec, rng

    def drive(self, forward: float, turn: float) -> np.ndarray:
        """(2,) wheel speeds, rad/s, for a forward speed (m/s) and a turn rate (rad/s)."""
        s = self.spec
        half = 0.5 * s.axle_track * turn
        return np.array([forward - half, forward + half]) / s.wheel_radius

    def step(self, view: LocalView):
        raise NotImplementedError
