"""Wheeled motion check: poses of 20 wheeled robots far apart (no collisions) under random
constant wheel commands changed every 0.5 s, 10 s; compare two trees' (or timesteps') runs.

    PYTHONPATH=TREE_A python scripts/wheeled_motion.py run a.npy [--timestep 0.005]
    PYTHONPATH=TREE_B python scripts/wheeled_motion.py run b.npy
    python scripts/wheeled_motion.py compare a.npy b.npy

``run`` saves (101, 20, 3) poses (x, y m; yaw rad) at every 0.1 s tick; ``compare`` prints
the position (cm) and yaw (rad) differences after 1, 5 and 10 s and over the whole run
(docs/performance.md, "A lighter wheeled robot").
"""

from __future__ import annotations

import argparse

import numpy as np


def run(out: str, timestep: float | None) -> None:
    from swarm_mj.world import World, WorldConfig

    cfg = WorldConfig(n_robots=20, fidelity="wheeled", arena_size=(12.0, 12.0), walls=False,
                      timestep=timestep)
    world = World(cfg, np.random.default_rng(0))
    rng = np.random.default_rng(42)
    poses = [world.poses]
    for _ in range(20):
        cmd = rng.uniform(-1, 1, (20, 2)) * world.max_wheel_speed
        for _ in range(5):
            world.step(cmd)
            poses.append(world.poses)
    np.save(out, np.array(poses))


def compare(a_path: str, b_path: str) -> None:
    a, b = np.load(a_path), np.load(b_path)
    dp = np.hypot(a[..., 0] - b[..., 0], a[..., 1] - b[..., 1]) * 100
    dy = np.abs((a[..., 2] - b[..., 2] + np.pi) % (2 * np.pi) - np.pi)
    for t in (10, 50, 100):
        print(f"t = {t / 10:4.1f} s: position cm median {np.median(dp[t]):.2f} "
              f"p90 {np.percentile(dp[t], 90):.2f} max {dp[t].max():.2f}; "
              f"yaw rad median {np.median(dy[t]):.3f} max {dy[t].max():.3f}")
    path = np.hypot(*np.diff(a[..., :2], axis=0).transpose(2, 0, 1)).sum(0)
    print(f"max over the run: {dp.max():.2f} cm, {dy.max():.3f} rad; "
          f"path length median {np.median(path):.2f} m")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("out")
    r.add_argument("--timestep", type=float, default=None)
    c = sub.add_parser("compare")
    c.add_argument("a")
    c.add_argument("b")
    args = p.parse_args()
    if args.cmd == "run":
        run(args.out, args.timestep)
    else:
        compare(args.a, args.b)


if __name__ == "__main__":
    main()
