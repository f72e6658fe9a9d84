"""The observer interface: sinks that watch a run (rerun, videos, pictures, metrics).

The run loop calls ``start`` once, ``record`` once per control tick, and ``close`` once;
it never knows which sinks are attached. A sink must not modify what it is given.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

# Robot growth states in the paper's colour code (Fig. 2): ACCEPTING, not in the structure
# (grey); RECRUITING, in the structure with an open output port (blue); INTEGRATED, in the
# structure with no open output port (green). Port states, as in ``Frame.port_states``:
# OPEN / BUSY / CLOSED. Both defined once, by the growth core.
from swarm_mj.growth.ports import (
    ACCEPTING,
    BUSY,
    CLOSED,
    INTEGRATED,
    OPEN,
    RECRUITING,
)
from swarm_mj.growth.ports import ROBOT_STATE_NAMES as STATE_NAMES

__all__ = ["ACCEPTING", "RECRUITING", "INTEGRATED", "STATE_NAMES", "OPEN", "BUSY", "CLOSED",
           "SceneInfo", "Frame", "Observer"]


@dataclass(frozen=True)
class SceneInfo:
    """What does not change during a run; given to ``Observer.start``.

    Attributes:
        n_robots: N.
        robot_radius: m.
        arena_size: (width, height) of the arena interior, m; centred on the origin.
        obstacles: list of dicts ``{"kind": "box"|"cylinder", "pos": (x, y), "size": ...}``
            (box size = half extents (hx, hy); cylinder size = radius), m.
        port_names: port types in order, e.g. ``("X", "Y")``.
        control_period: s between two ticks.
        seed_robot: index of the seed robot.
        ir_angles: (8,) sensor directions in the robot frame, rad.
        ir_range: m.
        world: the :class:`swarm_mj.world.World` (for MuJoCo rendering), or None.
        experiment: the experiment's name ("" when unknown), for titles.
        seed: the trial seed, or None.
        fidelity: the robot model ("planar", "wheeled"; "" when unknown).
        role_names: the genome's roles; ``Frame.roles`` code k + 1 is ``role_names[k]``.
        goals: goal zones ``{"pos": (x, y), "radius": r}``, m (locomotion's goal, the
            objects' goal zones; :mod:`swarm_mj.observe.move_layer`).
        objects: movable objects ``{"kind": "box"|"cylinder", "size": ...}`` (box size =
            half extents (hx, hy, hz); cylinder size = (radius, half height)), m.
    """

    n_robots: int
    robot_radius: float
    arena_size: tuple[float, float]
    obstacles: list[dict] = field(default_factory=list)
    port_names: tuple[str, ...] = ("X",)
    control_period: float = 0.1
    seed_robot: int = 0
    ir_angles: np.ndarray | None = None
    ir_range: float = 0.05
    world: Any = None
    experiment: str = ""
    seed: int | None = None
    fidelity: str = ""
    role_names: tuple[str, ...] = ()
    goals: list[dict] = field(default_factory=list)
    objects: list[dict] = field(default_factory=list)

    @property
    def title(self) -> str:
        """``"fig5_creature · seed 1 · planar"``: what the pictures' titles say ("" if unknown)."""
        parts = [self.experiment or ""]
        if self.seed is not None:
            parts.append(f"seed {self.seed}")
        if self.fidelity:
            parts.append(self.fidelity)
        return " · ".join(p for p in parts if p)


@dataclass(frozen=True)
class Frame:
    """One control tick of a run.

    Attributes:
        step: tick index, 0-based.
        sim_time: s.
        poses: (N, 3) float64, x, y (m) and yaw (rad).
        connections: (E, 2) int, pairs i < j of the pruned Delaunay graph.
        links: (L, 3) int, rows ``(parent, child, port_index)``.
        robot_state: (N,) int8, ACCEPTING / RECRUITING / INTEGRATED.
        port_states: (N, P, 2) int8, ``[..., 0]`` input and ``[..., 1]`` output port
            state (OPEN / BUSY / CLOSED) per port type.
        gradients: (N, P) int, -1 = undefined.
        forces: (N, 2) float, the summed spring force per robot in the world frame (N).
        ir: (N, 8) float, IR ranges, m (the sensor range when nothing is seen).
        events: list of human-readable event lines of this tick (link made, port opened...).
        metrics: scalar time series: ``links``, ``structure_size``, ``kinetic_energy``,
            ``messages_sent``, ``messages_dropped`` (cumulative counts).
        roles: (N,) int8 role codes (0 = none; ``SceneInfo.role_names``), or None.
        objects: (K, 3) x, y (m), yaw (rad) of the movable objects, or None.
    """

    step: int
    sim_time: float
    poses: np.ndarray
    connections: np.ndarray
    links: np.ndarray
    robot_state: np.ndarray
    port_states: np.ndarray
    gradients: np.ndarray
    forces: np.ndarray
    ir: np.ndarray
    events: list[str]
    metrics: dict[str, float]
    roles: np.ndarray | None = None
    objects: np.ndarray | None = None


class Observer(Protocol):
    """A sink. Implementations: rerun recording, 2D video, 3D video, final picture.

    A sink with a true attribute ``last_frame_only`` gets one ``record`` call, with the
    run's last frame, after the last tick (the run builds no frame per tick for it).
    """

    def start(self, scene: SceneInfo) -> None: ...

    def record(self, frame: Frame) -> None: ...

    def close(self, summary: dict) -> None:
        """``summary`` is the run's metrics.json content."""
        ...
