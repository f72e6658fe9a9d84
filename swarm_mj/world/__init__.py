"""The physical world: PsiSwarm-like robots in a walled arena, in MuJoCo.

    from swarm_mj.world import WorldConfig, World
    world = World(WorldConfig(n_robots=20, fidelity="planar"), rngs["placement"])
    world.step(wheel_speeds)   # (N, 2) rad/s [left, right]; one control period
    world.poses, world.velocities, world.ir_ranges()

See docs/world.md. Importing this package imports MuJoCo.
"""

from swarm_mj.world.config import WorldConfig
from swarm_mj.world.world import World

__all__ = ["World", "WorldConfig"]
