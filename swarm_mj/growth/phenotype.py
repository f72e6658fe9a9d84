"""Phenotypes: the target tree a genome encodes, and classifying a grown structure against it.

:func:`target_structure` expands the genome symbolically, without any graph: the root is
the seed; every node's state is settled by applying the genome until nothing changes (its
in-link gradient re-imposed from its parent after every application, as propagation does);
each open output port below capacity then spawns children (in the initial "other" state,
linked on that port, gradient = parent's + 1) until the port is full; the node is settled
again (its genome may react to busy ports) and the process repeats, breadth first.

:func:`classify` compares links ``(L, 3)`` rows ``(parent, child, port)`` and gradients
``(N, P)`` with that tree:

* ``match``: the links form one tree rooted at the seed that is isomorphic to the target as
  a rooted, port-labelled tree, and every structure agent has the gradients of its node;
* ``partial``: the links form a tree rooted at the seed that embeds into the target
  (rooted, port-labelled), with the gradients right along every link (the parent's and
  the child's gradient on the link's port are those of their target nodes);
* ``invalid``: anything else (two parents, a cycle, links not connected to the seed, a
  wrong port, a wrong gradient).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field

import numpy as np

from swarm_mj.errors import UserError
from swarm_mj.growth.closing import derive_closing_links
from swarm_mj.growth.compiled_genome import Genome
from swarm_mj.growth.ports import BUSY, OPEN, UNDEFINED

MAX_TARGET_NODES = 100_000
_MAX_SETTLE = 1000


@dataclass
class TargetTree:
    """The target structure of a genome, nodes in breadth-first order (node 0 = seed).

    Attributes:
        parent: ``(M,)`` int64 parent node, -1 for the root.
        port: ``(M,)`` int64 port index of the link to the parent, -1 for the root.
        grad: ``(M, P)`` int32 settled gradients of every node.
        children: per node, the list of ``(port, child node)`` (tree links).
        closing: ``(K, 3)`` int64 closing links ``(recruiter node, acceptor node, port)``
            between nodes of the tree (genomes with closing ports; empty otherwise).
    ``len(tree)`` is the number of agents of the finished structure.
    """

    parent: np.ndarray
    port: np.ndarray
    grad: np.ndarray
    children: list[list[tuple[int, int]]]
    port_names: tuple[str, ...]
    closing: np.ndarray = field(default_factory=lambda: np.zeros((0, 3), dtype=np.int64))

    def __len__(self) -> int:
        return len(self.parent)

    def links(self) -> np.ndarray:
        """``(M - 1, 3)`` rows ``(parent node, child node, port)``: the tree links."""
        rows = [(int(self.parent[k]), k, int(self.port[k])) for k in range(1, len(self))]
        return np.asarray(rows, dtype=np.int64).reshape(-1, 3)

    def all_links(self) -> np.ndarray:
        """``(M - 1 + K, 3)`` rows: the tree links, then the closing links."""
        return np.concatenate([self.links(), self.closing]).astype(np.int64)

    def depth(self) -> int:
        d = np.zeros(len(self), dtype=np.int64)
        for k in range(1, len(self)):
            d[k] = d[self.parent[k]] + 1
        return int(d.max()) if len(d) else 0


def _child_grad(v: int) -> int:
    return v + 1 if v >= 0 else UNDEFINED


def target_structure(genome: Genome, max_nodes: int = MAX_TARGET_NODES) -> TargetTree:
    """The target tree of ``genome`` (module docstring); raises :class:`UserError` when the
    genome grows more than ``max_nodes`` agents or an agent's rules never settle."""
    key = (max_nodes, tuple(sorted(genome.params.items())))
    cached = getattr(genome, "_target_cache", None)
    if cached is not None and cached[0] == key:
        return cached[1]
    p = genome.n_ports
    cap_in = np.asarray(genome.capacity_in)
    cap_out = np.asarray(genome.capacity_out)
    grads: list[np.ndarray] = []
    ins: list[np.ndarray] = []
    outs: list[np.ndarray] = []
    out_count: list[np.ndarray] = []
    parent: list[int] = []
    port: list[int] = []
    children: list[list[tuple[int, int]]] = []

    def new_node(init, par: int, prt: int) -> int:
        grads.append(np.asarray(init.grad, dtype=np.int32).copy())
        ins.append(np.asarray(init.in_state, dtype=np.int8).copy())
        outs.append(np.asarray(init.out_state, dtype=np.int8).copy())
        out_count.append(np.zeros(p, dtype=np.int64))
        parent.append(par)
        port.append(prt)
        children.append([])
        k = len(parent) - 1
        if par >= 0:
            ins[k][prt] = BUSY if cap_in[prt] <= 1 else ins[k][prt]
            grads[k][prt] = _child_grad(int(grads[par][prt]))
        if len(parent) > max_nodes:
            raise UserError(genome.source, "rule", f"a target structure of more than "
                            f"{max_nodes} agents", "a genome whose growth stops")
        return k

    def settle(k: int) -> None:
        for _ in range(_MAX_SETTLE):
            before = (grads[k].copy(), ins[k].copy(), outs[k].copy())
            genome.apply_all(grads[k][None], ins[k][None], outs[k][None])  # one agent
            if parent[k] >= 0:
                grads[k][port[k]] = _child_grad(int(grads[parent[k]][port[k]]))
            if all(np.array_equal(a, b) for a, b in zip(before, (grads[k], ins[k], outs[k]),
                                                        strict=True)):
                return
        raise UserError(genome.source, "rule", "rules that never settle on one agent",
                        "rules that reach a fixed point")

    new_node(genome.seed_init, -1, -1)
    queue = deque([0])
    while queue:
        k = queue.popleft()
        spawned: list[int] = []
        while True:
            settle(k)
            opened = [q for q in range(p) if outs[k][q] == OPEN and out_count[k][q] < cap_out[q]
                      and q not in genome.closing]
            if not opened:
                break
            for q in opened:
                while out_count[k][q] < cap_out[q]:
                    c = new_node(genome.other_init, k, q)
                    children[k].append((q, c))
                    spawned.append(c)
                    out_count[k][q] += 1
                outs[k][q] = BUSY
        for c in spawned:  # the parent's settled gradient is the one they inherit
            grads[c][port[c]] = _child_grad(int(grads[k][port[c]]))
            queue.append(c)
    closing = np.zeros((0, 3), dtype=np.int64)
    if genome.closing:
        closing = _close_target(genome, grads, ins, outs, parent, port, settle)
    tree = TargetTree(np.asarray(parent, dtype=np.int64), np.asarray(port, dtype=np.int64),
                      np.asarray(grads, dtype=np.int32).reshape(-1, p), children,
                      genome.port_names, closing)
    genome._target_cache = (key, tree)  # type: ignore[attr-defined]
    return tree


