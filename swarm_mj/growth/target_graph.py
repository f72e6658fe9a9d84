"""Phenotypes of genomes with closing links: the target as a graph, judged by isomorphism.

The links of a genome with closing port types form a graph, not a tree. The tree links
(every non-closing port) are classified against the target's tree first
(``phenotype._classify_tree``: one parent per agent, gradients along every link); then the
whole structure -- a directed graph whose nodes are the agents (attributes: seed or not,
gradients ``(P,)``) and whose edges are the links ``parent -> child`` (attribute: port) --
is compared with the target graph (:func:`target_graph`) with networkx:

* ``match``: the tree part matches and the whole graph is isomorphic to the target,
  respecting the seed, the port of every link and every agent's gradients;
* ``partial``: the whole graph is monomorphic to a subgraph of the target (respecting the
  seed and the ports): some tree or closing links are still to come;
* ``invalid``: the tree part is invalid, a closing link touches an agent outside the tree
  part (or itself), or the graph does not embed into the target.
"""

from __future__ import annotations

import networkx as nx
import numpy as np
from networkx.algorithms.isomorphism import DiGraphMatcher

from swarm_mj.growth.compiled_genome import Genome


def target_graph(tree) -> nx.DiGraph:
    """The target of a :class:`~swarm_mj.growth.phenotype.TargetTree` as a directed graph:
    node k (0 = seed) with ``seed`` and ``grad`` attributes, an edge per tree or closing
    link with its ``port``."""
    g = nx.DiGraph()
    for k in range(len(tree)):
        g.add_node(k, seed=k == 0, grad=tuple(int(v) for v in tree.grad[k]))
    for a, b, p in tree.all_links().tolist():
        g.add_edge(a, b, port=p)
    return g


def structure_graph(links: np.ndarray, grad: np.ndarray, seed_agent: int) -> nx.DiGraph:
    """The grown structure as a directed graph: the seed and every linked agent, with
    ``seed`` and ``grad`` attributes; an edge per link ``(parent, child, port)`` of ``links``
    ``(L, 3)``; ``grad`` is ``(N, P)``."""
    g = nx.DiGraph()
    members = {seed_agent} | {int(a) for a in links[:, :2].ravel()}
    for a in sorted(members):
        g.add_node(a, seed=a == seed_agent, grad=tuple(int(v) for v in grad[a]))
    for a, b, p in links.tolist():
        g.add_edge(a, b, port=p)
    return g


def _same_port(e1: dict, e2: dict) -> bool:
    return e1["port"] == e2["port"]


def _same_role(n1: dict, n2: dict) -> bool:
    return n1["seed"] == n2["seed"]


def _same_node(n1: dict, n2: dict) -> bool:
    return n1["seed"] == n2["seed"] and n1["grad"] == n2["grad"]


def classify_with_loops(genome: Genome, links: np.ndarray, grad: np.ndarray, seed_agent: int,
                        tree, classify_tree) -> str:
    """``match`` / ``partial`` / ``invalid`` of ``links`` ``(L, 3)`` (module docstring);
    ``classify_tree(genome, tree_links, grad, seed_agent, tree)`` judges the tree part."""
    closing = np.isin(links[:, 2], np.asarray(sorted(genome.closing), dtype=np.int64))
    tree_links, loop_links = links[~closing], links[closing]
    tree_result = classify_tree(genome, tree_links, grad, seed_agent, tree)
    if tree_result == "invalid":
        return "invalid"
    members = {seed_agent} | {int(a) for a in tree_links[:, :2].ravel()}
    pairs = set()
    for a, b, _ in loop_links.tolist():
        key = frozenset((a, b))
        if a == b or a not in members or b not in members or key in pairs:
            return "invalid"
        pairs.add(key)
    if not len(loop_links) and not len(tree.closing):
        return tree_result
    agents = structure_graph(links, grad, seed_agent)
    target = target_graph(tree)
    if (tree_result == "match" and len(loop_links) == len(tree.closing)
            and nx.is_isomorphic(agents, target, node_match=_same_node,
                                 edge_match=_same_port)):
        return "match"
    matcher = DiGraphMatcher(target, agents, node_match=_same_role, edge_match=_same_port)
    return "partial" if matcher.subgraph_is_monomorphic() else "invalid"
