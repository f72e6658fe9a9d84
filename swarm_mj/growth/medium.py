"""The radio medium: lossy, delayed, duplicating message delivery over connections.

A message sent during step ``t`` with latency ``L`` is delivered at step ``t + 1 + L`` (so
latency 0 = the next step), if at that step its two endpoints are connected in the graph
of that step; otherwise it is dropped (and counted). Each sent message is lost with
probability ``loss``; a message that is not lost is duplicated with probability
``duplicate`` (the copy gets its own latency, so copies may arrive out of order). All
randomness comes from the one generator given (``rngs["medium"]``), drawn in send order.
"""

from __future__ import annotations

import heapq
from typing import NamedTuple

import numpy as np


class Message(NamedTuple):
    """One radio message. ``kind``: REQUEST, ACCEPT, REFUSE, CONFIRM, ABORT or GRAD."""

    kind: str
    src: int
    dst: int
    port: int
    rid: int  # request id (handshakes); 0 for GRAD
    value: int  # the sender's gradient on ``port`` (REQUEST, CONFIRM, GRAD), else 0


def _check_prob(name: str, v: float) -> float:
    v = float(v)
    if not 0.0 <= v <= 1.0:
        raise ValueError(f"{name} must be a probability in [0, 1], got {v}")
    return v


class Medium:
    """Message delivery with loss, latency and duplication.

    Args:
        rng: the generator for every random draw (``trial_rngs(seed)["medium"]``).
        loss: probability that a message is lost.
        latency: extra steps a message takes: an int >= 0, or ``(lo, hi)`` for a uniform
            integer in ``lo..hi`` (inclusive) drawn per message.
        duplicate: probability that a message is delivered twice.
    """

    def __init__(self, rng: np.random.Generator, loss: float = 0.0,
                 latency: int | tuple[int, int] = 0, duplicate: float = 0.0):
        self.rng = rng
        self.loss = _check_prob("loss", loss)
        self.duplicate = _check_prob("duplicate", duplicate)
        if isinstance(latency, tuple | list):
            lo, hi = (int(x) for x in latency)
        else:
            lo = hi = int(latency)
        if lo < 0 or hi < lo:
            raise ValueError(f"latency must be >= 0 (or lo <= hi), got {latency}")
        self.latency = (lo, hi)
        self._queue: list[tuple[int, int, Message]] = []  # (deliver step, seq, msg)
        self._seq = 0
        self.messages_sent = 0
        self.messages_lost = 0  # lost by the medium at send time
        self.messages_unconnected = 0  # dropped at delivery: endpoints not connected
        self.messages_delivered = 0

    @property
    def max_latency(self) -> int:
        return self.latency[1]

    @property
    def messages_dropped(self) -> int:
        """Lost plus dropped for lack of a connection."""
        return self.messages_lost + self.messages_unconnected

    def _draw_latency(self) -> int:
        lo, hi = self.latency
        return lo if lo == hi else int(self.rng.integers(lo, hi + 1))

    def send(self, step: int, msg: Message) -> None:
        """Hand ``msg`` to the medium during step ``step``."""
        self.messages_sent += 1
        if self.loss > 0.0 and self.rng.random() < self.loss:
            self.messages_lost += 1
            return
        copies = 2 if self.duplicate > 0.0 and self.rng.random() < self.duplicate else 1
        for _ in range(copies):
            heapq.heappush(self._queue, (step + 1 + self._draw_latency(), self._seq, msg))
            self._seq += 1

    def deliver(self, step: int, graph) -> dict[int, list[Message]]:
        """Messages due at ``step`` whose endpoints are connected in ``graph``, by receiver.

        Each receiver's list is in send order (deterministic).
        """
        out: dict[int, list[Message]] = {}
        q = self._queue
        due = []
        while q and q[0][0] <= step:
            due.append(heapq.heappop(q)[2])
        if not due:
            return out
        if hasattr(graph, "has_edges"):  # one vectorised look-up for all of them
            connected = graph.has_edges(np.fromiter((m.src for m in due), np.int64, len(due)),
                                        np.fromiter((m.dst for m in due), np.int64, len(due)))
            connected = connected.tolist()
        else:
            connected = [graph.has_edge(m.src, m.dst) for m in due]
        for msg, ok in zip(due, connected, strict=True):
            if ok:
                out.setdefault(msg.dst, []).append(msg)
                self.messages_delivered += 1
            else:
                self.messages_unconnected += 1
        return out

    def in_flight(self) -> int:
        """Number of messages queued for a later step."""
        return len(self._queue)

    def in_flight_kinds(self) -> set[str]:
        return {m.kind for _, _, m in self._queue}

    def state_tuple(self) -> tuple:
        """The queue, in delivery order, as plain tuples (for hashing)."""
        return tuple((t, s, tuple(m)) for t, s, m in sorted(self._queue))