def _close_target(genome: Genome, grads, ins, outs, parent, port, settle) -> np.ndarray:
    """The closing links of a settled target tree: rounds of ``derive_closing_links``
    (every candidate pair links), the nodes settled again after each round (their rules may
    open more closing ports once some are linked), until no candidate is left. Settling
    must never open a tree port (more agents). Raises :class:`UserError` otherwise."""
    done = [(parent[k], k, port[k]) for k in range(1, len(parent))]
    rows: list[tuple[int, int, int]] = []
    for _ in range(len(parent) * genome.n_ports + 1):
        new = derive_closing_links(genome, grads, ins, outs, done)
        if not new:
            break
        rows += new
        done += new
        for k in range(len(parent)):  # breadth-first order: parents before children
            settle(k)
        for k in range(len(parent)):
            for q in range(genome.n_ports):
                if outs[k][q] == OPEN and q not in genome.closing:
                    raise UserError(genome.source, "genome.closing", f"target agent {k} "
                                    f"opening {genome.port_names[q]}_out after closing links",
                                    "closing links that end the growth")
    return np.asarray(sorted(rows), dtype=np.int64).reshape(-1, 3)


def classify(genome: Genome, links: np.ndarray, grad: np.ndarray, seed_agent: int = 0,
             target: TargetTree | None = None) -> str:
    """``"match"``, ``"partial"`` or ``"invalid"`` (module docstring).

    Args:
        genome: the genome the agents ran.
        links: ``(L, 3)`` rows ``(parent, child, port index)``.
        grad: ``(N, P)`` gradients of all agents.
        seed_agent: the seed's index.
        target: the genome's target tree, if already computed.
    """
    tree = target if target is not None else target_structure(genome)
    links = np.asarray(links, dtype=np.int64).reshape(-1, 3)
    grad = np.asarray(grad)
    if genome.closing:  # loops: the tree part, then the whole graph (target_graph.py)
        from swarm_mj.growth.target_graph import classify_with_loops

        return classify_with_loops(genome, links, grad, seed_agent, tree, _classify_tree)
    return _classify_tree(genome, links, grad, seed_agent, tree)


