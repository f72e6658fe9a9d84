"""The motion stage of an experiment with a ``[controller]`` plugin
(:mod:`swarm_mj.plugins`): each robot's :class:`~swarm_mj.plugins.base.LocalView` cut out
of the tick's state, the plugin's wheel speeds and messages.

It replaces :class:`~swarm_mj.sim.motion.Motion` (springs and search) under the same name
and hook (``pre_motion``), so that loop functions, observers and campaigns do not know which
controller runs. The plugin's messages travel over their own
:class:`~swarm_mj.growth.Medium` with the experiment's ``[medium]`` loss, latency and
duplication (the growth protocol's queue is not touched, so the growth service runs as
without a plugin), between connections only, and not from silent (muted) robots.

A plugin that raises, returns wheels of another shape than (2,) (batched: (N, 2)), a NaN or
an infinity, or a malformed message is a :class:`PluginError` naming the plugin, the robot
and the tick: :func:`~swarm_mj.sim.run.run_trial` reports it as the trial's error, so a
sweep records a failed trial.

Writes ``s.half`` (H, 3), ``s.wheels`` (N, 2) rad/s (with the wheels' noise) and
``s.forces`` (N, 2) zeros.
"""

from __future__ import annotations

import numpy as np

from swarm_mj import fpmath
from swarm_mj.errors import RunError
from swarm_mj.growth import Medium
from swarm_mj.growth.medium import Message
from swarm_mj.plugins.base import BatchView, GrowthView, LocalView, RobotSpec
from swarm_mj.plugins.spec import SOLO_GENOME, import_class, plugin_params
from swarm_mj.seeding import STREAMS
from swarm_mj.sim.loop import TickState
from swarm_mj.sim.stages import Stage


class PluginError(RunError):
    """A controller plugin failed: one line naming the plugin, the robot and the tick."""


def plugin_rngs(seed: int, n: int) -> list[np.random.Generator]:
    """``n + 1`` generators from the trial's ``"controller"`` seed stream: one per robot,
    then the plugin radio's."""
    ss = np.random.SeedSequence(seed).spawn(len(STREAMS))[STREAMS.index("controller")]
    return [np.random.Generator(np.random.PCG64(c)) for c in ss.spawn(n + 1)]


