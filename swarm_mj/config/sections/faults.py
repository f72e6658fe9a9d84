"""``[faults]``, ``[repair]``, ``[noise]`` and ``[tracking]``: what goes wrong in a trial,
how the robots repair it, and how imperfect their sensors and camera are."""

from __future__ import annotations

from dataclasses import dataclass

from swarm_mj.config.fields import key


@dataclass(frozen=True, kw_only=True)
class FaultsSettings:
    """``[faults]``: scheduled deaths, stalls and radio deaths, and a hazard rate of deaths.

    ``kill_rate`` is per robot per hour (failure rates are quoted so); the fault schedule
    (:mod:`swarm_mj.sim.faults`) turns it into a per-tick probability."""

    kill_time: float = key(0.0, "scheduled deaths happen at this time", low=0.0, unit="s")
    kill_count: int = key(0, "robots killed at kill_time", low=0, high=100_000)
    kill_from: str = key("structure", "which robots faults can hit (structure and any "
                                      "leave out the seed)",
                         choices=("structure", "free", "any", "seed"))
    kill_rate: float = key(0.0, "random deaths per robot per hour", low=0.0, unit="1/h")
    remove_dead: bool = key(False, "park dead robots outside the arena "
                                   "(sweeps/resilience_kills.toml compares both)")
    stall_time: float = key(0.0, "scheduled stalls happen at this time", low=0.0, unit="s")
    stall_count: int = key(0, "robots whose wheels stick (radio alive) at stall_time",
                           low=0, high=100_000)
    mute_time: float = key(0.0, "scheduled radio deaths at this time", low=0.0, unit="s")
    mute_count: int = key(0, "robots whose radio dies (wheels alive) at mute_time",
                          low=0, high=100_000)


@dataclass(frozen=True, kw_only=True)
class RepairSettings:
    """``[repair]``: giving up silent links."""

    timeout: float = key(0.0, "a link silent this long is given up and its orphans "
                              "dissolve (0 = off)", low=0.0, unit="s")


@dataclass(frozen=True, kw_only=True)
class NoiseSettings:
    """``[noise]``: the robots' IR and wheels."""

    ir_sigma: float = key(0.0, "IR range noise (Gaussian std)", low=0.0, high=1.0, unit="m")
    ir_dropout: float = key(0.0, "probability an IR reading is lost", low=0.0, high=1.0,
                            unit="probability")
    wheel_sigma: float = key(0.0, "wheel-speed noise, std as a fraction of the command",
                             low=0.0, high=1.0, unit="fraction")
    wheel_slip: float = key(0.0, "probability a wheel slips (drives nothing) for a tick",
                            low=0.0, high=1.0, unit="probability")


@dataclass(frozen=True, kw_only=True)
class TrackingSettings:
    """``[tracking]``: the overhead camera that tells robots where their neighbours are."""

    position_sigma: float = key(0.0, "camera position noise (Gaussian std)", low=0.0,
                                high=1.0, unit="m")
    yaw_sigma: float = key(0.0, "camera heading noise", low=0.0, high=3.2, unit="rad")
    rate: float = key(0.0, "camera frame rate; poses held between frames (0 = every "
                           "tick)", low=0.0, high=1000.0, unit="Hz")
