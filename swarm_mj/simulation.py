"""One trial: a flock of MuJoCo robots growing a structure, tick by tick.

Every tick (one control period):

    faults   deaths, stalls, dead radios due now (:mod:`swarm_mj.faults`; off by default)
    sense    poses (true, or as the tracking camera saw them: :mod:`swarm_mj.noise`), IR
             ranges (with their noise), the pruned Delaunay graph of those positions
    medium   last tick's messages delivered over connections (inside ``Growth.step``)
    agents   growth: (a) genome -> ports, (b) links, (c) gradients;
             motion: (d) springs and search -> wheel speeds (:mod:`swarm_mj.controller`;
             the spring pairs, linked connections and floods: :mod:`swarm_mj.tick_edges`)
    actuate  ``World.step`` for one control period
    observe  every attached sink gets a :class:`~swarm_mj.observe.base.Frame`

A trial is a pure function of its config and seed: all randomness comes from
:func:`swarm_mj.seeding.trial_rngs`.
"""

from __future__ import annotations

import hashlib
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from swarm_mj import __version__, tick_kernels
from swarm_mj.config import ExperimentConfig
from swarm_mj.controller import DriveParams, FlockController, MotionParams, Sensing
from swarm_mj.controller.bending import chain_triples
from swarm_mj.controller.closing_motion import closing_partners, make_way
from swarm_mj.controller.local_stop import LocalStop
from swarm_mj.controller.spring_pairs import ConnectionMemory, pairs_in_range
from swarm_mj.errors import RunError, UserError
from swarm_mj.faults import Faults, strike
from swarm_mj.feasibility import experiment_genome
from swarm_mj.growth import (
    DEAD,
    OPEN,
    Growth,
    Medium,
    classify,
    pruned_delaunay,
    target_structure,
)
from swarm_mj.growth.retriangulate import DelaunayCache
from swarm_mj.growth.roles import assign_roles
from swarm_mj.locomotion_metrics import TravelTracker
from swarm_mj.noise import SensorNoise, Tracker
from swarm_mj.observe.base import Frame, Observer, SceneInfo
from swarm_mj.seeding import trial_rngs
from swarm_mj.shape import shape_metrics
from swarm_mj.tick_edges import (
    NO_CALL,
    closing_pull_pairs,
    floods,
    linked_edges,
    open_pairs_left,
    spring_edges,
)

SEED_ROBOT = 0


def versions() -> dict[str, str]:
    """Versions that a bit-identical comparison of results depends on: the package, MuJoCo,
    numpy, numba, scipy and Python (``platform.python_version()``). Results are the same
    bits on every x86-64 CPU for the same versions (:mod:`swarm_mj.fpmath`)."""
    import platform

    import mujoco
    import numba
    import scipy

    return {"swarm_mj": __version__, "mujoco": mujoco.__version__, "numpy": np.__version__,
            "numba": numba.__version__, "scipy": scipy.__version__,
            "python": platform.python_version()}


#: ``motion.unfold``: how long no robot must have recruited before the structure unfolds, s.
UNFOLD_HOLD_S = 2.0


@dataclass
class TickInfo:
    """What one tick produced, for the stop rule and the progress line."""

    links: int
    structure_size: int
    phenotype: str
    settled: bool  # no new link possible (complete, or no recruiter can meet an acceptor)
    faults: int = 0  # faults that struck in this tick


