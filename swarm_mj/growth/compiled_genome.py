"""A compiled genome (what :func:`~swarm_mj.growth.genome.compile_genome` makes of a genome
file), and applying its rules to agents.

Applying the genome to an agent runs every rule in file order; a rule whose condition holds
(on the state left by the rules before it) runs its actions in order. An action never
changes a busy port, and never makes a port busy (only links do).

One evaluator, :meth:`Genome.apply_all` (numpy, all agents at once); an agent's result
depends on its own row only, so one agent is a one-row slice (as the phenotype applies it).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from swarm_mj.growth.expr import Action
from swarm_mj.growth.expr_nodes import Node
from swarm_mj.growth.ports import BUSY, agent_names, gradient_name, port_names
from swarm_mj.growth.roles import RoleRule


@dataclass(frozen=True)
class AgentInit:
    """Initial state of an agent: gradients and port states, each shape ``(P,)``."""

    grad: tuple[int, ...]
    in_state: tuple[int, ...]
    out_state: tuple[int, ...]


@dataclass(frozen=True)
class Rule:
    """One clause: ``when`` (a bool expression) -> ``do`` (actions, applied in order)."""

    when: Node
    do: tuple[Action, ...]
    when_text: str
    where: str  # e.g. "rule[2]"


@dataclass
class Genome:
    """A validated genome.

    Attributes:
        name: the genome's name (``[genome] name``).
        source: the file it was read from.
        port_names: the port types, e.g. ``("X", "Y")``; index k is column k of the
            ``(N, P)`` arrays of the engine.
        params: parameter values after overrides, e.g. ``{"xN": 5, "yN": 3}``.
        capacity_in, capacity_out: ``(P,)`` maximum links per input / output port.
        seed_init, other_init: initial states of the seed and of every other agent.
        rules: the clauses, in file order.
        closing: port index -> acceptance condition, for the closing port types
            (``swarm_mj.growth.closing``); empty for a genome that grows trees.
        roles, role_names: the ``[[role]]`` rules and their distinct names
            (``swarm_mj.growth.roles``); empty for a genome without roles.
    """

    name: str
    source: str
    port_names: tuple[str, ...]
    params: dict[str, int]
    capacity_in: tuple[int, ...]
    capacity_out: tuple[int, ...]
    seed_init: AgentInit
    other_init: AgentInit
    rules: tuple[Rule, ...] = field(default_factory=tuple)
    closing: dict[int, Node] = field(default_factory=dict)
    roles: tuple[RoleRule, ...] = field(default_factory=tuple)  # growth/roles.py
    role_names: tuple[str, ...] = field(default_factory=tuple)

    @property
    def n_ports(self) -> int:
        return len(self.port_names)

    @property
    def gradient_names(self) -> tuple[str, ...]:
        return tuple(gradient_name(p) for p in self.port_names)

    # ------------------------------------------------------------------ evaluation
    def apply_all(self, grad: np.ndarray, in_state: np.ndarray, out_state: np.ndarray) -> None:
        """Apply the genome to every agent at once, in place; arrays of shape ``(N, P)``.

        Each agent's row is a function of its own row and the genome's parameters only
        (tested): one agent is ``apply_all(grad[None], in_state[None], out_state[None])``.
        Gradients wrap to int32.
        """
        n = grad.shape[0]
        env = agent_names(self, grad, in_state, out_state)
        for rule in self.rules:
            mask = np.broadcast_to(np.asarray(rule.when.vector(env), dtype=bool), (n,))
            if not mask.any():
                continue
            for act in rule.do:
                val = np.broadcast_to(np.asarray(act.value.vector(env), dtype=np.int64), (n,))
                cur = env[act.target]
                if act.kind == "gradient":
                    env[act.target] = np.where(mask, _wrap32_array(val), cur)
                else:
                    ok = mask & (cur != BUSY) & (val != BUSY)
                    env[act.target] = np.where(ok, val, cur)
        for k, t in enumerate(self.port_names):
            grad[:, k] = env[gradient_name(t)]
            pin, pout = port_names(t)
            in_state[:, k] = env[pin]
            out_state[:, k] = env[pout]


def _wrap32_array(v: np.ndarray) -> np.ndarray:
    return v.astype(np.int32).astype(np.int64)
