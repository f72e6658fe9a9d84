"""The growth engine: genome, link protocol and gradients for N agents, one step at a time.

State (N agents, P port types; row i belongs to agent i and only agent i writes it):

* ``grad``: ``(N, P)`` int32 gradients, -1 = undefined;
* ``in_state``, ``out_state``: ``(N, P)`` int8 port states OPEN/BUSY/CLOSED
  (BUSY = the port holds its capacity of links);
* per agent, an :class:`AgentLinks` record: its committed links, its pending handshake
  (at most one), request ids, round-robin pointer and recent refusals.

One :meth:`Growth.step` is, for every agent: (a) apply the genome to its ports; (b) run the
link protocol on its inbox and neighbour list; (c) read its parent's gradient messages and
send its own gradients to its children. Messages travel through the :class:`Medium` and
only over connections of the graph of the step they are delivered in. This module holds
the state and the step loop; what one agent does in (b) and (c) is in :mod:`.handlers`,
what the engine can say about its state in :mod:`.checks` (both mixins of ``Growth``).

The link protocol (full description in ``docs/genome.md``) is a 3-way handshake with
request ids: ``REQUEST(j->i) -> ACCEPT | REFUSE (i->j) -> CONFIRM | ABORT (j->i)``. The
recruiter j decides: it commits when an ACCEPT arrives while its port is still open, and
aborts on timeout; the acceptor i commits on CONFIRM, drops on ABORT, and retransmits its
ACCEPT until one of them arrives (it never gives up alone, so j committed => i committed
or pending). Every reply is idempotent: j answers a repeated ACCEPT from its record
(CONFIRM if the link exists, else ABORT), i answers a repeated REQUEST with its last answer.
"""

from __future__ import annotations

import numpy as np

from swarm_mj.config.sections import RecruitSettings
from swarm_mj.growth.agents import (
    ABORT,
    ACCEPT,
    BEAT,
    CONFIRM,
    GRAD,
    NOT_HANDSHAKE,
    REFUSE,
    RELEASE,
    REQUEST,
    AgentLinks,
    Pending,
    StepReport,
)
from swarm_mj.growth.checks import GrowthChecks
from swarm_mj.growth.closing import ClosingPorts
from swarm_mj.growth.compiled_genome import Genome
from swarm_mj.growth.handlers import AgentHandlers
from swarm_mj.growth.medium import Medium, Message
from swarm_mj.growth.neighbourhood import Graph
from swarm_mj.growth.ports import (
    ACCEPTING,
    BUSY,
    CLOSED,
    INTEGRATED,
    OPEN,
    RECRUITING,
    STATE_NAMES,
    gradient_name,
)
from swarm_mj.growth.recruit_order import RECRUIT_ORDERS
from swarm_mj.growth.repair import Repair


