"""swarm_mj: Morphogenetic Engineering of branched structures in a flock of wheeled robots.

Subpackages:
    growth   the growth core: neighbourhoods, ports, links, gradients, genomes (no MuJoCo)
    world    the MuJoCo world: robot models, arena builder, stepping API, IR ray cast
    observe  sinks that watch a run: rerun recordings, videos, pictures
    commands the ``swarm-mj`` sub-commands
    plugins  controller plugins: the ``[controller]`` section, the local view, examples
    api      the Python API (re-exported here, imported on first use): load, Simulation,
             run, sweep
"""

__version__ = "0.1.0"

_API = ("Simulation", "load", "run", "sweep")


def __getattr__(name: str):
    """``swarm_mj.load`` etc.: :mod:`swarm_mj.api`, imported on first use (so that
    ``import swarm_mj`` stays cheap)."""
    if name in _API:
        # by name, not an import statement: the API sits on top of the whole package
        # (whose modules import ``swarm_mj`` for its constants), and this package's
        # __init__ has finished long before anyone asks for ``swarm_mj.load``
        import importlib

        return getattr(importlib.import_module("swarm_mj.api"), name)
    raise AttributeError(f"module 'swarm_mj' has no attribute {name!r}")
