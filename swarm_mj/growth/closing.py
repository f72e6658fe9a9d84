"""Closing links: links between two agents that are both already in the structure.

A genome declares some of its port types *closing* (``[genome] closing``, format in
``docs/genome.md``). A link on a closing port type ``C`` joins ``C_out`` of a recruiter j
to ``C_in`` of an acceptor i like any other link, with three differences:

* the acceptor accepts a ``REQUEST`` on ``C`` only if it is itself in the structure (the
  seed, or holding a committed link) and the port's acceptance condition holds: a bool
  expression on the acceptor's own state in which the name ``peer`` is the recruiter's
  gradient ``c_g`` (the value its ``REQUEST`` carries);
* no gradient travels along a closing link (``c_g`` is set by rules only), so an agent
  with a tree link and a closing link keeps one parent for every gradient;
* the target structure does not spawn children on a closing port: it links agents of the
  target tree instead (:func:`derive_closing_links`).

Everything an agent decides here it decides from its own state and from what the
recruiter sent: the protocol (and its guarantees) is unchanged.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from swarm_mj.errors import UserError
from swarm_mj.growth.expr import parse_condition
from swarm_mj.growth.expr_nodes import INT, Node
from swarm_mj.growth.ports import BUSY, OPEN, agent_names

#: The name of the recruiter's gradient in an acceptance condition.
PEER = "peer"


def parse_closing(spec: object, ports: tuple[str, ...], types: Mapping[str, str], src: str,
                  params: Mapping[str, int]) -> dict[int, Node]:
    """``[genome] closing`` -> {port index: acceptance condition}.

    ``spec`` is absent (no closing port), a list of port type names (condition ``true``)
    or a table ``{C = "condition"}``. ``types`` are the genome's names and their types.
    """
    if spec is None:
        return {}
    if isinstance(spec, list):
        spec = {name: "true" for name in spec}
    if not isinstance(spec, dict):
        raise UserError(src, "genome.closing", f"{spec!r} ({type(spec).__name__})",
                        'a list of port types like ["C"] or a table {C = "condition"}')
    if PEER in params:
        raise UserError(src, f"parameters.{PEER}", "a parameter named 'peer'",
                        "another name (in a closing condition, peer is the recruiter's "
                        "gradient)")
    cond_types = dict(types)
    cond_types[PEER] = INT
    out: dict[int, Node] = {}
    for name, text in spec.items():
        where = f"genome.closing.{name}"
        if name not in ports:
            raise UserError(src, where, "an unknown port type", f"one of {list(ports)}")
        out[ports.index(name)] = parse_condition(
            text, cond_types, src, where, "an acceptance condition string, e.g. \"peer == 0\"")
    if len(out) == len(ports):
        raise UserError(src, "genome.closing", "every port type closing",
                        "at least one port type that grows the tree")
    return out


def agent_env(genome, grad: np.ndarray, in_state: np.ndarray, out_state: np.ndarray,
              peer: int) -> dict[str, object]:
    """The names of one agent's acceptance condition: parameters, its gradients and port
    states (rows of shape ``(P,)``), and ``peer``."""
    env = agent_names(genome, grad, in_state, out_state)
    env[PEER] = int(peer)
    return env


@dataclass
class ClosingPorts:
    """The closing port types of a genome, as the engine uses them.

    Attributes:
        mask: ``(P,)`` bool, True for a closing port type.
    """

    genome: object
    mask: np.ndarray

    @classmethod
    def of(cls, genome) -> ClosingPorts:
        mask = np.zeros(genome.n_ports, dtype=bool)
        for p in genome.closing:
            mask[p] = True
        return cls(genome, mask)

    @property
    def any(self) -> bool:
        return bool(self.mask.any())

    def carries_gradient(self, port: int) -> bool:
        """Whether a link on ``port`` propagates its gradient (tree links only)."""
        return not self.mask[port]

    def accepts(self, port: int, in_structure: bool, grad: np.ndarray, in_state: np.ndarray,
                out_state: np.ndarray, peer: int) -> bool:
        """Whether an acceptor may accept a request on ``port`` (True for tree ports).

        For a closing port: the acceptor is in the structure and its condition holds with
        ``peer`` = the recruiter's gradient on ``port``. Rows are the acceptor's, ``(P,)``.
        """
        if not self.mask[port]:
            return True
        if not in_structure:
            return False
        cond = self.genome.closing[port]
        return bool(cond.vector(agent_env(self.genome, grad, in_state, out_state, peer)))

    def open_pair(self, graph, grad: np.ndarray, in_state: np.ndarray, out_state: np.ndarray,
                  in_structure: np.ndarray, linked) -> bool:
        """Whether a closing link could still be asked for and accepted on ``graph``:
        j in the structure with an open closing ``C_out``, a neighbour i (not linked with j)
        in the structure with an open ``C_in`` whose condition accepts j's gradient.

        Arrays ``(N, P)`` and ``in_structure`` ``(N,)``; ``linked(j, i)`` -> bool.
        """
        for p in np.flatnonzero(self.mask):
            p = int(p)
            for j in np.flatnonzero(in_structure & (out_state[:, p] == OPEN)):
                j = int(j)
                for i in graph.neighbours(j):
                    i = int(i)
                    if (in_state[i, p] == OPEN and in_structure[i] and not linked(j, i)
                            and self.accepts(p, True, grad[i], in_state[i], out_state[i],
                                             int(grad[j, p]))):
                        return True
        return False


def closing_candidates(genome, grads: list[np.ndarray], ins: list[np.ndarray],
                       outs: list[np.ndarray], linked: set[frozenset[int]]
                       ) -> list[tuple[int, int, int]]:
    """Every ``(j, i, port)`` of target nodes that a closing link could join: j's closing
    ``C_out`` and i's ``C_in`` open, i != j, not linked yet, i's condition accepting j."""
    rows = []
    for p, cond in sorted(genome.closing.items()):
        recruiters = [j for j in range(len(outs)) if outs[j][p] == OPEN]
        if not recruiters:
            continue
        acceptors = [i for i in range(len(ins)) if ins[i][p] == OPEN]
        for j in recruiters:
            for i in acceptors:
                if i == j or frozenset((i, j)) in linked:
                    continue
                env = agent_env(genome, grads[i], ins[i], outs[i], int(grads[j][p]))
                if cond.vector(env):
                    rows.append((j, i, p))
    return rows


def derive_closing_links(genome, grads: list[np.ndarray], ins: list[np.ndarray],
                         outs: list[np.ndarray], tree_links: list[tuple[int, int, int]]
                         ) -> list[tuple[int, int, int]]:
    """The closing links ``(j, i, port)`` of a target tree, whose settled node states are
    ``grads``, ``ins``, ``outs`` (lists of ``(P,)`` rows, updated in place: ports that
    reach their capacity become BUSY).

    The closing links are every candidate pair (:func:`closing_candidates`); growth makes
    them all only when no choice is left to the order of events, so the target is
    underivable (:class:`UserError`) when a node has more candidates than the capacity of
    its port, or two candidates join the same two nodes.
    """
    linked = {frozenset((a, b)) for a, b, _ in tree_links}
    rows = closing_candidates(genome, grads, ins, outs, linked)
    names = genome.port_names
    where = "genome.closing"
    pairs: set[frozenset[int]] = set()
    out_n: dict[tuple[int, int], int] = {}
    in_n: dict[tuple[int, int], int] = {}
    for j, i, p in rows:
        key = frozenset((i, j))
        if key in pairs:
            raise UserError(genome.source, where, f"target agents {j} and {i} that two "
                            "closing ports could link", "a genome whose closing links "
                            "are decided (one closing port per pair of agents)")
        pairs.add(key)
        out_n[(j, p)] = out_n.get((j, p), 0) + 1
        in_n[(i, p)] = in_n.get((i, p), 0) + 1
    for (j, p), n in sorted(out_n.items()):
        if n > genome.capacity_out[p]:
            raise UserError(genome.source, where, f"{n} target agents that could accept "
                            f"agent {j}'s {names[p]}_out (capacity "
                            f"{genome.capacity_out[p]})", "a genome whose closing links are "
                            "decided (at most capacity candidates per closing port)")
    for (i, p), n in sorted(in_n.items()):
        if n > genome.capacity_in[p]:
            raise UserError(genome.source, where, f"{n} target agents that could link to "
                            f"agent {i}'s {names[p]}_in (capacity {genome.capacity_in[p]})",
                            "a genome whose closing links are decided (at most capacity "
                            "candidates per closing port)")
    for (j, p), n in out_n.items():
        if n >= genome.capacity_out[p]:
            outs[j][p] = BUSY
    for (i, p), n in in_n.items():
        if n >= genome.capacity_in[p]:
            ins[i][p] = BUSY
    return sorted(rows)