class Trial:
    """A configured flock, ready to tick. Build with an experiment config and a seed."""

    def __init__(self, cfg: ExperimentConfig, seed: int):
        self.cfg, self.seed = cfg, seed
        rngs = trial_rngs(seed)
        w, m, mo = cfg.world, cfg.medium, cfg.motion
        self.genome = self._load_genome()
        self.target = target_structure(self.genome)
        try:
            self.world = self._build_world(rngs["placement"])
        except UserError as err:  # name the experiment file, not "config"
            raise UserError(cfg.source, err.where, err.found, err.expected) from None
        self.n = w.n_robots
        self.medium = Medium(rngs["medium"], loss=m.loss, latency=m.latency,
                             duplicate=m.duplicate)
        repair_steps = int(np.ceil(cfg.repair.timeout / w.control_period - 1e-9))
        self.growth = Growth(self.genome, self.n, self.medium, seed_agent=SEED_ROBOT,
                             repair_timeout=repair_steps, recruit_order=mo.recruit_order,
                             recruit_cone=np.radians(mo.recruit_cone) if mo.recruit_cone < 180
                             else np.pi,
                             recruit_patience=int(round(mo.recruit_patience / w.control_period)),
                             recruit_no_cross=mo.recruit_no_cross,
                             branch_side=mo.branch_side)
        self.faults = Faults(cfg.faults, self.n, SEED_ROBOT, w.control_period, rngs["faults"])
        self.sensor_noise = SensorNoise(cfg.noise, rngs["noise"])
        self.tracker = Tracker(cfg.tracking, w.control_period, rngs["noise"])
        world = self.world
        self.params = MotionParams(
            springs=mo.springs, search=mo.search, k_att=mo.k_att, L_att=mo.L_att,
            k_rep=mo.k_rep, L_rep=mo.L_rep, gain=mo.gain, speed_max=mo.speed_max,
            search_speed=mo.search_speed, follow_distance=mo.follow_distance,
            wait_time=mo.wait_time, call_drift=mo.call_drift,
            call_guidance=mo.call_guidance, follow_timeout=mo.follow_timeout,
            cutoff=m.cutoff, cutoff_band=mo.cutoff_band,
            structure_ignores_free=mo.structure_ignores_free,
            structure_repulsion_only=mo.structure_repulsion_only, k_bend=mo.k_bend,
            contact_stop=mo.contact_stop, contact_stop_drift=mo.contact_stop_drift,
            structure_L_rep=mo.structure_L_rep,
            control_period=w.control_period,
            ir_range=world.ir_range, ir_angles=np.asarray(world.ir_angles),
            robot_radius=world.robot_radius,
            drive=DriveParams(world.wheel_radius, world.axle_track, world.max_wheel_speed,
                              mo.turn_gain, mo.deadband),
        )
        self.controller = FlockController(self.params, self.n)
        hold = int(round(mo.connection_memory / w.control_period))
        self.memory = ConnectionMemory(self.n, hold) if hold > 0 else None
        local = max(1, int(round(cfg.stop.local_hold_time / w.control_period)))
        self.local_stop = LocalStop(self.n, local,
                                    cfg.stop.speed_threshold * local * w.control_period,
                                    near=0.9 * m.cutoff)
        self.local_done = np.zeros(self.n, dtype=bool)  # (N,) robots that judge they are done
        self.flags = np.zeros(self.n, dtype=bool)
        self.flags[SEED_ROBOT] = True
        self.calls = np.full(self.n, NO_CALL, dtype=np.int64)
        self.step_index = 0
        self._n_links = -1
        self._no_callers = 0  # ticks since a robot of the structure last recruited
        self._phenotype = "partial"
        self._half = np.zeros((0, 3), dtype=np.int64)
        self._closing: np.ndarray | None = None  # (P,) bool, settled(): closing port types
        # the config values every tick reads (a Section is built on each cfg.<section>)
        self._cutoff = float(m.cutoff)
        self._closing_pull = mo.closing_pull
        self._spring_range = bool(mo.spring_range)
        self._unfold_ticks = (int(round(UNFOLD_HOLD_S / w.control_period)) if mo.unfold
                              else None)
        # motion.unfold_straighten: ticks of one-sided bending once unfolding starts
        self._straighten_ticks = int(round(mo.unfold_straighten / w.control_period))
        self._home = mo.home
        self._make_way_speed = float(mo.closing_make_way)
        self._sends_calls = self.params.call_drift > 0.0 or self.params.call_guidance
        self.last_forces = np.zeros((self.n, 2))
        self.last_ir = np.zeros((self.n, 8))
        self.last_edges = np.zeros((0, 2), dtype=np.int64)
        self._triangulation = DelaunayCache()  # last tick's, repaired by flips
        # roles and locomotion (controller/locomotion.py; off unless configured)
        self.roles = np.zeros(self.n, dtype=np.int8)
        self.loco = _make_locomotion(cfg, self.genome, self.n, self.world.robot_radius)

    def _load_genome(self):
        """The genome of the ``[genome]`` section; its errors name the experiment's keys."""
        return experiment_genome(self.cfg)

    def _build_world(self, rng: np.random.Generator):
        """The MuJoCo world of the config's ``[world]`` section."""
        from swarm_mj.world import World, WorldConfig  # imports MuJoCo

        w = self.cfg.world
        return World(
            WorldConfig(
                n_robots=w.n_robots,
                fidelity=w.fidelity,
                arena_size=tuple(w.arena_size),
                walls=w.walls,
                obstacles=tuple(w.obstacles),
                placement_size=tuple(w.placement_size) or None,
                ir_range=w.ir_range,
                control_period=w.control_period,
                objects=tuple(self.cfg.objects.items),
            ),
            rng,
        )

    @property
    def sim_time(self) -> float:
        return self.world.time

    def scene_info(self) -> SceneInfo:
        w = self.cfg.world
        return SceneInfo(
            n_robots=self.n, robot_radius=self.world.robot_radius,
            arena_size=tuple(w.arena_size), obstacles=list(w.obstacles),
            port_names=tuple(self.genome.port_names), control_period=w.control_period,
            seed_robot=SEED_ROBOT, ir_angles=np.asarray(self.world.ir_angles),
            ir_range=self.world.ir_range, world=self.world,
            experiment=self.cfg.name, seed=int(self.seed), fidelity=str(w.fidelity),
            role_names=tuple(self.genome.role_names), goals=self._goal_zones(),
            objects=list(self.cfg.objects.items),
        )

    def _goal_zones(self) -> list[dict]:
        """The goal zones the pictures show: locomotion's goal (``[locomotion] goal``,
        drawn with the arrive radius, at least a robot's radius)."""
        lo = self.cfg.locomotion
        zones = [dict(g) for g in self.cfg.objects.goals]
        if lo.goal and not any(tuple(z["pos"]) == tuple(lo.goal) for z in zones):
            zones.append({"pos": tuple(lo.goal),
                          "radius": max(lo.arrive_radius, 2 * self.world.robot_radius)})
        return zones

    def object_poses(self) -> np.ndarray | None:
        """(K, 3) poses of the movable objects, or None without objects."""
        objs = self.world.objects
        return None if objs is None else objs.poses(self.world.data)

    def settled(self) -> bool:
        """No new link can be made: no handshake is half made, and no port type has both an
        open output port on a robot in the structure and an open input port on a robot
        outside it -- inside it, for a closing port type -- (or the structure is complete)."""
        g = self.growth
        if len(self._half):
            return False  # a link is being made
        if self.faults.enabled and (self.faults.to_come or g.repair_pending()):
            return False  # a fault is still to come, or its repair is under way
        if self._phenotype == "match":
            return True
        if self._closing is None:  # (P,) bool: the closing port types
            self._closing = np.zeros(g.in_state.shape[1], dtype=bool)
            self._closing[list(self.genome.closing)] = True
        return not open_pairs_left(g.in_structure(), g.silent, g.in_state, g.out_state,
                                   self._closing)

    def tick(self) -> TickInfo:
        """Advance one control period."""
        world, g, faults = self.world, self.growth, self.faults
        struck = strike(faults, self.sim_time, g, world) if faults.enabled else []
        poses = self.tracker.seen(self.sim_time, world.poses)
        ir = self.sensor_noise.ir(world.ir_ranges(), world.ir_range)
        graph = pruned_delaunay(poses[:, :2], self._cutoff, cache=self._triangulation)
        edges = np.asarray(graph.edges, dtype=np.int64).reshape(-1, 2)
        g.step(graph, positions=poses[:, :2])
        links = g.links()
        if self.genome.roles:
            self.roles = assign_roles(self.genome, g.grad, g.in_state, g.out_state)
        live = g.live_links() if faults.enabled else links  # the phenotype of the living
        if len(live) != self._n_links or struck:
            self._n_links = len(live)
            self._phenotype = classify(self.genome, live, g.grad, SEED_ROBOT,
                                       target=self.target)
        silent = g.silent
        # flag and calls travel by radio: not through silent robots
        radio = edges[~(silent[edges[:, 0]] | silent[edges[:, 1]])] if faults.enabled else edges
        inside = g.in_structure()
        # callers: inside, an open output port, not silent
        self.flags, self.calls, callers = floods(self.flags, self.calls, radio, SEED_ROBOT,
                                                 inside, silent, g.out_state)
        # a half-made link (the recruiter committed, its CONFIRM not yet through) holds
        # its two robots together like a link, so that the handshake can finish
        half = self._half = g.half_links()
        tied = np.concatenate([links, half]) if len(half) else links
        if self._closing_pull != "off" and self.genome.closing:
            tied = np.concatenate([tied, closing_pull_pairs(
                edges, inside, g.in_state, g.out_state, self.genome, self._closing_pull)])
        moving_inside = inside  # (read only from here on)
        if len(half):
            moving_inside = inside.copy()
            moving_inside[half[:, 1]] = True
        if self._spring_range:  # every pair within D (connection memory moot)
            near = pairs_in_range(poses[:, :2], self._cutoff)
        elif self.memory is not None:
            near = self.memory.update(edges, poses[:, :2], self._cutoff, self.step_index)
        else:
            near = edges
        springs, linked = spring_edges(near, tied, self.n)
        # motion.unfold: once no robot has recruited for UNFOLD_HOLD_S (the camera reports
        # no recruiter), the structure drives without deadband and (after the
        # unfold_straighten window) without bending (docs/settling.md)
        self._no_callers = 0 if callers.any() else self._no_callers + 1
        unfolding = self._unfold_ticks is not None and self._no_callers >= self._unfold_ticks
        # motion.unfold_straighten: for its first ticks, unfolding bends without reaction
        straightening = unfolding and (self._no_callers - self._unfold_ticks
                                       < self._straighten_ticks)
        sensing = Sensing(
            poses=poses, edges=springs, linked=linked,
            in_structure=moving_inside, ir=ir, requests=np.asarray(g.requests_received, dtype=bool),
            flags=self.flags, centre=self._centre(poses, inside, callers),
            calls=self.calls if self._sends_calls else None,
            bend=(chain_triples(links) if self.params.k_bend > 0.0
                  and (straightening or not unfolding) else None),
            drift=self._make_way(poses, edges, inside),
            travel=None if self.loco is None else self.loco.step(
                poses, self.roles, inside, edges[linked_edges(edges, links, self.n)],
                self.object_poses()),
            undamped=moving_inside if unfolding else None,
            bend_reaction=not straightening,
        )
        wheels, self.last_forces = self.controller.step(sensing)
        wheels = self.sensor_noise.wheels(wheels)
        if faults.enabled:
            wheels[faults.frozen] = 0.0
        world.step(wheels)
        self.local_done = self.local_stop.update(edges, links, g.in_state, g.out_state,
                                                 world.poses[:, :2])
        self.step_index += 1
        self.last_ir, self.last_edges = ir, edges
        return TickInfo(
            links=len(links), structure_size=int(inside.sum()), phenotype=self._phenotype,
            settled=self.settled(), faults=len(struck),
        )

    def _make_way(self, poses: np.ndarray, edges: np.ndarray, inside: np.ndarray):
        """(N, 2) world-frame drifts of ``motion.closing_make_way``, or None when off
        (:mod:`swarm_mj.controller.closing_motion`)."""
        speed = self._make_way_speed
        if speed <= 0.0 or not self.genome.closing:
            return None
        g = self.growth
        pairs = closing_partners(self.genome, inside & ~g.silent, g.grad, g.in_state,
                                 g.out_state)
        return make_way(poses[:, :2], edges, pairs, speed)

    def travel_tracker(self) -> TravelTracker | None:
        """A tracker of the travel to come (``[locomotion]`` on), else None."""
        lo = self.cfg.locomotion
        if self.loco is None:
            return None
        goals = self.cfg.objects.goals
        # the pushed object is judged in the first goal zone (steer = "object" only)
        zone = goals[0] if goals and self.cfg.objects.items and lo.steer == "object" else None
        return TravelTracker(self.loco.params.goal, lo.travel, lo.min_match, lo.duration,
                             zone=zone)

    def light_goal(self, travel: TravelTracker) -> None:
        """Light the goal: the leaders start steering and ``travel`` starts measuring."""
        self.loco.active = True
        travel.start(self.sim_time, self.world.poses, self.growth.in_structure(),
                     self.growth.links())

    def _centre(self, poses: np.ndarray, inside: np.ndarray, callers: np.ndarray) -> np.ndarray:
        """(2,) the centre the camera reports: mean of the robots in the arena; with
        ``motion.home = "structure"``, of the living robots in the structure (``inside``
        (N,) bool); with ``"recruiters"``, of the recruiting ones (``callers`` (N,) bool:
        in the structure with an open output port), else of the structure; with ``"body"``,
        of those recruiting on the first port type (a creature's body tip), else as
        ``"recruiters"``."""
        f = self.faults
        home = self._home
        if home == "recruiters" and callers.any():
            return poses[callers, :2].mean(axis=0)
        if home == "body":  # the robots recruiting on the first port type (the body's tip)
            tips = callers & (self.growth.out_state[:, 0] == OPEN)
            if tips.any():
                return poses[tips, :2].mean(axis=0)
            if callers.any():
                return poses[callers, :2].mean(axis=0)
        if home != "flock":
            alive = inside & ~f.dead
            return poses[alive, :2].mean(axis=0) if alive.any() else poses[:, :2].mean(axis=0)
        if f.remove_dead and f.dead.any():
            return poses[~f.dead, :2].mean(axis=0) if not f.dead.all() else np.zeros(2)
        if len(poses) and poses.dtype == np.float64:  # = poses[:, :2].mean(axis=0)
            return tick_kernels.mean_xy(poses)
        return poses[:, :2].mean(axis=0)

    def shape(self) -> dict:
        """The structure's layout now (:func:`swarm_mj.shape.shape_metrics`)."""
        return shape_metrics(self.world.poses[:, :2], self.growth.links(),
                             tuple(self.genome.port_names), self.params.L_att,
                             self.cfg.medium.cutoff)

    def frame(self, info: TickInfo) -> Frame:
        """The observers' view of the tick just made."""
        g = self.growth
        state = g.robot_state()
        state[self.faults.dead] = DEAD
        shape = self.shape()
        return Frame(
            step=self.step_index, sim_time=self.sim_time, poses=self.world.poses,
            connections=self.last_edges, links=g.links(), robot_state=state,
            port_states=np.stack([g.in_state, g.out_state], axis=-1),
            gradients=g.grad.copy(), forces=self.last_forces, ir=self.last_ir,
            events=list(self.faults.events) + list(g.events),
            metrics={
                "links": info.links, "structure_size": info.structure_size,
                "kinetic_energy": self.world.kinetic_energy(),
                "messages_sent": g.messages_sent, "messages_dropped": g.messages_dropped,
                "robots_done": int(self.local_done.sum()),
                "link_crossings": shape["link_crossings"],
                "body_extension": (float("nan") if shape["body_extension"] is None
                                   else shape["body_extension"]),
            },
            roles=self.roles.copy() if self.genome.roles else None,
            objects=self.object_poses(),
        )

    def state_hash(self) -> str:
        """sha256 of the final poses and the growth state."""
        h = hashlib.sha256()
        h.update(np.ascontiguousarray(self.world.data.qpos).tobytes())
        h.update(self.growth.state_bytes())
        if self.faults.enabled:
            h.update(self.faults.state_bytes())
        return h.hexdigest()


