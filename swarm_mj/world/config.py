"""``WorldConfig``: everything that defines a world, frozen and validated."""

from __future__ import annotations

import math
from dataclasses import dataclass

from swarm_mj.errors import UserError

FIDELITIES = ("planar", "wheeled")
#: Physics timestep per fidelity when ``WorldConfig.timestep`` is None (seconds). Planar
#: 0.02 s (5 steps per 0.1 s tick): the velocity actuators are integrated implicitly
#: (implicitfast), and over 6 s of random driving with collisions the poses stay within
#: ~1 mm of those at 0.01 s (docs/performance.md); half the physics time. Wheeled 0.01 s
#: (10 steps per tick; 0.02 s is unstable at the wheel-floor contacts), with the wheel
#: servo slowed to match (``robot.WHEEL_ARMATURE``).
DEFAULT_TIMESTEP = {"planar": 0.02, "wheeled": 0.01}


def _bad(where: str, found: object, expected: str) -> UserError:
    return UserError("config", f"world.{where}", repr(found), expected)


def _positive(where: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0 \
            or not math.isfinite(value):
        raise _bad(where, value, "a finite number > 0")
    return float(value)


def _pair(where: str, value: object) -> tuple[float, float]:
    if not isinstance(value, (tuple, list)) or len(value) != 2:
        raise _bad(where, value, "a pair (width, height) of numbers > 0")
    return (_positive(where, value[0]), _positive(where, value[1]))


def _xy(where: str, value: object) -> tuple[float, float]:
    if not isinstance(value, (tuple, list)) or len(value) != 2 or not all(
        isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)
        for v in value
    ):
        raise _bad(where, value, "a pair (x, y) of finite numbers")
    return (float(value[0]), float(value[1]))


@dataclass(frozen=True)
class WorldConfig:
    """A world's physical set-up. Validated on construction (``UserError`` on bad values).

    Attributes:
        n_robots: number of robots, >= 0.
        fidelity: ``"planar"`` (slide-slide-hinge robots, no floor contact) or ``"wheeled"``
            (free bodies on two friction wheels and two frictionless casters).
        arena_size: (width along x, height along y) of the walled rectangle, metres, centred
            on the origin (inner faces of the walls).
        walls: whether to build the 4 walls.
        obstacles: tuple of dicts ``{"kind": "box", "pos": (x, y), "size": (hx, hy)}``
            (axis-aligned, half sizes) or ``{"kind": "cylinder", "pos": (x, y), "radius": r}``.
        placement_size: (w, h) of the region, centred on the origin, that the robots' discs
            are placed in; None = the arena minus a 0.01 m margin on each side.
        ir_range: IR rangefinder cutoff, metres (nothing seen reads ``ir_range``).
        timestep: physics timestep, s; None = 0.02 (planar) or 0.01 (wheeled).
        control_period: seconds advanced by one ``World.step``; a multiple of the timestep.
        objects: movable objects, the validated ``[objects] items`` tables
            (:mod:`swarm_mj.world.objects`); () = none.
    """

    n_robots: int = 20
    fidelity: str = "planar"
    arena_size: tuple[float, float] = (1.7, 1.8)
    walls: bool = True
    obstacles: tuple = ()
    placement_size: tuple[float, float] | None = None
    ir_range: float = 0.05
    timestep: float | None = None
    control_period: float = 0.1
    objects: tuple = ()

    def __post_init__(self):
        n = self.n_robots
        if isinstance(n, bool) or not isinstance(n, int) or n < 0:
            raise _bad("n_robots", n, "an integer >= 0")
        if self.fidelity not in FIDELITIES:
            raise _bad("fidelity", self.fidelity, "one of " + ", ".join(FIDELITIES))
        object.__setattr__(self, "arena_size", _pair("arena_size", self.arena_size))
        if not isinstance(self.walls, bool):
            raise _bad("walls", self.walls, "true or false")
        if self.placement_size is not None:
            object.__setattr__(self, "placement_size",
                               _pair("placement_size", self.placement_size))
        _positive("ir_range", self.ir_range)
        _positive("control_period", self.control_period)
        if self.timestep is not None:
            _positive("timestep", self.timestep)
        ratio = self.control_period / self.dt
        if abs(ratio - round(ratio)) > 1e-6 * ratio or round(ratio) < 1:
            raise _bad("control_period", self.control_period,
                       f"a whole multiple of the timestep {self.dt}")
        obstacles = []
        if not isinstance(self.obstacles, (tuple, list)):
            raise _bad("obstacles", self.obstacles, "a list of obstacle tables")
        for i, ob in enumerate(self.obstacles):
            where = f"obstacles[{i}]"
            if not isinstance(ob, dict) or ob.get("kind") not in ("box", "cylinder"):
                raise _bad(where, ob, "a table with kind = 'box' or 'cylinder'")
            keys = {"kind", "pos", "size"} if ob["kind"] == "box" else {"kind", "pos", "radius"}
            if set(ob) != keys:
                raise _bad(where, sorted(ob), "exactly the keys " + ", ".join(sorted(keys)))
            clean = {"kind": ob["kind"], "pos": _xy(where + ".pos", ob["pos"])}
            if ob["kind"] == "box":
                clean["size"] = _pair(where + ".size", ob["size"])
            else:
                clean["radius"] = _positive(where + ".radius", ob["radius"])
            obstacles.append(clean)
        object.__setattr__(self, "obstacles", tuple(obstacles))

    @property
    def dt(self) -> float:
        """The physics timestep actually used, s."""
        return DEFAULT_TIMESTEP[self.fidelity] if self.timestep is None else float(self.timestep)

    @property
    def substeps(self) -> int:
        """Physics steps per control period."""
        return int(round(self.control_period / self.dt))

    @property
    def region(self) -> tuple[float, float]:
        """The placement region (w, h) actually used."""
        if self.placement_size is not None:
            return self.placement_size
        return (self.arena_size[0] - 0.02, self.arena_size[1] - 0.02)
