"""``[experiment]``, ``[genome]``, ``[world]``, ``[medium]`` and ``[stop]``: what is run,
with which genome, in which arena, over which radio, until when."""

from __future__ import annotations

from dataclasses import dataclass

from swarm_mj.config.fields import REQUIRED, key
from swarm_mj.config.profiles import PROFILES
from swarm_mj.world.config import FIDELITIES  # no MuJoCo


@dataclass(frozen=True, kw_only=True)
class ExperimentSettings:
    """``[experiment]``: the experiment's name and the profile it selects."""

    name: str = key("", "experiment name (defaults to the file name)")
    description: str = key("", "free text")
    profile: str = key("", "a named bundle of keys, expanded before validation, each key "
                           "still overridable: settling (large chains), settling-large "
                           "(creatures in large flocks); swarm_mj/config/profiles.py",
                       choices=("", *PROFILES))


@dataclass(frozen=True, kw_only=True)
class GenomeSettings:
    """``[genome]``: exactly one of ``preset`` and ``path``, and parameter overrides."""

    preset: str = key("", "a genome in experiments/genomes/ (chain, creature, ...)")
    path: str = key("", "a genome TOML file, relative to the experiment file")
    params: dict = key({}, "genome parameter overrides, e.g. {xN = 7, yN = 3}")


@dataclass(frozen=True, kw_only=True)
class WorldSettings:
    """``[world]``: the flock, the arena and the robots' sensing and control period."""

    n_robots: int = key(REQUIRED, "flock size N", kind="int", low=1, high=100_000)
    fidelity: str = key("planar", "robot model: planar (a driven disc) or wheeled (two "
                                  "wheels on a floor with friction)",
                        choices=FIDELITIES)
    arena_size: tuple = key((1.7, 1.8), "arena interior (width, height)", kind="pair",
                            low=0.2, unit="m")
    walls: bool = key(True, "surround the arena with walls")
    placement_size: tuple = key((), "initial placement region (w, h); [] = whole arena",
                                kind="pair", low=0.05, unit="m")
    obstacles: tuple = key((), "list of {kind, pos, size|radius} tables", kind="obstacles")
    ir_range: float = key(0.05, "IR sensor range", low=0.005, high=1.0, unit="m")
    control_period: float = key(0.1, "controller tick", low=0.01, high=1.0, unit="s")


@dataclass(frozen=True, kw_only=True)
class MediumSettings:
    """``[medium]``: the radio between connected robots."""

    cutoff: float = key(0.432, "D: connections longer than this are cut", low=0.01, unit="m")
    loss: float = key(0.0, "probability a message is dropped", low=0.0, high=0.99,
                      unit="probability")
    latency: int = key(0, "extra delivery delay, control ticks", low=0, high=100, unit="ticks")
    duplicate: float = key(0.0, "probability a message is delivered twice", low=0.0,
                           high=0.99, unit="probability")


@dataclass(frozen=True, kw_only=True)
class StopSettings:
    """``[stop]``: when a trial ends."""

    max_time: float = key(600.0, "time limit, simulated s", low=0.0, unit="s")
    speed_threshold: float = key(0.005, "a robot slower than this is still", low=0.0,
                                 unit="m/s")
    hold_time: float = key(2.0, "every robot still for this long: stop", low=0.0, unit="s")
    local_hold_time: float = key(1.0, "robot-local stop: a robot whose view did not change "
                                      "this long is done", low=0.0, unit="s")
