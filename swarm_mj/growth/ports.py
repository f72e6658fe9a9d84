"""Port and robot state codes shared by the whole growth core.

Every agent has, for each port type ``T`` of the genome (``X``, ``Y``, ...), one input port
``T_in`` and one output port ``T_out``. Port states are stored as ``int8`` codes in arrays of
shape ``(N, P)`` (N agents, P port types, in the genome's port order).
"""

from __future__ import annotations

import numpy as np

#: Port state codes.
OPEN, BUSY, CLOSED = 0, 1, 2
#: Names of the port state codes, indexable by code.
STATE_NAMES: tuple[str, ...] = ("open", "busy", "closed")
STATE_CODES: dict[str, int] = {name: code for code, name in enumerate(STATE_NAMES)}

#: Robot (agent colour) state codes, as in the paper's figures; DEAD (an addition: a robot
#: killed by a fault, see ``docs/resilience.md``) is set by the simulator, never by a genome.
ACCEPTING, RECRUITING, INTEGRATED, DEAD = 0, 1, 2, 3
ROBOT_STATE_NAMES: tuple[str, ...] = ("accepting", "recruiting", "integrated", "dead")

#: Value of an undefined gradient.
UNDEFINED = -1


def gradient_name(port_type: str) -> str:
    """Name of the gradient of a port type in genome expressions: ``X`` -> ``x_g``."""
    return f"{port_type.lower()}_g"


def port_names(port_type: str) -> tuple[str, str]:
    """The input and output port names of a port type: ``X`` -> ``("X_in", "X_out")``."""
    return f"{port_type}_in", f"{port_type}_out"


def agent_names(genome, grad, in_state, out_state) -> dict[str, object]:
    """The names the agents' expressions can read, with their values: the genome's
    parameters (ints), and per port type its gradient and its two port states, int64 --
    ``(N,)`` arrays from ``(N, P)`` state arrays, or one agent's numpy scalars from its
    ``(P,)`` rows."""
    env: dict[str, object] = dict(genome.params)
    for k, t in enumerate(genome.port_names):
        env[gradient_name(t)] = grad[..., k].astype(np.int64)
        pin, pout = port_names(t)
        env[pin] = in_state[..., k].astype(np.int64)
        env[pout] = out_state[..., k].astype(np.int64)
    return env
