"""Locomotion: a finished structure travels towards a goal as one creature.

The choice made here (``docs/locomotion.md``): the robots whose role is the *leader* role
(``[locomotion] leader``, e.g. ``head``) sense the goal's direction once the goal is lit
(like the camera that gives the flock centre's direction); the **heading is passed along
the links like a gradient**: every tick a robot of the structure that is not a leader takes
the heading of the linked connection with the lowest hop count last tick (ties: the lowest
robot index), one hop more. Headings are angles in the arena frame (the tracking system
gives each robot its own yaw, as ARDebug did). A robot that holds a heading adds the
travel velocity ``speed * (cos h, sin h)`` to its spring velocity (``controller.flock``):
the whole structure translates while the springs keep its shape; a robot whose heading
is lost (its links cut) stops travelling and is pulled by its springs only.

:meth:`HeadingRelay.step` computes it for all robots at once from the bulk arrays, each
robot from its own view (is it a leader, its bearing to the goal, its linked connections'
last hop counts and headings).

With ``square`` (``[locomotion] square``), a leader also turns the structure: it measures
the line through its linked connections (:func:`square_turns`) and commands a turn rate
that brings that line square to its heading; the rate and the leader's own position (the
pivot) travel with the heading, and every robot adds ``turn * perp(position - pivot)`` to
its travel velocity, so that the structure rotates about the leader as one.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from swarm_mj import fpmath

#: Hop count of a robot that holds no heading.
NO_HEADING = 1 << 20
#: A pushing leader is aligned when the object is within this angle of its way to the goal.
PUSH_CONE = np.radians(25.0)
#: ... and stops pushing when it is beyond this angle.
PUSH_CONE_OUT = np.radians(70.0)


@dataclass(frozen=True)
class LocomotionParams:
    """``goal`` (2,) m, arena frame; ``leader`` role code (growth/roles.py); ``speed`` m/s;
    ``arrive_radius`` m: a leader closer than this to the goal senses no heading."""

    goal: np.ndarray
    leader: int
    speed: float
    arrive_radius: float = 0.0
    steer: str = "goal"  # "goal": head for the goal; "object": push the object there
    object_radius: float = 0.0  # m, the pushed object's footprint radius
    standoff: float = 0.15  # m, how far behind the object a leader lines up
    lookahead: float = 0.3  # m, beyond the object, where an aligned leader aims
    contact: float = 0.0  # m, a leader this close to the object's centre touches it
    carry: float = 0.0  # m, a pushing leader this close to the object carries it (0 = off)
    carry_turn: float = 0.0  # rad, a carrying leader's heading turns at most this from u
    approach: float = 0.0  # m, a pushing leader aims this far ahead on the line (0 = off)
    square: float = 0.0  # 1/s, a pushing leader turns the structure square to its heading


def push_bearing(pos: np.ndarray, obj: np.ndarray, goal: np.ndarray, p: LocomotionParams,
                 pushing: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(M,) bearings (rad, arena frame) of leaders at ``pos`` (M, 2) that push the object
    at ``obj`` (2,) towards ``goal`` (2,). With u the unit vector from the object to the
    goal: a leader on the far side of the object whose direction to the object is within
    :data:`PUSH_CONE` of u starts *pushing* (``pushing`` (M,) bool, its state from the
    last tick; it stops beyond :data:`PUSH_CONE_OUT` unless it still touches the object,
    closer than ``contact`` to its centre and not past it: a hysteresis against chattering,
    and no backing off that would drag an object caught in the structure) and
    aims at the point ``lookahead`` beyond the object on the line to the goal (so that a
    sideways drift of the object is corrected); another leader on the far side backs off
    to the point ``standoff`` behind the object; a leader on the goal's side goes round the
    object on its own side. With ``carry`` > 0, a pushing leader closer than ``carry`` to
    the object's centre *carries* it: it keeps its push state on whatever side of the
    object it is, and heads straight along u (the object, held in the structure's fold,
    then travels straight to the goal instead of being turned off the line by an aim
    beside it), or turned from u towards that aim by at most ``carry_turn`` rad. With
    ``approach`` > 0, a pushing leader aims instead at the point of the object-to-goal line
    ``approach`` ahead of the point of that line nearest to it, no farther than
    ``lookahead`` beyond the object: it joins the line well before it reaches the object
    (the aim beyond the object, from afar, leaves it beside the object on arrival).
    Returns ``(bearings (M,), pushing (M,))``."""
    d = goal - obj
    u = d / max(float(np.hypot(*d)), 1e-9)
    perp = np.array([-u[1], u[0]])
    rel = pos - obj
    along, lat = fpmath.matvec(rel, u), fpmath.matvec(rel, perp)
    r = p.object_radius
    cone = fpmath.arctan2(np.abs(lat), -along)  # angle between (object - leader) and u
    was = np.zeros(len(pos), dtype=bool) if pushing is None else pushing
    touching = np.hypot(rel[:, 0], rel[:, 1]) < p.contact
    aligned = (along < 0.0) & (cone < np.where(was, PUSH_CONE_OUT, PUSH_CONE))
    aligned |= was & touching & (along < 0.5 * r)
    near = np.hypot(rel[:, 0], rel[:, 1]) < p.carry
    aligned |= was & near
    carried = aligned & near
    behind = obj - u * (r + p.standoff)
    side = np.where(lat >= 0.0, 1.0, -1.0)[:, None]
    around = obj + side * perp * (r + p.standoff) - u * r
    ahead = p.lookahead if p.approach <= 0.0 else np.minimum(along + p.approach,
                                                             p.lookahead)[:, None]
    target = np.where(aligned[:, None], obj + u * ahead,
                      np.where((along < 0.0)[:, None], behind, around))
    t = target - pos
    bearing = fpmath.arctan2(t[:, 1], t[:, 0])
    ua = fpmath.arctan2(u[1], u[0])
    turn = np.clip(fpmath.wrap_angle(bearing - ua), -p.carry_turn, p.carry_turn)
    return np.where(carried, ua + turn, bearing), aligned


