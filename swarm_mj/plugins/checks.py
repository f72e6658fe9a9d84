"""The example plugins' measures and thresholds, and their multi-seed check
(``make controllers-check``, ``scripts/controllers_check.py``).

==============  ======================================================  ==================
experiment      measure (true positions)                                passes
==============  ======================================================  ==================
aggregation     largest cluster's share of the robots, robots closer    >= 0.9 at some
                than two diameters joined (checked every second)        second <= 120 s
dispersion      share of the robots whose nearest neighbour is at       >= 0.9 at 120 s
                least 0.36 m away (0.9 x the plugin's spacing)
beacon          share of the robots within 1 m of the leader, with the  >= 0.9 at 120 s
                leader >= 1 m from where it started
==============  ======================================================  ==================

A check passes when at least 18 of 20 seeds pass.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
EXPERIMENTS = {name: ROOT / "experiments" / "controllers" / f"{name}.toml"
               for name in ("aggregation", "dispersion", "beacon")}
THRESHOLD = 0.9
REQUIRED = 18  # of 20 seeds


def largest_cluster(xy: np.ndarray, join: float) -> float:
    """The largest cluster's share of the robots: positions (N, 2) m, robots closer than
    ``join`` m joined (transitively)."""
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial.distance import pdist, squareform

    _, label = connected_components(squareform(pdist(xy)) < join, directed=False)
    return float(np.bincount(label).max() / len(xy))


def spread(xy: np.ndarray, distance: float) -> float:
    """The share of the robots (N, 2) m whose nearest neighbour is at least ``distance`` m
    away."""
    from scipy.spatial.distance import pdist, squareform

    d = squareform(pdist(xy))
    np.fill_diagonal(d, np.inf)
    return float(np.mean(d.min(axis=1) >= distance))


def near_leader(xy: np.ndarray, leader: int, radius: float) -> float:
    """The share of the robots (N, 2) m within ``radius`` m of robot ``leader``."""
    return float(np.mean(np.hypot(*(xy - xy[leader]).T) < radius))


def measure(name: str, seed: int, experiment=None) -> dict:
    """Run one seed of example ``name``: ``{seed, value, passed, t}`` (``t``: the second
    aggregation passed; the run's end for the others), plus ``leader_moved`` m (beacon)."""
    from swarm_mj.api import Simulation

    sim = Simulation(experiment or EXPERIMENTS[name], seed)
    join = 4 * sim.trial.world.robot_radius  # two diameters
    start = sim.poses[:, :2]
    best, when = 0.0, None
    while not sim.finished:
        sim.step(10)
        if name == "aggregation":
            value = largest_cluster(sim.poses[:, :2], join)
            if value > best:
                best = value
            if value >= THRESHOLD and when is None:
                when = sim.t
                break
    xy = sim.poses[:, :2]
    out = {"seed": seed, "t": round(sim.t, 1)}
    if name == "aggregation":
        out |= {"value": best, "passed": when is not None and when <= 120.0 + 1e-9}
    elif name == "dispersion":
        value = spread(xy, 0.36)
        out |= {"value": value, "passed": value >= THRESHOLD}
    else:
        leader = sim.cfg.raw["controller"]["leader"]
        moved = float(np.hypot(*(xy[leader] - start[leader])))
        value = near_leader(xy, leader, 1.0)
        out |= {"value": value, "leader_moved": round(moved, 2),
                "passed": value >= THRESHOLD and moved >= 1.0}
    return out


def check(name: str, seeds, log=print) -> bool:
    """Every seed of example ``name``, one line each, then the count: True when at least
    :data:`REQUIRED` of 20 (scaled to ``len(seeds)``) pass."""
    seeds = list(seeds)
    t0 = time.perf_counter()
    rows = [measure(name, s) for s in seeds]
    for r in rows:
        log(f"  {name} seed {r['seed']:3d}: {r['value']:.2f} at t={r['t']:.1f} s"
            + (f", leader moved {r['leader_moved']:.2f} m" if "leader_moved" in r else "")
            + ("" if r["passed"] else "  FAILED"))
    passed = sum(r["passed"] for r in rows)
    need = int(np.ceil(REQUIRED / 20 * len(seeds)))
    log(f"{name}: {passed} of {len(seeds)} seeds pass (need {need}); "
        f"median {np.median([r['value'] for r in rows]):.2f}; "
        f"{time.perf_counter() - t0:.0f} s wall")
    return passed >= need
