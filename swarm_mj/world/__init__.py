"""The physical world: PsiSwarm-like robots in a walled arena, in MuJoCo.

    from swarm_mj.world import WorldConfig, World
    world = World(WorldConfig(n_robots=20, fidelity="planar"), rngs["placement"])
    world.step(wheel_speeds)   # (N, 2) rad/s [left, right]; one control period
    world.poses, world.velocities, world.ir_ranges()

See docs/world.md. Importing this package imports no MuJoCo: ``World`` is loaded (with
MuJoCo) on first access, so that the MuJoCo-free modules (``config``, ``robot_specs``,
``object_specs``) serve the experiment config's checks without it.
"""

from swarm_mj.world.config import WorldConfig

__all__ = ["World", "WorldConfig"]


def __getattr__(name: str):
    if name == "World":
        from swarm_mj.world.world import World  # imports MuJoCo

        return World
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