def run_trial(
    cfg: ExperimentConfig,
    seed: int,
    observers: Sequence[Observer] = (),
    progress: Callable[[str], None] | None = None,
    after_tick: Callable[[Trial], None] | None = None,
) -> dict:
    """Run one trial to its stop rule or time limit; return the metrics.json dict.

    ``after_tick(trial)``, when given, is called after every tick (``swarm-mj fingerprint``
    hashes the whole state there); it must not change the trial.

    A run that fails at run time (:class:`~swarm_mj.errors.RunError`, e.g. a physics
    blow-up) or is interrupted (Ctrl-C) ends there: its metrics say so under ``"error"``
    and the observers are still closed, so that what they recorded is kept; an
    interruption also sets ``"interrupted": true``.

    Stop rule: no new link can be made (:meth:`Trial.settled`) and every robot slower
    than ``stop.speed_threshold`` for ``stop.hold_time``, the speed being measured as the
    net displacement over that window divided by its length (robots that jitter in place
    at a connection's cutoff distance count as still); otherwise ``stop.max_time``.
    """
    wall0 = time.perf_counter()
    trial = Trial(cfg, seed)
    scene = trial.scene_info()
    for ob in observers:
        ob.start(scene)
    # sinks that only want the last frame get it once, after the loop: they cost no tick
    at_end = [ob for ob in observers if getattr(ob, "last_frame_only", False)]
    per_tick = [ob for ob in observers if ob not in at_end]
    frame = None
    stop = cfg.stop
    t_complete = None
    t_equilibrium = None
    t_repaired = None
    faulted = False
    t_local = None
    completed = False
    travel = trial.travel_tracker()  # locomotion (docs/locomotion.md); None when off
    if travel is not None and cfg.locomotion.start == "always":
        trial.light_goal(travel)
    window = max(1, int(round(stop.hold_time / cfg.world.control_period)))
    history = np.empty((window + 1, trial.n, 2))  # ring buffer of positions
    history[0] = trial.world.poses[:, :2]
    hold = window * cfg.world.control_period  # the hold time, in whole ticks
    next_report = 0.0
    info = None
    error = None
    interrupted = False
    try:
        while trial.sim_time < stop.max_time - 1e-9:
            info = trial.tick()
            if after_tick is not None:
                after_tick(trial)
            t = trial.sim_time
            if info.phenotype == "match" and t_complete is None:
                t_complete = t
            if info.faults:  # repaired = match again after the last fault
                faulted, t_repaired = True, None
            if faulted and info.phenotype == "match" and t_repaired is None:
                t_repaired = t
            if t_local is None and trial.local_done.all():
                t_local = t  # every robot judges by itself that it is done
            k = trial.step_index
            history[k % (window + 1)] = trial.world.poses[:, :2]
            done = lit = False
            if travel is not None and travel.started:
                travel.record(t, trial.world.poses, trial.growth.links(), info.phenotype,
                              trial.object_poses())
                done = travel.reached() or travel.over(t)
            elif info.settled and k >= window:
                done = _still(history, k, window, stop.speed_threshold * hold)
                if done:
                    t_equilibrium = t - hold
                if done and travel is not None:  # settled and still: the goal is lit
                    done, lit = False, True
                    trial.light_goal(travel)
            if per_tick or (done and at_end):
                frame = trial.frame(info)
                if lit:
                    frame.events.append(f"goal lit at t={t:.1f}s: the travel starts")
                if done:
                    frame.events.append(
                        f"stop: settled and still since t={t_equilibrium:.1f}s"
                        if travel is None else f"stop: travel over at t={t:.1f}s")
                for ob in per_tick:
                    ob.record(frame)
            if progress is not None:
                wall = time.perf_counter() - wall0
                if wall >= next_report or done:
                    next_report = wall + 0.5
                    progress(
                        f"t={t:6.1f}s links={info.links:3d} structure={info.structure_size:3d} "
                        f"{info.phenotype:8s} x{t / max(wall, 1e-9):6.1f} real time"
                    )
            if done:
                completed = True if travel is None else travel.success()
                break
    except RunError as err:  # a physics blow-up: say so, keep what was made
        error = str(err)
    except KeyboardInterrupt:
        error = f"interrupted at t={trial.sim_time:.1f}s"
        interrupted = True
    if at_end and info is not None:
        if frame is None or frame.step != trial.step_index:
            frame = trial.frame(info)
        for ob in at_end:
            ob.record(frame)
    wall = time.perf_counter() - wall0
    links = trial.growth.links()
    names = trial.genome.port_names
    metrics = {
        "experiment": cfg.name,
        "seed": seed,
        "fidelity": cfg.world.fidelity,
        "n_robots": trial.n,
        "genome": trial.genome.name,
        "target_size": len(trial.target),
        "completed": completed,
        "phenotype": info.phenotype if info else "partial",
        "t_complete_s": _round_time(t_complete),
        "t_equilibrium_s": _round_time(t_equilibrium),
        "t_local_stop_s": _round_time(t_local),
        "robots_done": int(trial.local_done.sum()),
        "sim_time_s": _round_time(trial.sim_time),
        **trial.faults.summary(),
        "t_repaired_s": _round_time(t_repaired),
        "wall_time_s": wall,
        "links": [{"parent": int(p), "child": int(c), "port": names[int(k)]}
                  for p, c, k in links],
        "shape": trial.shape(),
        **({} if travel is None else travel.metrics()),
        "state_hash": trial.state_hash(),
        "versions": versions(),
    }
    if error is not None:
        metrics["error"] = error
    if interrupted:
        metrics["interrupted"] = True
    for ob in observers:
        ob.close(metrics)
    return metrics