def _classify_tree(genome: Genome, links: np.ndarray, grad: np.ndarray, seed_agent: int,
                   tree: TargetTree) -> str:
    """:func:`classify` for tree links ``(L, 3)`` against the target's tree links."""
    n_ports = genome.n_ports
    kids: dict[int, list[tuple[int, int]]] = {}
    has_parent: dict[int, tuple[int, int]] = {}
    for par, child, prt in links.tolist():
        if not 0 <= prt < n_ports or child == seed_agent or child in has_parent:
            return "invalid"
        has_parent[child] = (par, prt)
        kids.setdefault(par, []).append((prt, child))
    # every linked agent reachable from the seed: one tree
    reached = {seed_agent}
    stack = [seed_agent]
    while stack:
        a = stack.pop()
        for _, c in kids.get(a, ()):
            if c in reached:
                return "invalid"
            reached.add(c)
            stack.append(c)
    if len(reached) != len(has_parent) + 1:
        return "invalid"

    memo: dict[tuple[int, int], dict[int, int] | None] = {}

    def embed(a: int, t: int) -> dict[int, int] | None:
        """A mapping agent -> node of a's subtree into t's subtree, or None."""
        key = (a, t)
        if key in memo:
            return memo[key]
        memo[key] = None
        result: dict[int, int] | None = {a: t}
        by_port: dict[int, list[int]] = {}
        for prt, c in kids.get(a, ()):
            by_port.setdefault(prt, []).append(c)
        for prt, acs in by_port.items():
            tcs = [tc for q, tc in tree.children[t] if q == prt]
            if len(acs) > len(tcs):
                result = None
                break
            # the links' gradients: parent's and child's on the link's port
            acs_ok = []
            for ac in acs:
                if grad[a, prt] != tree.grad[t, prt]:
                    return None
                acs_ok.append(ac)
            assign = _match(acs_ok, tcs, lambda ac, tc, prt=prt: (
                grad[ac, prt] == tree.grad[tc, prt] and embed(ac, tc) is not None))
            if assign is None:
                result = None
                break
            for ac, tc in assign.items():
                result.update(embed(ac, tc))
        memo[key] = result
        return result

    mapping = embed(seed_agent, 0)
    if mapping is None:
        return "invalid"
    if len(mapping) == len(tree):
        ok = all(np.array_equal(grad[a], tree.grad[t]) for a, t in mapping.items())
        if ok:
            return "match"
        return "partial"
    return "partial"


def _match(left: list[int], right: list[int], fits) -> dict[int, int] | None:
    """An injective assignment left -> right with ``fits(l, r)`` (Kuhn's algorithm)."""
    if len(left) == 1 and len(right) == 1:
        return {left[0]: right[0]} if fits(left[0], right[0]) else None
    owner: dict[int, int] = {}

    def augment(lv: int, seen: set[int]) -> bool:
        for rv in right:
            if rv in seen or not fits(lv, rv):
                continue
            seen.add(rv)
            if rv not in owner or augment(owner[rv], seen):
                owner[rv] = lv
                return True
        return False

    for lv in left:
        if not augment(lv, set()):
            return None
    return {lv: rv for rv, lv in owner.items()}
