"""The growth core: neighbourhoods, ports, links, gradients and genomes (no MuJoCo).

Public API::

    from swarm_mj.growth import (OPEN, BUSY, CLOSED, Graph, pruned_delaunay, complete_graph,
        Genome, load_genome, Medium, Growth, classify, target_structure)

Modules: :mod:`.ports` (state codes), :mod:`.neighbourhood` (graphs), :mod:`.expr`
(expression parser and evaluators), :mod:`.genome` (genome files), :mod:`.medium` (the
lossy radio), :mod:`.engine` (the per-agent growth loop), :mod:`.closing` (closing links between two
agents of the structure: loops), :mod:`.phenotype` (target trees and classification),
:mod:`.target_graph` (targets with loops: graphs, judged by isomorphism). The genome
format and the link protocol are in ``docs/genome.md``.

Beside them: :mod:`.expr_nodes` (the expression nodes and their two evaluators, which
:mod:`.expr` builds), :mod:`.compiled_genome` (the :class:`Genome` a file compiles to, and
applying its rules), :mod:`.agents` (the protocol's message kinds and per-agent records),
:mod:`.handlers` (what one agent does in a step), :mod:`.checks` (the engine's read-only
queries), :mod:`.repair` (self-repair), :mod:`.retriangulate` and
:mod:`.delaunay_kernels` (the flip-repaired Delaunay graph, compiled). Submodules import
each other, never this package.
"""

from swarm_mj.growth.compiled_genome import Genome
from swarm_mj.growth.engine import Growth, StepReport
from swarm_mj.growth.genome import load_genome
from swarm_mj.growth.medium import Medium, Message
from swarm_mj.growth.neighbourhood import CompleteGraph, Graph, complete_graph, pruned_delaunay
from swarm_mj.growth.phenotype import TargetTree, classify, target_structure
from swarm_mj.growth.ports import (
    ACCEPTING,
    BUSY,
    CLOSED,
    DEAD,
    INTEGRATED,
    OPEN,
    RECRUITING,
    ROBOT_STATE_NAMES,
    STATE_NAMES,
    UNDEFINED,
)

__all__ = [
    "OPEN", "BUSY", "CLOSED", "ACCEPTING", "RECRUITING", "INTEGRATED", "DEAD", "UNDEFINED",
    "STATE_NAMES", "ROBOT_STATE_NAMES",
    "Graph", "CompleteGraph", "pruned_delaunay", "complete_graph",
    "Genome", "load_genome", "Medium", "Message", "Growth", "StepReport",
    "classify", "target_structure", "TargetTree",
]
