"""A trial's parts, built from its config and seed: the world, the growth protocol, the
camera, the controller, the stages of a tick and the loop functions.

:func:`stages` gives the tick's stages in order; :func:`loop_functions` the loop functions
an experiment's config asks for, in the order their hooks run. A new experiment feature is
a new :class:`~swarm_mj.sim.loop.LoopFunction` registered in :func:`loop_functions`.
"""

from __future__ import annotations

import numpy as np

from swarm_mj.config import ExperimentConfig
from swarm_mj.config.fields import values_of
from swarm_mj.controller import DriveParams, MotionParams
from swarm_mj.errors import UserError
from swarm_mj.growth import Growth

#: A leader whose centre is within the object's footprint radius plus its own radius plus
#: this gap touches the object (pushing, ``[locomotion] steer = "object"``), m: the 2 cm
#: of bumper and tracking slack between touching and reading as touching.
TOUCH_MARGIN = 0.02

#: The robot-local stop rule looks at connections shorter than this share of D: a
#: connection near D that a resting robot makes and loses tick by tick is not a change.
LOCAL_STOP_NEAR = 0.9


def build_world(cfg: ExperimentConfig, rng: np.random.Generator):
    """The MuJoCo world of the config's ``[world]`` section; its errors name the
    experiment file."""
    from swarm_mj.world import World, WorldConfig  # imports MuJoCo

    w = cfg.world
    try:
        return World(
            WorldConfig(
                n_robots=w.n_robots, fidelity=w.fidelity, arena_size=tuple(w.arena_size),
                walls=w.walls, obstacles=tuple(w.obstacles),
                placement_size=tuple(w.placement_size) or None, ir_range=w.ir_range,
                control_period=w.control_period, objects=tuple(cfg.objects.items),
            ),
            rng,
        )
    except UserError as err:  # name the experiment file, not "config"
        raise UserError(cfg.source, err.where, err.found, err.expected) from None


def growth(cfg: ExperimentConfig, genome, medium, seed_robot: int) -> Growth:
    """The growth protocol of every robot, with ``[recruit]``'s order and the repair
    timeout in ticks."""
    w = cfg.world
    repair_steps = int(np.ceil(cfg.repair.timeout / w.control_period - 1e-9))
    return Growth(genome, w.n_robots, medium, seed_agent=seed_robot,
                  repair_timeout=repair_steps, recruit=cfg.recruit)


def motion_params(cfg: ExperimentConfig, world) -> MotionParams:
    """The controller's parameters: ``[motion]`` as it is, ``[recruit]``'s calls, the
    cutoff D and the robot's sensors and drive."""
    mo, rec = cfg.motion, cfg.recruit
    return MotionParams(
        **values_of(mo), call_drift=rec.call_drift, call_guidance=rec.call_guidance,
        cutoff=cfg.medium.cutoff, control_period=cfg.world.control_period,
        ir_range=world.ir_range, ir_angles=np.asarray(world.ir_angles),
        robot_radius=world.robot_radius,
        drive=DriveParams(world.wheel_radius, world.axle_track, world.max_wheel_speed,
                          mo.turn_gain, mo.deadband),
    )


def locomotion(cfg: ExperimentConfig, genome, n: int, robot_radius: float):
    """The :class:`~swarm_mj.controller.locomotion.Locomotion` of ``[locomotion]``, or None
    when it is off (no goal). ``robot_radius`` m; ``carry_turn`` arrives in radians."""
    lo = cfg.locomotion
    if not lo.goal:
        return None
    from swarm_mj.controller.locomotion import Locomotion, LocomotionParams
    from swarm_mj.growth.roles import role_code
    from swarm_mj.world.object_specs import footprint_radius

    items = cfg.objects.items
    return Locomotion(LocomotionParams(
        np.asarray(lo.goal, dtype=float), role_code(genome, lo.leader), lo.speed,
        lo.arrive_radius, steer=lo.steer, carry=lo.carry,
        carry_turn=lo.carry_turn, approach=lo.approach,
        square=lo.square,
        object_radius=footprint_radius(items[0]) if items else 0.0,
        contact=footprint_radius(items[0]) + robot_radius + TOUCH_MARGIN if items else 0.0), n)


def stages(trial) -> list:
    """The stages of a tick of ``trial``, in order (:mod:`swarm_mj.sim.stages`)."""
    from swarm_mj.sim.motion import Motion
    from swarm_mj.sim.stages import (
        Actuate,
        GrowthStep,
        LocalStopStage,
        Neighbourhood,
        Radio,
        Sense,
    )

    cfg, g = trial.cfg, trial.growth
    radio = Radio(g, trial.n)
    grow = GrowthStep(g, trial.genome, trial.target)
    if "controller" in cfg.raw:  # a [controller] plugin replaces springs and search
        from swarm_mj.sim.plugin_stage import plugin_motion

        motion = plugin_motion(trial, grow)
    else:
        motion = Motion(cfg.motion, cfg.medium.cutoff, trial.genome, g, radio, trial.camera,
                        trial.controller, trial.sensor_noise)
    return [Sense(trial.world, trial.camera, trial.sensor_noise),
            Neighbourhood(cfg.medium.cutoff), grow, radio, motion,
            Actuate(trial.world), LocalStopStage(trial.local_stop, g, trial.world)]


def loop_functions(trial) -> list:
    """The loop functions of ``trial``'s experiment, in the order their hooks run."""
    from swarm_mj.sim.faults import FaultsLoop
    from swarm_mj.sim.stop_rule import Milestones, StopRule
    from swarm_mj.sim.travel import Travel, TravelTracker
    from swarm_mj.sim.unfolding import Unfolding

    cfg = trial.cfg
    mo, lo, w = cfg.motion, cfg.locomotion, cfg.world
    out = [FaultsLoop(trial.faults, trial.growth, trial.world)]
    if mo.unfold:
        out.append(Unfolding(mo.unfold_straighten, w.control_period))
    travel = None
    loco = locomotion(cfg, trial.genome, trial.n, trial.world.robot_radius)
    if loco is not None:
        goals = cfg.objects.goals
        # the pushed object is judged in the first goal zone (steer = "object" only)
        zone = goals[0] if goals and cfg.objects.items and lo.steer == "object" else None
        travel = Travel(loco, TravelTracker(loco.params.goal, lo.travel, lo.min_match,
                                            lo.duration, zone=zone), lo.start)
        out.append(travel)
    local_stop = next(stage for stage in trial.stages if stage.name == "local_stop")
    out += [Milestones(local_stop),
            StopRule(cfg.stop, w.control_period, trial.world.poses, travel)]
    return out
