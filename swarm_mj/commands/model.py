"""``swarm-mj model --robots N --out scene.xml``: write the generated MJCF of an arena.

The file is self-contained (primitives only, no assets) and loads in plain MuJoCo:
``python -m mujoco.viewer --mjcf scene.xml``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from swarm_mj.errors import UserError


def parse_pair(text: str, source: str) -> tuple[float, float]:
    """``"1.7,1.8"`` -> (1.7, 1.8), or ``UserError``."""
    try:
        w, h = (float(v) for v in text.split(","))
    except ValueError:
        raise UserError(source, "", repr(text), "two numbers W,H, e.g. 1.7,1.8") from None
    return (w, h)


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("model", help="write the generated MuJoCo model (MJCF) of an arena",
                       description=__doc__.splitlines()[0])
    p.add_argument("--robots", type=int, required=True, help="number of robots")
    p.add_argument("--fidelity", choices=("planar", "wheeled"), default="planar",
                   help="robot model (default planar)")
    p.add_argument("--arena", default="1.7,1.8", help="arena W,H in metres (default 1.7,1.8)")
    p.add_argument("--ir-range", type=float, default=0.05, help="IR range, m (default 0.05)")
    p.add_argument("--seed", type=int, default=0, help="placement seed (default 0)")
    p.add_argument("--out", type=Path, required=True, help="MJCF file to write")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from swarm_mj.seeding import check_seed, trial_rngs
    from swarm_mj.world import World, WorldConfig

    seed = check_seed(args.seed)
    cfg = WorldConfig(n_robots=args.robots, fidelity=args.fidelity,
                      arena_size=parse_pair(args.arena, "--arena"), ir_range=args.ir_range)
    world = World(cfg, trial_rngs(seed)["placement"])
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(world.spec_xml())
    sensors = world.visual()[0].nsensor
    print(f"wrote {args.out}: {cfg.n_robots} {cfg.fidelity} robots, {sensors} rangefinders, "
          f"{cfg.arena_size[0]:g} x {cfg.arena_size[1]:g} m")
    return 0
