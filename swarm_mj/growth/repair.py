"""Self-repair beside the link protocol: links whose other end falls silent are given up.

Linked agents exchange a message over every link every step: the parent sends its
gradient (``GRAD``) to each child, and, with repair on, each child sends a heartbeat
(``BEAT``) to its parent. :class:`Repair` is the memory each agent keeps of when it last
heard each of its link partners, and the rules an agent applies to its own record:

* **give up**: a link whose partner has been silent for more than ``timeout`` steps is
  dropped by the survivor (only its own half; the silent end cannot be told);
* **child side** (the parent fell silent, or a ``RELEASE`` arrived from it): the agent is
  orphaned and *dissolves*: it sends ``RELEASE`` to each of its children, drops all its
  links and any handshake, and resets its gradients and ports to the genome's initial
  state of a non-seed agent (it is free again and can be recruited);
* **parent side** (a child fell silent): the out-port's link count drops; a port that was
  BUSY is OPEN again, and the genome's rules decide at the next step whether it stays open
  (and recruits a new child) or closes;
* **handshake**: an acceptor whose handshake has lasted more than ``timeout`` steps drops
  it (without repair it retransmits its ACCEPT for ever, which is right while the recruiter
  lives, and blocks it for good once the recruiter is dead). A recruiter that had committed
  then holds a link its child does not: it hears no BEAT and gives it up in turn.

Closing links (:mod:`.closing`) carry no gradient, so their recruiter sends a ``BEAT``
to its closing child as well (the child hears its partner over every link), and a closing
link is never the agent's place in the tree: a closing acceptor whose recruiter falls
silent or sends ``RELEASE`` gives up that closing link only (its port opens again, the
genome decides), it does not dissolve. Without these two rules a finished loop with repair
on would lose its closing link after ``timeout`` steps, and the acceptor (the seed, in a
ring) would dissolve with it.

A lost ``RELEASE`` costs nothing but time: the released child hears no ``GRAD`` any more
and gives the link up after ``timeout`` itself. Every rule reads and writes one agent's own
record, so the protocol stays local. The seed never dissolves (it has no parent); a dead
seed cannot be replaced, so its children dissolve and nothing regrows (``docs/resilience.md``).

Silence is counted per link ``(agent, partner, port, side)``; the first step an agent sees a
link it starts counting from then. No MuJoCo here.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

from swarm_mj.growth.agents import BEAT, RELEASE, AgentLinks, Pending
from swarm_mj.growth.ports import BUSY, OPEN

if TYPE_CHECKING:  # pragma: no cover
    import numpy as np

    from swarm_mj.growth.compiled_genome import Genome

IN, OUT = "in", "out"  # which side of the link the agent is on: child (in) or parent (out)


class RepairHost(Protocol):
    """What the repair rules read and write of the engine that runs them (a
    :class:`~swarm_mj.growth.engine.Growth`): the rows and records of the agents they
    apply to, and the medium through :meth:`send`."""

    genome: Genome
    silent: np.ndarray  # (N,) bool
    in_state: np.ndarray  # (N, P) int8
    out_state: np.ndarray  # (N, P) int8
    in_count: np.ndarray  # (N, P) int32
    out_count: np.ndarray  # (N, P) int32
    events: list[str]

    def agent(self, i: int) -> AgentLinks:
        """The protocol record of agent ``i``."""

    def pending(self) -> dict[int, Pending]:
        """Agent -> its pending handshake, for the agents that have one."""

    def child_agents(self) -> set[int]:
        """Agents holding at least one in-link."""

    def linked_agents(self) -> set[int]:
        """Agents holding at least one link (either side)."""

    def send(self, now: int, kind: str, src: int, dst: int, port: int, rid: int, value=0):
        """Hand one message from ``src`` to the medium."""

    def links_changed(self, i: int) -> None:
        """Keep the engine's indexes right after agent ``i``'s links changed."""

    def reset_agent(self, i: int) -> None:
        """Agent ``i`` takes the genome's initial state of a non-seed agent (no links)."""


