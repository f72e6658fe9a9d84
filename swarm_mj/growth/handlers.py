"""What one agent does in one step of a :class:`~swarm_mj.growth.engine.Growth`, from its
inbox and its neighbour list: (b) the link protocol (the replies that resolve its
handshake, the requests it answers, retransmission and timeout, then recruiting one
neighbour on an open out-port) and (c) its gradients (its parents' in, its own out to its
children). The protocol itself is described in :mod:`swarm_mj.growth.engine` and
``docs/genome.md``.

A mixin of ``Growth``: each handler reads and writes agent ``i``'s own rows and record
only, and hands its messages to the medium.
"""

from __future__ import annotations

import numpy as np

from swarm_mj.growth.agents import (
    ABORT,
    ACCEPT,
    ACCEPTOR,
    CONFIRM,
    GRAD,
    RECRUITER,
    REFUSE,
    REQUEST,
    RESOLUTIONS,
    AgentLinks,
    AgentView,
    Pending,
    child_grad,
)
from swarm_mj.growth.medium import Message
from swarm_mj.growth.ports import BUSY, OPEN
from swarm_mj.growth.recruit_order import (
    clearance_order,
    outward_order,
    without_crossings,
)
from swarm_mj.growth.repair import IN


class AgentHandlers:
    """The per-agent handlers of a step (mixed into ``Growth``)."""

    def _view(self, i: int) -> AgentView:
        return AgentView(i, self.grad[i], self.in_state[i], self.out_state[i],
                         self.in_count[i], self.out_count[i], bool(self._in_struct[i]))

    def _send(self, now: int, kind: str, src: int, dst: int, port: int, rid: int, value=0):
        self.medium.send(now, Message(kind, src, dst, port, rid, int(value)))

    def _handshake(self, i: int, now: int, msgs: list[Message], nbrs: np.ndarray) -> None:
        """Agent i's link protocol for one step: reads only its view, inbox and neighbours."""
        me = self.agent(i)
        n_links = len(me.in_links) + len(me.out_links)
        self._handshake_agent(i, now, msgs, nbrs, me)
        if me.pending is None:
            self._pending_agents.discard(i)
        else:
            self._pending_agents.add(i)
        if me.out_links:
            self._parent_agents.add(i)
        if len(me.in_links) + len(me.out_links) != n_links:
            self._links_cache = None

    def _handshake_agent(self, i: int, now: int, msgs: list[Message], nbrs: np.ndarray,
                         me: AgentLinks) -> None:
        v = self._view(i)
        committed = False
        for m in msgs:
            if m.kind not in RESOLUTIONS:
                continue
            pend = me.pending
            match = (pend is not None and pend.peer == m.src and pend.rid == m.rid)
            if m.kind == ACCEPT:
                if match and pend.role == RECRUITER:
                    p = pend.port
                    me.pending = None
                    if (not committed and v.out_state[p] == OPEN
                            and v.out_count[p] < self._cap_out[p]):
                        me.out_links.append((m.src, p, m.rid))
                        v.out_count[p] += 1
                        if v.out_count[p] >= self._cap_out[p]:
                            v.out_state[p] = BUSY
                        committed = True
                        self._send(now, CONFIRM, i, m.src, p, m.rid, v.grad[p])
                    else:
                        self._send(now, ABORT, i, m.src, p, m.rid)
                elif any(c == m.src and r == m.rid for c, _, r in me.out_links):
                    port = next(pp for c, pp, r in me.out_links if c == m.src and r == m.rid)
                    self._send(now, CONFIRM, i, m.src, port, m.rid, v.grad[port])
                else:
                    self._send(now, ABORT, i, m.src, m.port, m.rid)
            elif m.kind == REFUSE:
                if match and pend.role == RECRUITER:
                    me.pending = None
                    me.refused_until[m.src] = now + self.refuse_memory
            elif m.kind == CONFIRM:
                if match and pend.role == ACCEPTOR:
                    p = pend.port
                    me.pending = None
                    me.in_links.append((m.src, p, m.rid))
                    v.in_count[p] += 1
                    if v.in_count[p] >= self._cap_in[p]:
                        v.in_state[p] = BUSY
                    if self._closing.carries_gradient(p):
                        v.grad[p] = child_grad(m.value)
                    self._in_struct[i] = True
                    committed = True
                    self._new_links.append((m.src, i, p))
                    self.events.append(
                        f"link {self.genome.port_names[p]} {i}<-{m.src}")
            elif m.kind == ABORT:
                if match and pend.role == ACCEPTOR:
                    me.pending = None
        for m in msgs:
            if m.kind != REQUEST:
                continue
            self.requests_received[i] = True
            last = me.last_rid_from.get(m.src, 0)
            pend = me.pending
            if m.rid < last:
                continue  # stale copy of an old request
            if m.rid == last:  # repeated request: repeat the answer
                accepted = (pend is not None and pend.role == ACCEPTOR and pend.peer == m.src
                            and pend.rid == m.rid) or any(
                    par == m.src and r == m.rid for par, _, r in me.in_links)
                self._send(now, ACCEPT if accepted else REFUSE, i, m.src, m.port, m.rid)
                continue
            me.last_rid_from[m.src] = m.rid
            p = m.port
            if (committed or pend is not None or v.in_state[p] != OPEN
                    or v.in_count[p] >= self._cap_in[p]
                    or not self._closing.accepts(p, v.in_structure, v.grad, v.in_state,
                                                 v.out_state, m.value)):
                self._send(now, REFUSE, i, m.src, p, m.rid)
            else:
                me.pending = Pending(ACCEPTOR, m.src, p, m.rid, now, now)
                self._send(now, ACCEPT, i, m.src, p, m.rid)
        pend = me.pending
        if pend is not None and pend.since < now:
            if pend.role == RECRUITER:
                if now - pend.since >= self.timeout:
                    me.pending = None
                    me.refused_until[pend.peer] = now + self.refuse_memory
                    self._send(now, ABORT, i, pend.peer, pend.port, pend.rid)
                elif now - pend.last_tx >= self.retry:
                    pend.last_tx = now
                    self._send(now, REQUEST, i, pend.peer, pend.port, pend.rid,
                               v.grad[pend.port])
            elif now - pend.last_tx >= self.retry:
                pend.last_tx = now
                self._send(now, ACCEPT, i, pend.peer, pend.port, pend.rid)
        if me.pending is None and not committed and v.in_structure:
            self._recruit(i, now, me, v, nbrs)

    def _recruit(self, i: int, now: int, me: AgentLinks, v: AgentView, nbrs: np.ndarray):
        """Ask one neighbour on the first open out-port (ports rotate): round-robin in id
        order, or (``recruit_order = "clearance"``) the free-most one first."""
        n_ports = len(v.out_state)
        ranked = rel = None
        if self.recruit_order != "id" and len(nbrs):
            pos = self._positions
            rel = pos[nbrs] - pos[i]
            if self.recruit_order == "clearance":
                ranked = clearance_order(rel, self._in_struct[nbrs], nbrs)
        for k in range(n_ports):
            p = (me.port_rr + k) % n_ports
            if v.out_state[p] != OPEN or v.out_count[p] >= self._cap_out[p]:
                continue
            if self.recruit_order == "outward" and rel is not None:
                # the growth direction: from its parent on this port, if it sees it
                par = [q for q, port, _ in me.in_links if port == p]
                at = np.flatnonzero(nbrs == par[0]) if par else ()
                back = rel[at[0]] if len(at) else None
                order = outward_order(rel, self._in_struct[nbrs], nbrs, back)
            elif ranked is not None:
                order = ranked
            else:
                last = me.rr_last.get(p, -1)
                start = int(np.searchsorted(nbrs, last, side="right"))
                order = np.concatenate([nbrs[start:], nbrs[:start]]) if start else nbrs
            if self.recruit_no_cross and len(order):
                if self._links_cache is None:
                    self.links()  # (fills the cache; read below without a copy)
                order = without_crossings(i, nbrs, order, self._links_cache, self._positions)
            for cand in order:
                cand = int(cand)
                if me.refused_until.get(cand, -1) > now or me.linked_with(cand):
                    continue
                rid = me.next_rid
                me.next_rid += 1
                me.pending = Pending(RECRUITER, cand, p, rid, now, now)
                me.rr_last[p] = cand
                me.port_rr = (p + 1) % n_ports
                self._send(now, REQUEST, i, cand, p, rid, v.grad[p])
                return
        # forget refusals that have expired (bounded memory)
        if me.refused_until:
            me.refused_until = {k: t for k, t in me.refused_until.items() if t > now}

    def _gradients(self, i: int, now: int, msgs: list[Message]) -> None:
        """Agent i: take its parents' gradients (+1), then send its own to its children."""
        me = self.agent(i)
        for m in msgs:
            if any(par == m.src and port == m.port for par, port, _ in me.in_links):
                self.grad[i, m.port] = child_grad(m.value)
                if self.repair is not None:
                    self.repair.heard(i, m.src, m.port, IN, now)
        for child, port, _ in me.out_links:
            if self._closing.carries_gradient(port):  # none along a closing link
                self._send(now, GRAD, i, child, port, 0, self.grad[i, port])
