"""swarm_mj: Morphogenetic Engineering of branched structures in a flock of wheeled robots.

Subpackages:
    growth   the growth core: neighbourhoods, ports, links, gradients, genomes (no MuJoCo)
    world    the MuJoCo world: robot models, arena builder, stepping API, IR ray cast
    observe  sinks that watch a run: rerun recordings, videos, pictures
    commands the ``swarm-mj`` sub-commands
"""

__version__ = "0.1.0"