def _make_locomotion(cfg: ExperimentConfig, genome, n: int, robot_radius: float):
    """The :class:`~swarm_mj.controller.locomotion.Locomotion` of ``[locomotion]``, or None
    when it is off (no goal). ``robot_radius`` m."""
    lo = cfg.locomotion
    if not lo.goal:
        return None
    from swarm_mj.controller.locomotion import Locomotion, LocomotionParams
    from swarm_mj.growth.roles import role_code
    from swarm_mj.world.objects import footprint_radius

    items = cfg.objects.items
    return Locomotion(LocomotionParams(
        np.asarray(lo.goal, dtype=float), role_code(genome, lo.leader), lo.speed,
        lo.arrive_radius, steer=lo.steer, carry=lo.carry,
        carry_turn=float(np.radians(lo.carry_turn)), approach=lo.approach,
        square=lo.square,
        object_radius=footprint_radius(items[0]) if items else 0.0,
        contact=footprint_radius(items[0]) + robot_radius + 0.02 if items else 0.0), n)


def _still(history: np.ndarray, k: int, window: int, max_move: float) -> bool:
    """Every robot moved less than ``max_move`` (m) over the last ``window`` ticks.
    ``history`` is a ring buffer (window + 1, N, 2) of positions; tick ``k`` is the newest."""
    moved = history[k % (window + 1)] - history[(k - window) % (window + 1)]
    return bool(np.all(np.hypot(moved[:, 0], moved[:, 1]) < max_move))


def _round_time(t: float | None) -> float | None:
    """Simulated times to the microsecond (they are sums of physics timesteps)."""
    return None if t is None else round(t, 6)


def print_progress(line: str) -> None:
    """A live progress line on stderr (overwritten in place on a terminal)."""
    if sys.stderr.isatty():
        sys.stderr.write("\r" + line)
    else:
        sys.stderr.write(line + "\n")
    sys.stderr.flush()
