"""One trial: a configured flock that ticks through a pipeline of stages.

Every tick (one control period) runs the stages in order (:func:`swarm_mj.sim.build.stages`):
sense (the camera's poses, IR), neighbourhood (pruned Delaunay), growth (genome, ports,
links, gradients, repair; the medium delivers last tick's messages), radio (the flag and
the calls), motion (springs and search -> wheel speeds), actuate (the physics), local stop.
The experiment's loop functions (:mod:`swarm_mj.sim.loop`) hook in before the stages,
before motion, before actuate and after the tick. The pipeline times every stage
(:attr:`Trial.timings`). A trial is a pure function of its config and seed: all
randomness comes from :func:`swarm_mj.seeding.trial_rngs`.
"""

from __future__ import annotations

import time

import numpy as np

import swarm_mj.sim.build as build
import swarm_mj.sim.frames as frames
import swarm_mj.sim.metrics as metrics
from swarm_mj.config import ExperimentConfig
from swarm_mj.config.feasibility import experiment_genome
from swarm_mj.controller import FlockController
from swarm_mj.controller.local_stop import LocalStop
from swarm_mj.growth import Medium, target_structure
from swarm_mj.seeding import trial_rngs
from swarm_mj.sim.camera import Camera, Tracker
from swarm_mj.sim.faults import Faults
from swarm_mj.sim.loop import HOOKS, LoopFunction, TickInfo, TickState
from swarm_mj.sim.noise import SensorNoise
from swarm_mj.sim.shape import shape_metrics
from swarm_mj.sim.stages import SEED_ROBOT


class Trial:
    """A configured flock, ready to tick. Build with an experiment config and a seed."""

    def __init__(self, cfg: ExperimentConfig, seed: int):
        self.cfg, self.seed = cfg, seed
        rngs = trial_rngs(seed)
        w, m, mo = cfg.world, cfg.medium, cfg.motion
        self.genome = experiment_genome(cfg)
        self.target = target_structure(self.genome)
        self.world = build.build_world(cfg, rngs["placement"])
        self.n = w.n_robots
        self.medium = Medium(rngs["medium"], loss=m.loss, latency=m.latency,
                             duplicate=m.duplicate)
        self.growth = build.growth(cfg, self.genome, self.medium, SEED_ROBOT)
        self.faults = Faults(cfg.faults, self.n, SEED_ROBOT, w.control_period, rngs["faults"])
        self.sensor_noise = SensorNoise(cfg.noise, rngs["noise"])
        self.camera = Camera(Tracker(cfg.tracking, w.control_period, rngs["noise"]), mo.home,
                             self.faults)
        self.params = build.motion_params(cfg, self.world)
        self.controller = FlockController(self.params, self.n)
        local = max(1, int(round(cfg.stop.local_hold_time / w.control_period)))
        self.local_stop = LocalStop(self.n, local,
                                    cfg.stop.speed_threshold * local * w.control_period,
                                    near=build.LOCAL_STOP_NEAR * m.cutoff)
        self.stages = build.stages(self)
        self.loop_functions = build.loop_functions(self)
        self._by_name = {stage.name: stage for stage in self.stages}
        # the hooks each loop function overrides (the base class's do nothing), by hook name
        self._hooks = {hook: [getattr(lf, hook) for lf in self.loop_functions
                              if getattr(type(lf), hook) is not getattr(LoopFunction, hook)]
                       for hook in HOOKS}
        self.timings = {stage.name: 0.0 for stage in self.stages}  # s, summed over ticks
        self.step_index = 0
        self.last_state: TickState | None = None  # what the last tick's stages handed on

    def _stage(self, name: str):
        return self._by_name[name]

    @property
    def sim_time(self) -> float:
        return self.world.time

    @property
    def flags(self) -> np.ndarray:
        """(N,) bool: the connected-component flag reached the robot this tick."""
        return self._stage("radio").flags

    @property
    def calls(self) -> np.ndarray:
        """(N,) int: the recruiters' call hop counts the robots hold."""
        return self._stage("radio").calls

    @property
    def phenotype(self) -> str:
        """The phenotype of the living links after the last tick: match, partial, invalid."""
        return self._stage("growth").phenotype

    @property
    def roles(self) -> np.ndarray:
        """(N,) int8: the robots' roles (genomes with roles)."""
        return self._stage("growth").roles

    @property
    def local_done(self) -> np.ndarray:
        """(N,) bool: the robots that judge by themselves that they are done."""
        return self._stage("local_stop").done

    def start(self) -> None:
        """A run starts: the loop functions' :meth:`~swarm_mj.sim.loop.LoopFunction.start`."""
        for lf in self.loop_functions:
            lf.start(self)

    def tick(self) -> TickInfo:
        """Advance one control period: every stage in order, with the loop functions'
        hooks; the time each stage took is added to :attr:`timings`."""
        s = TickState(step=self.step_index, t=self.sim_time)
        hooks, timings = self._hooks, self.timings
        for hook in hooks["pre_step"]:
            hook(self, s)
        for stage in self.stages:
            if stage.before is not None:
                for hook in hooks[stage.before]:
                    hook(self, s)
            t0 = time.perf_counter()
            stage.run(s)
            timings[stage.name] += time.perf_counter() - t0
        self.step_index += 1
        self.last_state = s
        info = TickInfo(links=len(s.links), structure_size=int(s.inside.sum()),
                        phenotype=s.phenotype, settled=self.settled(), faults=len(s.struck))
        for hook in hooks["post_step"]:
            hook(self, info)
        return info

    def settled(self) -> bool:
        """No new link can be made (:meth:`~swarm_mj.sim.stages.GrowthStep.settled`), and
        no loop function holds the structure open (a fault still to come)."""
        half = self.last_state.half if self.last_state is not None else np.zeros((0, 3))
        if len(half) or any(hold(self) for hold in self._hooks["holds_open"]):
            return False  # a link is being made, or a fault is still to come
        return self._stage("growth").settled(half)

    def finished(self) -> bool:
        """A loop function ends the run (the stop rule, a travel's end)."""
        return any(lf.finished() for lf in self.loop_functions)

    def object_poses(self) -> np.ndarray | None:
        """(K, 3) poses of the movable objects, or None without objects."""
        objs = self.world.objects
        return None if objs is None else objs.poses(self.world.data)

    def shape(self) -> dict:
        """The structure's layout now (:func:`swarm_mj.sim.shape.shape_metrics`)."""
        return shape_metrics(self.world.poses[:, :2], self.growth.links(),
                             tuple(self.genome.port_names), self.params.L_att,
                             self.cfg.medium.cutoff)

    def scene_info(self):
        return frames.scene_info(self)

    def frame(self, info: TickInfo):
        return frames.frame(self, info)

    def state_hash(self) -> str:
        return metrics.state_hash(self)
