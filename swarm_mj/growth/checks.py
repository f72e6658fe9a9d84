"""What a :class:`~swarm_mj.growth.engine.Growth` can say about its own state: the
invariants of its links, whether anything more can happen, and the handshakes and links
in progress. A mixin of ``Growth``: it reads the engine's records and writes nothing.
"""

from __future__ import annotations

import numpy as np

from swarm_mj.growth.agents import ACCEPT, ACCEPTOR, CONFIRM, Pending, child_grad
from swarm_mj.growth.neighbourhood import Graph
from swarm_mj.growth.ports import BUSY, OPEN


class GrowthChecks:
    """Read-only queries over the engine's state (mixed into ``Growth``)."""

    def links_to_silent(self) -> list[tuple[int, int]]:
        """(live agent, silent partner) pairs where a live agent still holds a link."""
        out = []
        for i, rec in self._agents.items():
            if self.silent[i]:
                continue
            for k, _, _ in rec.in_links + rec.out_links:
                if self.silent[k]:
                    out.append((i, k))
        return sorted(out)

    def repair_pending(self) -> bool:
        """A repair is under way: a live agent holds a link to a silent one, or a link
        is held at one live end only (a RELEASE or a give-up not yet through)."""
        if self.repair is None:
            return False
        return bool(self.links_to_silent()) or bool(self.consistency_errors())

    def pending(self) -> dict[int, Pending]:
        """Agent -> its pending handshake, for the agents that have one."""
        return {i: rec.pending for i, rec in self._agents.items() if rec.pending is not None}

    def half_links(self) -> np.ndarray:
        """``(H, 3)`` rows ``(parent, child, port)``, sorted: links committed at the parent
        whose child is still pending on the same request (its CONFIRM not yet received).

        Not links yet (``links`` leaves them out), but each end knows its partner: the
        mobile controller keeps such pairs together so that the handshake can finish.
        """
        rows = []
        for i in self._pending_agents:
            pend = self._agents[i].pending
            if pend.role != ACCEPTOR:
                continue
            prec = self._agents.get(pend.peer)
            if prec is not None and (i, pend.port, pend.rid) in prec.out_links:
                rows.append((pend.peer, i, pend.port))
        return np.array(sorted(rows), dtype=np.int64).reshape(-1, 3)

    def consistency_errors(self) -> list[str]:
        """Violations of the link invariants (empty when all hold). For tests and checks.

        * a port never holds more links than its capacity, and a full port is BUSY;
        * a link committed at the parent is committed or pending (same request id) at the
          child, and a link committed at the child is committed at the parent.

        Silent agents' records, and links of live agents to silent ones, are not checked
        (see :meth:`links_to_silent`).
        """
        errs = []
        if np.any(self.in_count > self._cap_in) or np.any(self.out_count > self._cap_out):
            errs.append("a port over capacity")
        full_in = self.in_count >= self._cap_in
        full_out = self.out_count >= self._cap_out
        if np.any(full_in != (self.in_state == BUSY)) or np.any(
                full_out != (self.out_state == BUSY)):
            errs.append("busy state does not match link count")
        silent = self.silent
        for j, rec in self._agents.items():
            if silent[j]:
                continue
            for c, port, rid in rec.out_links:
                if silent[c]:
                    continue
                crec = self._agents.get(c)
                ok = crec is not None and (
                    (j, port, rid) in crec.in_links
                    or (crec.pending is not None and crec.pending.role == ACCEPTOR
                        and (crec.pending.peer, crec.pending.port, crec.pending.rid)
                        == (j, port, rid)))
                if not ok:
                    errs.append(f"link {j}->{c} on port {port} committed at {j} only")
            for par, port, rid in rec.in_links:
                if silent[par]:
                    continue
                prec = self._agents.get(par)
                if prec is None or (j, port, rid) not in prec.out_links:
                    errs.append(f"link {par}->{j} on port {port} committed at {j} only")
        return errs

    def quiescent(self, graph: Graph) -> bool:
        """Nothing more can happen on ``graph``.

        True when no accepted handshake is unresolved (no agent pending as acceptor, no
        ACCEPT or CONFIRM in flight), every child's gradients agree with its parent's, the
        genome changes nothing any more, and no connected pair (j in the structure with an
        open out-port p, i with an open in-port p) exists. Requests still being sent by a
        recruiter whose neighbours all refuse do not count: they cannot change anything.
        """
        if self.medium.in_flight_kinds() & {ACCEPT, CONFIRM}:
            return False
        if any(self._agents[i].pending.role == ACCEPTOR for i in self._pending_agents
               if not self.silent[i]):
            return False
        if self.repair_pending():
            return False
        for par, child, port in self.links():
            if (self._closing.carries_gradient(port)
                    and self.grad[child, port] != child_grad(int(self.grad[par, port]))):
                return False
        g, i, o = self.grad.copy(), self.in_state.copy(), self.out_state.copy()
        self.genome.apply_all(g, i, o)
        if not (np.array_equal(g, self.grad) and np.array_equal(i, self.in_state)
                and np.array_equal(o, self.out_state)):
            return False
        live = ~self.silent[:, None]
        a = (self.out_state == OPEN) & self._in_struct[:, None] & ~self._closing.mask & live
        b = (self.in_state == OPEN) & live
        if graph.any_pair(a, b):
            return False
        # closing hook: a closing pair needs both agents in the structure and a condition
        return not (self._closing.any and self._closing.open_pair(
            graph, self.grad, self.in_state, self.out_state, self._in_struct,
            lambda j, i: self.agent(j).linked_with(i)))