def square_turns(pos: np.ndarray, who: np.ndarray, heading: np.ndarray, linked: np.ndarray,
                 gain: float) -> np.ndarray:
    """(N,) turn rates (rad/s, counter-clockwise) of the robots in ``who`` (N,) bool (0
    elsewhere) that bring the line through each one's linked connections square to its
    heading, from ``pos`` (N, 2) m, ``heading`` (N,) rad and ``linked`` (K, 2) int
    (connections i < j whose two ends are linked), O(N + K).

    The line is the principal direction of the connections' positions relative to the
    robot (k >= 2; fewer: no turn), from the closed form of the 2 x 2 scatter matrix
    about their mean. With phi the angle from the heading's normal to that line, folded
    into [-pi/2, pi/2), the rate is ``-gain * phi``: a body that trails on one side of the
    leader is brought level."""
    n = len(pos)
    turn = np.zeros(n)
    e = np.asarray(linked, dtype=np.int64).reshape(-1, 2)
    if gain <= 0.0 or not who.any() or not len(e):
        return turn
    owner = np.concatenate([e[:, 0], e[:, 1]])
    other = np.concatenate([e[:, 1], e[:, 0]])
    keep = who[owner]
    owner, other = owner[keep], other[keep]
    rel = pos[other] - pos[owner]
    k = np.bincount(owner, minlength=n).astype(float)
    sx, sy = (np.bincount(owner, rel[:, c], minlength=n) for c in (0, 1))
    sxx = np.bincount(owner, rel[:, 0] * rel[:, 0], minlength=n)
    syy = np.bincount(owner, rel[:, 1] * rel[:, 1], minlength=n)
    sxy = np.bincount(owner, rel[:, 0] * rel[:, 1], minlength=n)
    on = who & (k >= 2)
    kk = np.where(on, k, 1.0)
    cxx = sxx - sx * sx / kk  # the scatter matrix about the neighbours' mean
    cyy = syy - sy * sy / kk
    cxy = sxy - sx * sy / kk
    ang = 0.5 * fpmath.arctan2(2.0 * cxy, cxx - cyy)
    phi = (ang - (heading + 0.5 * np.pi) + 0.5 * np.pi) % np.pi - 0.5 * np.pi
    turn[on] = -gain * phi[on]
    return turn


