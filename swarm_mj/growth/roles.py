"""Roles: a name each agent takes from its own state, so that one genome differentiates
the agents along the structure (a head, pushers, ...). No MuJoCo here.

A genome lists roles as ``[[role]]`` tables (format in ``docs/genome.md``)::

    [[role]]
    name = "head"
    when = "x_g == 0"

    [[role]]
    name = "pusher"
    when = "y_g == yN - 1"

Every step, after the rules, each agent takes the role of the first ``[[role]]`` whose
condition holds on its own state (gradients, ports, parameters -- the names of a rule's
``when``); an agent that meets none has no role. Roles never change ports or gradients:
they are read by the motion controller (``swarm_mj.controller.locomotion``) and shown in
the outputs. Role codes: 0 = no role, k + 1 = ``role_names[k]``.

:func:`assign_roles` evaluates the roles of all agents at once (numpy); each agent's code
depends on its own row only.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from swarm_mj.errors import UserError
from swarm_mj.growth.expr import parse_condition
from swarm_mj.growth.expr_nodes import Node
from swarm_mj.growth.ports import agent_names

#: Role code of an agent that meets no role's condition.
NO_ROLE = 0
_ROLE_KEYS = {"name", "when", "note"}
_NAME_RE = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")


@dataclass(frozen=True)
class RoleRule:
    """``name`` is taken by an agent on which ``when`` holds (first match wins)."""

    name: str
    when: Node
    when_text: str
    code: int  # 1 + index of name in the genome's role_names


#: The most distinct role names a genome may have (codes 1..MAX_ROLES fit in int8).
MAX_ROLES = 126


def parse_roles(data: object, types: Mapping[str, str], src: str
                ) -> tuple[tuple[RoleRule, ...], tuple[str, ...]]:
    """The ``[[role]]`` array of a genome file -> (rules in file order, distinct names in
    order of first appearance). ``types`` are the genome's names (gradients, ports,
    parameters) and their expression types."""
    if data is None:
        return (), ()
    if not isinstance(data, list):
        raise UserError(src, "role", f"{data!r} ({type(data).__name__})",
                        "an array of tables [[role]] with name and when")
    names: list[str] = []
    rules = []
    for r, tab in enumerate(data):
        where = f"role[{r}]"
        if not isinstance(tab, dict):
            raise UserError(src, where, f"{tab!r} ({type(tab).__name__})",
                            "a table with name and when")
        for key in tab:
            if key not in _ROLE_KEYS:
                raise UserError(src, f"{where}.{key}", "an unknown key",
                                f"one of {sorted(_ROLE_KEYS)}")
        name = tab.get("name")
        if not isinstance(name, str) or not _NAME_RE.match(name) or name == "none":
            raise UserError(src, f"{where}.name", repr(name),
                            'a role name made of letters, digits and _, e.g. "head" '
                            '(not "none")')
        when = tab.get("when", "true")
        cond = parse_condition(when, types, src, f"{where}.when")
        if "note" in tab and not isinstance(tab["note"], str):
            raise UserError(src, f"{where}.note", repr(tab["note"]), "a string")
        if name not in names:
            if len(names) >= MAX_ROLES:  # role codes are int8, 0 = no role
                raise UserError(src, f"{where}.name", repr(name),
                                f"at most {MAX_ROLES} distinct role names")
            names.append(name)
        rules.append(RoleRule(name, cond, when, names.index(name) + 1))
    return tuple(rules), tuple(names)


def assign_roles(genome, grad: np.ndarray, in_state: np.ndarray,
                 out_state: np.ndarray) -> np.ndarray:
    """(N,) int8 role codes of all agents from their ``(N, P)`` state arrays."""
    n = grad.shape[0]
    out = np.zeros(n, dtype=np.int8)
    if not genome.roles:
        return out
    env = agent_names(genome, grad, in_state, out_state)
    free = np.ones(n, dtype=bool)
    for rule in genome.roles:
        hit = np.broadcast_to(np.asarray(rule.when.vector(env), dtype=bool), (n,)) & free
        out[hit] = rule.code
        free &= ~hit
    return out


def role_code(genome, name: str) -> int:
    """The code of role ``name`` of ``genome`` (0 if the genome has no such role)."""
    names = tuple(genome.role_names)
    return names.index(name) + 1 if name in names else NO_ROLE
