"""The growth protocol's vocabulary and per-agent records (:mod:`swarm_mj.growth.engine`).

Message kinds (the handshake's, ``GRAD``, and self-repair's ``BEAT`` and ``RELEASE``,
:mod:`swarm_mj.growth.repair`), handshake roles, and the dataclasses an agent keeps about
itself: its links and pending handshake (:class:`AgentLinks`, :class:`Pending`), the row
views of the engine arrays that belong to it (:class:`AgentView`), and what one step did
(:class:`StepReport`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from swarm_mj.growth.ports import UNDEFINED

REQUEST, ACCEPT, REFUSE, CONFIRM, ABORT, GRAD = (
    "REQUEST", "ACCEPT", "REFUSE", "CONFIRM", "ABORT", "GRAD")
BEAT, RELEASE = "BEAT", "RELEASE"  # self-repair's two kinds (swarm_mj.growth.repair)
RESOLUTIONS = (ACCEPT, REFUSE, CONFIRM, ABORT)
NOT_HANDSHAKE = (GRAD, BEAT, RELEASE)
RECRUITER, ACCEPTOR = "recruiter", "acceptor"


@dataclass
class Pending:
    """A handshake in progress: this agent's role, its peer, the port and request id."""

    role: str
    peer: int
    port: int
    rid: int
    since: int  # step it started
    last_tx: int  # step of the last (re)transmission


@dataclass
class AgentLinks:
    """The protocol state of one agent (its own memory; nobody else reads it)."""

    in_links: list[tuple[int, int, int]] = field(default_factory=list)  # (parent, port, rid)
    out_links: list[tuple[int, int, int]] = field(default_factory=list)  # (child, port, rid)
    pending: Pending | None = None
    next_rid: int = 1
    last_rid_from: dict[int, int] = field(default_factory=dict)  # sender -> last request id
    refused_until: dict[int, int] = field(default_factory=dict)  # neighbour -> step
    rr_last: dict[int, int] = field(default_factory=dict)  # port -> last neighbour asked
    port_rr: int = 0  # next port to try first

    def linked_with(self, k: int) -> bool:
        return any(c == k for c, _, _ in self.out_links) or any(
            p == k for p, _, _ in self.in_links)

    def as_tuple(self) -> tuple:
        pend = None if self.pending is None else tuple(vars(self.pending).values())
        return (tuple(self.in_links), tuple(self.out_links), pend, self.next_rid,
                tuple(sorted(self.last_rid_from.items())),
                tuple(sorted(self.refused_until.items())), tuple(sorted(self.rr_last.items())),
                self.port_rr)


@dataclass
class AgentView:
    """The slice of the engine arrays that belongs to one agent (row views, writable)."""

    i: int
    grad: np.ndarray  # (P,)
    in_state: np.ndarray  # (P,)
    out_state: np.ndarray  # (P,)
    in_count: np.ndarray  # (P,)
    out_count: np.ndarray  # (P,)
    in_structure: bool


@dataclass
class StepReport:
    """What one step did: its index, the links committed (parent, child, port index)."""

    step: int
    new_links: list[tuple[int, int, int]]
    events: list[str]
    messages_sent: int
    messages_dropped: int


def child_grad(parent_value: int) -> int:
    """A child's gradient from its parent's: +1, undefined stays undefined."""
    return int(parent_value) + 1 if parent_value >= 0 else UNDEFINED