@dataclass
class HeadingRelay:
    """The heading relay of all N robots.

    ``hop`` (N,) int64 and ``heading`` (N,) rad: each robot's state after the last tick;
    ``turn`` (N,) rad/s and ``pivot`` (N, 2) m: the turn rate and the leader's position
    that travel with the heading (``square``; 0 and the leader's position otherwise).
    """

    n: int
    hop: np.ndarray = field(init=False)
    heading: np.ndarray = field(init=False)
    turn: np.ndarray = field(init=False)
    pivot: np.ndarray = field(init=False)

    def __post_init__(self):
        self.hop = np.full(self.n, NO_HEADING, dtype=np.int64)
        self.heading = np.full(self.n, np.nan)
        self.turn = np.zeros(self.n)
        self.pivot = np.full((self.n, 2), np.nan)

    def step(self, leaders: np.ndarray, bearing: np.ndarray, linked: np.ndarray,
             turn: np.ndarray | None = None, pivot: np.ndarray | None = None) -> None:
        """One hop. ``leaders`` (N,) bool (leaders that sense the goal), ``bearing`` (N,)
        rad, ``linked`` (K, 2) int: connections i < j whose two ends are linked; ``turn``
        (N,) rad/s and ``pivot`` (N, 2) m: a leader's turn rate and its own position,
        passed on with its heading (None: no turn)."""
        hop, heading = self.hop, self.heading
        new_hop = np.full(self.n, NO_HEADING, dtype=np.int64)
        new_heading = np.full(self.n, np.nan)
        new_turn = np.zeros(self.n)
        new_pivot = np.full((self.n, 2), np.nan)
        e = np.asarray(linked, dtype=np.int64).reshape(-1, 2)
        if len(e):
            owner = np.concatenate([e[:, 0], e[:, 1]])
            other = np.concatenate([e[:, 1], e[:, 0]])
            cand = hop[other] + 1
            ok = hop[other] < NO_HEADING
            owner, other, cand = owner[ok], other[ok], cand[ok]
            if len(owner):
                # the lowest hop, then the lowest neighbour index, per owner
                order = np.lexsort((other, cand, owner))
                owner, other, cand = owner[order], other[order], cand[order]
                first = np.r_[True, owner[1:] != owner[:-1]]
                new_hop[owner[first]] = cand[first]
                new_heading[owner[first]] = heading[other[first]]
                new_turn[owner[first]] = self.turn[other[first]]
                new_pivot[owner[first]] = self.pivot[other[first]]
        new_hop[leaders] = 0
        new_heading[leaders] = bearing[leaders]
        if turn is not None:
            new_turn[leaders] = turn[leaders]
            new_pivot[leaders] = pivot[leaders]
        else:
            new_turn[leaders] = 0.0
        self.hop, self.heading = new_hop, new_heading
        self.turn, self.pivot = new_turn, new_pivot

    def velocities(self, speed: float, positions: np.ndarray | None = None) -> np.ndarray:
        """(N, 2) travel velocities, arena frame, m/s (zero where no heading is held): the
        heading's ``speed``, plus, with ``positions`` (N, 2) m, the turn about the pivot
        (``turn * perp(position - pivot)``) where a turn is held."""
        held = self.hop < NO_HEADING
        h = np.where(held, self.heading, 0.0)
        vel = np.where(held[:, None],
                       speed * np.stack([fpmath.cos(h), fpmath.sin(h)], axis=-1), 0.0)
        turning = held & (self.turn != 0.0)
        if positions is not None and turning.any():
            r = positions[turning] - self.pivot[turning]
            vel[turning] += self.turn[turning, None] * np.stack([-r[:, 1], r[:, 0]], axis=-1)
        return vel


class Locomotion:
    """What the simulator keeps for locomotion: the goal, the relay, and whether the goal
    is lit (travel on). ``roles`` (N,) int8 come from :func:`swarm_mj.growth.roles.assign_roles`.
    """

    def __init__(self, params: LocomotionParams, n: int):
        self.params = params
        self.relay = HeadingRelay(n)
        self.active = False
        self.pushing = np.zeros(n, dtype=bool)  # (N,) a leader's push state (steer object)

    def step(self, poses: np.ndarray, roles: np.ndarray, inside: np.ndarray,
             linked: np.ndarray, objects: np.ndarray | None = None) -> np.ndarray | None:
        """Relay one hop and return the (N, 2) travel velocities (arena frame, m/s), or
        None while the goal is not lit. ``poses`` (N, 3), ``inside`` (N,) bool;
        ``objects`` (K, 3) object poses (``steer = "object"`` pushes the first)."""
        if not self.active:
            return None
        p = self.params
        to_goal = p.goal[None, :] - poses[:, :2]
        bearing = fpmath.arctan2(to_goal[:, 1], to_goal[:, 0])
        if p.steer == "object" and objects is not None and len(objects):
            bearing, self.pushing = push_bearing(poses[:, :2], objects[0, :2], p.goal, p,
                                                 self.pushing)
        far = np.hypot(to_goal[:, 0], to_goal[:, 1]) > p.arrive_radius
        leaders = (roles == p.leader) & inside & far
        turn = pivot = None
        if p.square > 0.0:
            turn, pivot = self._square(poses[:, :2], leaders, bearing, linked)
        self.relay.step(leaders, bearing, linked, turn, pivot)
        vel = self.relay.velocities(p.speed, poses[:, :2] if turn is not None else None)
        vel[~inside] = 0.0
        return vel

    def _square(self, pos: np.ndarray, leaders: np.ndarray, bearing: np.ndarray,
                linked: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(N,) turn rates (rad/s) and (N, 2) pivots (m, their own positions) of the
        leaders that turn the structure square to their heading: pushing leaders with
        ``steer = "object"``, every leader with ``"goal"``."""
        p = self.params
        who = leaders & self.pushing if p.steer == "object" else leaders
        return square_turns(pos, who, bearing, linked, p.square), pos.copy()