class Growth(GrowthChecks, AgentHandlers):
    """Programmable network growth of ``n_agents`` agents running ``genome``.

    Args:
        genome: the genome every agent runs.
        n_agents: N >= 1.
        medium: the radio :class:`Medium` (loss, latency, duplication).
        seed_agent: the index of the seed.
        retry: steps between retransmissions; default ``2 * (max latency + 1) + 1``.
        timeout: steps a recruiter waits for a reply before aborting; default ``3 * retry``.
        refuse_memory: steps a recruiter skips a neighbour that refused it; default ``retry``.
        repair_timeout: steps of silence after which a link is given up (self-repair,
            :mod:`.repair`); 0 = no repair (links last for ever).
        recruit: the ``[recruit]`` section (:class:`~swarm_mj.config.sections.RecruitSettings`):
            whom a recruiter asks first (``order``: ``"id"``, round-robin over its
            neighbours in id order, the default; ``"clearance"``, the neighbour farthest
            from the recruiter and from every robot of the structure among its connections,
            :func:`~swarm_mj.growth.recruit_order.clearance_order`; ``"outward"``, the
            neighbour furthest out along its growth direction,
            :func:`~swarm_mj.growth.recruit_order.outward_order`) and ``no_cross`` (it does
            not ask a neighbour whose link would cross a link of one of its connections,
            :func:`~swarm_mj.growth.recruit_order.without_crossings`). Anything but the
            defaults needs ``positions`` in :meth:`step`. Its call keys are the motion's.

    ``silent`` (N,) bool marks agents that neither send nor receive (dead robots, dead
    radios; set with :meth:`silence`): they take no part in any step.
    """

    def __init__(self, genome: Genome, n_agents: int, medium: Medium, seed_agent: int = 0, *,
                 retry: int | None = None,
                 timeout: int | None = None, refuse_memory: int | None = None,
                 repair_timeout: int = 0, recruit: RecruitSettings | None = None):
        n = int(n_agents)
        recruit = RecruitSettings() if recruit is None else recruit
        if recruit.order not in RECRUIT_ORDERS:
            raise ValueError(
                f"recruit.order must be one of {RECRUIT_ORDERS}, got {recruit.order!r}")
        self.recruit_order = recruit.order
        self.recruit_no_cross = bool(recruit.no_cross)
        self._positions: np.ndarray | None = None
        if n < 1:
            raise ValueError(f"n_agents must be >= 1, got {n_agents}")
        if not 0 <= seed_agent < n:
            raise ValueError(f"seed_agent must be in 0..{n - 1}, got {seed_agent}")
        self.genome = genome
        self.n = n
        self.medium = medium
        self.seed_agent = int(seed_agent)
        self._genome_memo: tuple | None = None  # see _apply_genome
        p = genome.n_ports
        self.retry = int(retry) if retry else 2 * (medium.max_latency + 1) + 1
        self.timeout = int(timeout) if timeout else 3 * self.retry
        self.refuse_memory = int(refuse_memory) if refuse_memory else self.retry
        oth, sd = genome.other_init, genome.seed_init
        self.grad = np.tile(np.asarray(oth.grad, dtype=np.int32), (n, 1))
        self.in_state = np.tile(np.asarray(oth.in_state, dtype=np.int8), (n, 1))
        self.out_state = np.tile(np.asarray(oth.out_state, dtype=np.int8), (n, 1))
        self.grad[seed_agent] = sd.grad
        self.in_state[seed_agent] = sd.in_state
        self.out_state[seed_agent] = sd.out_state
        self.in_count = np.zeros((n, p), dtype=np.int32)
        self.out_count = np.zeros((n, p), dtype=np.int32)
        self._in_struct = np.zeros(n, dtype=bool)
        self._in_struct[seed_agent] = True
        self._cap_in = np.asarray(genome.capacity_in, dtype=np.int32)
        self._cap_out = np.asarray(genome.capacity_out, dtype=np.int32)
        self._agents: dict[int, AgentLinks] = {}
        self._closing = ClosingPorts.of(genome)  # closing links: swarm_mj.growth.closing
        # indexes over the records, kept by _handshake (the only writer of links and
        # handshakes), so that a step costs nothing for agents with nothing to do
        self._pending_agents: set[int] = set()  # agents with a pending handshake
        self._parent_agents: set[int] = set()  # agents with at least one out-link
        self._links_cache: np.ndarray | None = None  # links(), until a link is committed
        self.requests_received = np.zeros(n, dtype=bool)
        self.events: list[str] = []
        self.step_count = 0
        self._new_links: list[tuple[int, int, int]] = []
        self._outbox: list[Message] = []
        self.silent = np.zeros(n, dtype=bool)
        self.repair = Repair(repair_timeout) if repair_timeout else None

    # ------------------------------------------------------------------ public state
    @property
    def messages_sent(self) -> int:
        return self.medium.messages_sent

    @property
    def messages_dropped(self) -> int:
        return self.medium.messages_dropped

    def agent(self, i: int) -> AgentLinks:
        """The protocol record of agent ``i`` (created on first use)."""
        rec = self._agents.get(i)
        if rec is None:
            rec = self._agents[i] = AgentLinks()
        return rec

    def links(self) -> np.ndarray:
        """``(L, 3)`` int64 rows ``(parent, child, port index)``, sorted; committed at both ends."""
        if self._links_cache is None:
            self._links_cache = self._links()
        return self._links_cache.copy()

    def _links(self) -> np.ndarray:
        child_side = {(p, i, port) for i, rec in self._agents.items()
                      for p, port, _ in rec.in_links}
        parent_side = {(j, c, port) for j, rec in self._agents.items()
                       for c, port, _ in rec.out_links}
        rows = sorted(child_side & parent_side)
        return np.asarray(rows, dtype=np.int64).reshape(-1, 3)

    def in_structure(self) -> np.ndarray:
        """``(N,)`` bool: the seed, or an agent holding at least one committed link."""
        return self._in_struct.copy()

    def robot_state(self) -> np.ndarray:
        """``(N,)`` int8: ACCEPTING, RECRUITING (in structure, an open output) or INTEGRATED."""
        out = np.full(self.n, ACCEPTING, dtype=np.int8)
        recruiting = (self.out_state == OPEN).any(axis=1)
        out[self._in_struct & recruiting] = RECRUITING
        out[self._in_struct & ~recruiting] = INTEGRATED
        return out

    def live_links(self) -> np.ndarray:
        """:meth:`links` without those that touch a silent agent (``(L, 3)``)."""
        links = self.links()
        if not self.silent.any() or len(links) == 0:
            return links
        keep = ~(self.silent[links[:, 0]] | self.silent[links[:, 1]])
        return links[keep]

    def silence(self, i: int) -> None:
        """Agent ``i`` stops sending and receiving for good (a dead robot or radio)."""
        self.silent[int(i)] = True

    def child_agents(self) -> set[int]:
        """Agents holding at least one in-link."""
        return {i for i, rec in self._agents.items() if rec.in_links}

    def linked_agents(self) -> set[int]:
        """Agents holding at least one link (either side)."""
        return {i for i, rec in self._agents.items() if rec.in_links or rec.out_links}

    def send(self, now: int, kind: str, src: int, dst: int, port: int, rid: int, value=0):
        """Hand one message from ``src`` to the medium."""
        self._send(now, kind, src, dst, port, rid, value)

    def reset_agent(self, i: int) -> None:
        """Agent ``i`` takes the genome's initial state of a non-seed agent (no links)."""
        oth = self.genome.other_init
        self.grad[i] = oth.grad
        self.in_state[i] = oth.in_state
        self.out_state[i] = oth.out_state
        self.in_count[i] = 0
        self.out_count[i] = 0
        self._in_struct[i] = False

    def links_changed(self, i: int) -> None:
        """Keep the indexes over the records right after agent ``i``'s links changed."""
        me = self.agent(i)
        if me.pending is None:
            self._pending_agents.discard(i)
        if not me.out_links:
            self._parent_agents.discard(i)
        self._links_cache = None

    def state_bytes(self) -> bytes:
        """A deterministic serialisation of the whole growth state (for hashing)."""
        agents = tuple((i, rec.as_tuple()) for i, rec in sorted(self._agents.items()))
        state = (self.step_count, agents, self.medium.state_tuple(),
                 self.medium.messages_sent, self.medium.messages_dropped)
        if self.repair is not None or self.silent.any():  # faults on: their state too
            rep = None if self.repair is None else self.repair.state_tuple()
            state += (tuple(np.flatnonzero(self.silent).tolist()), rep)
        head = repr(state).encode()
        return b"".join([head, self.grad.tobytes(), self.in_state.tobytes(),
                         self.out_state.tobytes(), self._in_struct.tobytes()])

    # ------------------------------------------------------------------ stepping
    def step(self, graph: Graph, positions: np.ndarray | None = None) -> StepReport:
        """Advance every agent by one step on the connections ``graph``.

        ``positions`` (N, 2) m: where the agents are; used only by a ``recruit`` order other
        than ``"id"`` and by ``no_cross``, where each recruiter reads the positions of its
        own connections (relative to itself, as its range-and-bearing sensing gives them)."""
        if graph.n != self.n:
            raise ValueError(f"graph has {graph.n} agents, growth has {self.n}")
        if self.recruit_order != "id" or self.recruit_no_cross:
            if positions is None:
                what = (f"recruit_order {self.recruit_order!r}" if self.recruit_order != "id"
                        else "recruit_no_cross")
                raise ValueError(f"{what} needs positions")
            self._positions = np.asarray(positions, dtype=float)[:, :2]
        now = self.step_count
        sent0, dropped0 = self.medium.messages_sent, self.medium.messages_dropped
        before = (self.grad.copy(), self.in_state.copy(), self.out_state.copy())
        self.events = []
        self._new_links = []
        self.requests_received[:] = False
        inbox = self.medium.deliver(now, graph)
        if self.silent.any():  # a silent agent receives nothing
            inbox = {i: msgs for i, msgs in inbox.items() if not self.silent[i]}
        if self.repair is not None:
            for i in sorted(inbox):
                for m in inbox[i]:
                    if m.kind in (BEAT, RELEASE):
                        self.repair.on_message(self, i, m.kind, m.src, m.port, now)

        # (a) genome -> ports
        self._apply_genome()

        # (b) link protocol, for the agents that have something to do
        members = np.flatnonzero(self._in_struct & ~self.silent)  # (few) rows to look at
        recruiters = members[(self.out_state[members] == OPEN).any(axis=1)]
        active = set(recruiters.tolist())
        active.update(i for i, msgs in inbox.items()
                      if any(m.kind not in NOT_HANDSHAKE for m in msgs))
        active.update(i for i in self._pending_agents if not self.silent[i])
        for i in sorted(active):
            msgs = [m for m in inbox.get(i, ()) if m.kind not in NOT_HANDSHAKE]
            self._handshake(i, now, msgs, graph.neighbours(i))

        # (c) gradients
        grad_agents = {i for i, msgs in inbox.items() if any(m.kind == GRAD for m in msgs)}
        grad_agents.update(i for i in self._parent_agents if not self.silent[i])
        for i in sorted(grad_agents):
            self._gradients(i, now, [m for m in inbox.get(i, ()) if m.kind == GRAD])

        # self-repair: heartbeats to parents, then links silent too long are given up
        if self.repair is not None:
            self.repair.beats(self, now)
            self.repair.check(self, now)

        self._log_changes(before)
        self.step_count += 1
        return StepReport(now, list(self._new_links), list(self.events),
                          self.medium.messages_sent - sent0,
                          self.medium.messages_dropped - dropped0)

    def _apply_genome(self) -> None:
        """``genome.apply_all`` on every agent. It is a pure function of each agent's
        gradients and port states and of the genome: a step whose states are all those of
        the last call's input gets the last call's output without evaluating the rules
        (most steps, once a structure settles: 60 % of the bench's first 60 ticks, 82 % of
        a fig5_creature trial)."""
        g, arrays = self.genome, (self.grad, self.in_state, self.out_state)
        key = (g, tuple(g.params.items()), b"".join(a.tobytes() for a in arrays))
        memo = self._genome_memo
        if (memo is not None and memo[0][0] is g and memo[0][1] == key[1]
                and memo[0][2] == key[2]):
            for a, out in zip(arrays, memo[1], strict=True):
                a[...] = out
            return
        g.apply_all(*arrays)
        self._genome_memo = (key, tuple(a.copy() for a in arrays))

    def run(self, graph: Graph, max_steps: int) -> int:
        """Step on a static ``graph`` until quiescent or ``max_steps``; returns steps taken."""
        for k in range(max_steps):
            self.step(graph)
            if self.quiescent(graph):
                return k + 1
        return max_steps

    def _log_changes(self, before) -> None:
        g0, i0, o0 = before
        names = self.genome.port_names
        for arr0, arr, suffix in ((i0, self.in_state, "_in"), (o0, self.out_state, "_out")):
            for a, p in zip(*np.nonzero(arr0 != arr), strict=True):
                self.events.append(f"port {a} {names[p]}{suffix} {STATE_NAMES[arr0[a, p]]}->"
                                   f"{STATE_NAMES[arr[a, p]]}")
        for a, p in zip(*np.nonzero(g0 != self.grad), strict=True):
            self.events.append(f"grad {a} {gradient_name(names[p])} {g0[a, p]}->"
                               f"{self.grad[a, p]}")


# (the records and message kinds live in agents.py; importable from here as before)
__all__ = ["Growth", "StepReport", "AgentLinks", "Pending", "OPEN", "BUSY", "CLOSED",
           "REQUEST", "ACCEPT", "REFUSE", "CONFIRM", "ABORT"]