class Repair:
    """The link watch of every agent, and the give-up / dissolve rules.

    Args:
        timeout: steps of silence after which a link is given up (>= 1).
    """

    def __init__(self, timeout: int):
        if int(timeout) < 1:
            raise ValueError(f"repair timeout must be >= 1 step, got {timeout}")
        self.timeout = int(timeout)
        self.last_heard: dict[tuple[int, int, int, str], int] = {}  # link -> step
        self.given_up = 0  # links given up so far
        self.dissolved = 0  # agents dissolved so far

    def heard(self, agent: int, partner: int, port: int, side: str, now: int) -> None:
        """``agent`` heard from ``partner`` over its link on ``port`` (``side`` = IN/OUT)."""
        self.last_heard[(agent, partner, port, side)] = now

    def state_tuple(self) -> tuple:
        return (self.timeout, tuple(sorted(self.last_heard.items())), self.given_up,
                self.dissolved)

    # ------------------------------------------------------------------ per step
    def beats(self, g: RepairHost, now: int) -> None:
        """Every live child sends a heartbeat to each of its parents; every live closing
        recruiter one to each of its closing children (no gradient travels there)."""
        for i in sorted(g.child_agents()):
            if g.silent[i]:
                continue
            for par, port, rid in g.agent(i).in_links:
                g.send(now, BEAT, i, par, port, rid)
        if not g.genome.closing:
            return
        for i in sorted(g.linked_agents()):
            if g.silent[i]:
                continue
            for child, port, rid in g.agent(i).out_links:
                if port in g.genome.closing:
                    g.send(now, BEAT, i, child, port, rid)

    def on_message(self, g: RepairHost, i: int, kind: str, src: int, port: int, now: int) -> None:
        """Agent ``i`` received a BEAT or RELEASE (GRAD goes through :meth:`heard`)."""
        me = g.agent(i)
        closing = port in g.genome.closing
        if kind == BEAT:
            if any(c == src and p == port for c, p, _ in me.out_links):
                self.heard(i, src, port, OUT, now)
            if closing and any(par == src and p == port for par, p, _ in me.in_links):
                self.heard(i, src, port, IN, now)  # the closing recruiter's beat
        elif kind == RELEASE:
            for par, p, rid in list(me.in_links):
                if par == src and p == port:
                    if closing:
                        self._drop_parent(g, i, par, port, rid)
                    else:
                        self.dissolve(g, i, now, f"released by {src}")
                    break

    def check(self, g: RepairHost, now: int) -> None:
        """Every live agent gives up the links whose partner has been silent too long."""
        for i, pend in sorted(g.pending().items()):
            if (not g.silent[i] and pend.role == "acceptor"
                    and now - pend.since > self.timeout):
                g.agent(i).pending = None
                g.links_changed(i)
                g.events.append(f"repair: {i} drops its handshake with {pend.peer}")
        for i in sorted(g.linked_agents()):
            if g.silent[i]:
                continue
            me = g.agent(i)
            for par, port, rid in list(me.in_links):
                if self._silent_for(i, par, port, IN, now) > self.timeout:
                    if port in g.genome.closing:  # not its place in the tree
                        self._drop_parent(g, i, par, port, rid)
                        continue
                    self.dissolve(g, i, now, f"parent {par} silent")
                    break
            else:
                for child, port, rid in list(me.out_links):
                    if self._silent_for(i, child, port, OUT, now) > self.timeout:
                        self._drop_child(g, i, child, port, rid, now)

    def _silent_for(self, i: int, partner: int, port: int, side: str, now: int) -> int:
        key = (i, partner, port, side)
        last = self.last_heard.get(key)
        if last is None:  # a link seen for the first time: count from now
            self.last_heard[key] = last = now
        return now - last

    # ------------------------------------------------------------------ the two rules
    def _drop_child(self, g: RepairHost, i: int, child: int, port: int, rid: int, now: int) -> None:
        """Agent ``i`` gives up its out-link to ``child`` on ``port``."""
        me = g.agent(i)
        me.out_links.remove((child, port, rid))
        g.out_count[i, port] -= 1
        if g.out_state[i, port] == BUSY:
            g.out_state[i, port] = OPEN  # the genome decides at the next step
        self.last_heard.pop((i, child, port, OUT), None)
        self.given_up += 1
        g.links_changed(i)
        g.events.append(f"repair: {i} gives up link {g.genome.port_names[port]} {child}<-{i}")

    def _drop_parent(self, g: RepairHost, i: int, par: int, port: int, rid: int) -> None:
        """Agent ``i`` gives up its closing in-link from ``par`` on ``port``."""
        me = g.agent(i)
        me.in_links.remove((par, port, rid))
        g.in_count[i, port] -= 1
        if g.in_state[i, port] == BUSY:
            g.in_state[i, port] = OPEN  # the genome decides at the next step
        self.last_heard.pop((i, par, port, IN), None)
        self.given_up += 1
        g.links_changed(i)
        g.events.append(f"repair: {i} gives up link {g.genome.port_names[port]} {i}<-{par}")

    def dissolve(self, g: RepairHost, i: int, now: int, why: str) -> None:
        """Agent ``i`` leaves the structure: releases its children, drops every link and
        handshake, and takes the initial state of a non-seed agent."""
        me = g.agent(i)
        for child, port, rid in me.out_links:
            g.send(now, RELEASE, i, child, port, rid)
        self.given_up += len(me.in_links) + len(me.out_links)
        for par, port, _ in me.in_links:
            self.last_heard.pop((i, par, port, IN), None)
        for child, port, _ in me.out_links:
            self.last_heard.pop((i, child, port, OUT), None)
        me.in_links.clear()
        me.out_links.clear()
        me.pending = None
        g.reset_agent(i)
        self.dissolved += 1
        g.links_changed(i)
        g.events.append(f"repair: {i} dissolves ({why})")