def neighbours(edges: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(owner, other, start)``: the connections (E, 2) as 2E directed rows sorted by owner
    then other, and (N + 1,) row offsets of each robot's."""
    owner = np.concatenate([edges[:, 0], edges[:, 1]])
    other = np.concatenate([edges[:, 1], edges[:, 0]])
    order = np.lexsort((other, owner))
    owner, other = owner[order], other[order]
    return owner, other, np.searchsorted(owner, np.arange(n + 1))


def _frame(vec: np.ndarray, yaw: np.ndarray) -> np.ndarray:
    """World-frame vectors (..., 2) in the robot frames of yaws (...,) rad."""
    c, s = fpmath.cos(yaw), fpmath.sin(yaw)
    return np.stack([c * vec[..., 0] + s * vec[..., 1], -s * vec[..., 0] + c * vec[..., 1]],
                    axis=-1)


class PluginMotion(Stage):
    """The plugin's wheel speeds and messages, from every robot's local view.

    Args:
        section: the validated ``[controller]`` section; cfg: the experiment; seed: the
            trial's; world, growth, camera, noise: the trial's; growth_stage: its
            :class:`~swarm_mj.sim.stages.GrowthStep` (roles).
    """

    name = "motion"
    before = "pre_motion"

    def __init__(self, section: dict, cfg, seed: int, world, growth, camera, noise,
                 growth_stage):
        self.path = section["class"]
        cls = import_class(self.path, cfg.source)
        self.growth, self.camera, self.noise, self.growth_stage = (growth, camera, noise,
                                                                   growth_stage)
        self.n = n = growth.n
        self.has_genome = cfg.genome_ref() != str(SOLO_GENOME)
        self.spec = RobotSpec(
            ir_angles=np.asarray(world.ir_angles, dtype=float).copy(),
            ir_range=float(world.ir_range), robot_radius=float(world.robot_radius),
            wheel_radius=float(world.wheel_radius), axle_track=float(world.axle_track),
            max_wheel_speed=float(world.max_wheel_speed),
            control_period=float(cfg.world.control_period), n_robots=n,
            arena_size=tuple(float(x) for x in cfg.world.arena_size))
        rngs = plugin_rngs(seed, n)
        m = cfg.medium
        self.medium = Medium(rngs[n], loss=m.loss, latency=m.latency, duplicate=m.duplicate)
        params = plugin_params(cls, section)
        self.batched = bool(getattr(cls, "batched", False))
        self.plugins = [cls(params, self.spec, rngs[:n])] if self.batched else \
            [cls(params, self.spec, rngs[i]) for i in range(n)]
        self.last_wheels = np.zeros((n, 2))
        self.odometry = np.zeros((n, 2))  # rad

    def _fail(self, robot, tick: int, what: str) -> PluginError:
        who = "every robot" if robot is None else f"robot {robot}"
        return PluginError(f"controller {self.path}: {who}, tick {tick}: {what}")

    def views(self, s: TickState) -> list[LocalView]:
        """Every robot's :class:`LocalView` of this tick (robot i's: index i)."""
        g, poses, n = self.growth, s.poses, self.n
        owner, other, start = neighbours(s.edges, n)
        rel = _frame(poses[other, :2] - poses[owner, :2], poses[owner, 2])
        centre = _frame(self.camera.centre(poses, s.inside, s.callers)[None] - poses[:, :2],
                        poses[:, 2])
        inbox = self.medium.deliver(s.step, s.graph)
        linked = set()
        if self.has_genome and len(s.links):
            linked = {(int(a), int(b)) for a, b in s.links[:, :2]}
            linked |= {(b, a) for a, b in linked}
        roles = self.growth_stage.roles
        out = []
        for i in range(n):
            lo, hi = start[i], start[i + 1]
            nbrs = other[lo:hi]
            growth = None
            if self.has_genome:
                growth = GrowthView(
                    in_structure=bool(s.inside[i]),
                    linked=np.array([(i, int(j)) in linked for j in nbrs], dtype=bool),
                    in_ports=g.in_state[i].copy(), out_ports=g.out_state[i].copy(),
                    grad=g.grad[i].copy(), role=int(roles[i]))
            out.append(LocalView(
                id=i, tick=s.step, t=float(s.t), ir=s.ir[i].copy(), rel=rel[lo:hi].copy(),
                nbr_id=nbrs.astype(np.int64), wheels=self.last_wheels[i].copy(),
                messages=[(m.src, m.value) for m in inbox.get(i, ())],
                odometry=self.odometry[i].copy(), centre=centre[i].copy(), growth=growth))
        return out

    def batch(self, views: list[LocalView]) -> BatchView:
        """The views as one :class:`BatchView` (padded to the largest neighbourhood)."""
        n = len(views)
        k = max((len(v.nbr_id) for v in views), default=0)
        rel, ids, mask = np.zeros((n, k, 2)), np.full((n, k), -1, np.int64), np.zeros((n, k),
                                                                                      bool)
        for i, v in enumerate(views):
            d = len(v.nbr_id)
            rel[i, :d], ids[i, :d], mask[i, :d] = v.rel, v.nbr_id, True
        st = lambda key: np.stack([getattr(v, key) for v in views]) if n else np.zeros((0, 2))  # noqa: E731
        return BatchView(
            tick=views[0].tick if n else 0, t=views[0].t if n else 0.0, ir=st("ir"),
            wheels=st("wheels"), odometry=st("odometry"), centre=st("centre"), rel=rel,
            nbr_id=ids, mask=mask, messages=[v.messages for v in views],
            in_structure=(np.array([v.growth.in_structure for v in views])
                          if self.has_genome else None))

    def _wheels(self, value, robot, tick: int, shape) -> np.ndarray:
        try:
            w = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            raise self._fail(robot, tick, f"wheels {value!r}, expected numbers") from None
        if w.shape != shape:
            raise self._fail(robot, tick, f"wheels of shape {w.shape}, expected {shape}")
        if not np.isfinite(w).all():
            bad = int(np.flatnonzero(~np.isfinite(w).reshape(len(w), -1).all(1))[0]) \
                if robot is None else robot
            raise self._fail(bad, tick, f"wheels {w[bad] if robot is None else w}, "
                                        "expected finite numbers")
        return w

    def _send(self, step: int, src: int, to, payload, nbrs: np.ndarray) -> None:
        if to is None:
            for j in nbrs:
                self.medium.send(step, Message("USER", src, int(j), 0, 0, payload))
            return
        if isinstance(to, bool) or not isinstance(to, int | np.integer) \
                or not 0 <= int(to) < self.n:
            raise self._fail(src, step, f"a message to {to!r}, expected a connection's id "
                                        "or None (every connection)")
        self.medium.send(step, Message("USER", src, int(to), 0, 0, payload))

    def _messages(self, value, robot, tick: int):
        try:
            items = list(value or ())
            for item in items:
                if len(item) != (2 if robot is not None else 3):
                    raise TypeError
        except TypeError:
            form = "(to, payload)" if robot is not None else "(src, to, payload)"
            raise self._fail(robot, tick, f"messages {value!r:.80}, expected an iterable "
                                          f"of {form}") from None
        return items

    def _call(self, plugin, view, robot, tick):
        try:
            out = plugin.step(view)
        except Exception as err:  # noqa: BLE001 - any failure of the plugin is named
            raise self._fail(robot, tick, f"raised {type(err).__name__}: {err}") from err
        if not isinstance(out, tuple | list) or len(out) != 2:
            raise self._fail(robot, tick, f"step() returned {type(out).__name__}, expected "
                                          "(wheels, messages)")
        return out

    def run(self, s: TickState) -> None:
        g, n, k = self.growth, self.n, s.step
        s.half = g.half_links()
        views = self.views(s)
        wheels = np.zeros((n, 2))
        outbox = []  # (src, to, payload)
        if self.batched:
            w, msgs = self._call(self.plugins[0], self.batch(views), None, k)
            wheels[:] = self._wheels(w, None, k, (n, 2))
            for item in self._messages(msgs, None, k):
                outbox.append(tuple(item))
        else:
            for i, (plugin, view) in enumerate(zip(self.plugins, views, strict=True)):
                w, msgs = self._call(plugin, view, i, k)
                wheels[i] = self._wheels(w, i, k, (2,))
                outbox += [(i, to, payload) for to, payload in self._messages(msgs, i, k)]
        silent = g.silent
        for src, to, payload in outbox:
            if not silent[int(src)]:
                self._send(k, int(src), to, payload, views[int(src)].nbr_id)
        lim = self.spec.max_wheel_speed
        s.wheels = self.noise.wheels(np.clip(wheels, -lim, lim))
        s.forces = np.zeros((n, 2))
        self.last_wheels = np.asarray(s.wheels, dtype=float).copy()
        self.odometry += self.last_wheels * self.spec.control_period


def plugin_motion(trial, growth_stage) -> PluginMotion:
    """The plugin stage of ``trial`` (its ``[controller]`` section), with its growth stage."""
    return PluginMotion(trial.cfg.raw["controller"], trial.cfg, trial.seed, trial.world,
                        trial.growth, trial.camera, trial.sensor_noise, growth_stage)
