"""What the observers get from a trial: the scene once (:func:`scene_info`) and a frame
per tick (:func:`frame`), built from the trial's state (:mod:`swarm_mj.observe.base`)."""

from __future__ import annotations

import numpy as np

from swarm_mj.growth import DEAD
from swarm_mj.observe.base import Frame, SceneInfo
from swarm_mj.sim.loop import TickInfo
from swarm_mj.sim.stages import SEED_ROBOT


def goal_zones(trial) -> list[dict]:
    """The goal zones the pictures show: the objects' and locomotion's goal (``[locomotion]
    goal``, drawn with the arrive radius, at least a robot's radius)."""
    lo = trial.cfg.locomotion
    zones = [dict(g) for g in trial.cfg.objects.goals]
    if lo.goal and not any(tuple(z["pos"]) == tuple(lo.goal) for z in zones):
        zones.append({"pos": tuple(lo.goal),
                      "radius": max(lo.arrive_radius, 2 * trial.world.robot_radius)})
    return zones


def scene_info(trial) -> SceneInfo:
    """The scene of a :class:`~swarm_mj.sim.trial.Trial`, for the observers' ``start``."""
    w = trial.cfg.world
    return SceneInfo(
        n_robots=trial.n, robot_radius=trial.world.robot_radius,
        arena_size=tuple(w.arena_size), obstacles=list(w.obstacles),
        port_names=tuple(trial.genome.port_names), control_period=w.control_period,
        seed_robot=SEED_ROBOT, ir_angles=np.asarray(trial.world.ir_angles),
        ir_range=trial.world.ir_range, world=trial.world,
        experiment=trial.cfg.name, seed=int(trial.seed), fidelity=str(w.fidelity),
        role_names=tuple(trial.genome.role_names), goals=goal_zones(trial),
        objects=list(trial.cfg.objects.items),
    )


def frame(trial, info: TickInfo) -> Frame:
    """The observers' view of the tick just made by ``trial``."""
    g, s = trial.growth, trial.last_state
    state = g.robot_state()
    state[trial.faults.dead] = DEAD
    shape = trial.shape()
    return Frame(
        step=trial.step_index, sim_time=trial.sim_time, poses=trial.world.poses,
        connections=s.edges, links=g.links(), robot_state=state,
        port_states=np.stack([g.in_state, g.out_state], axis=-1),
        gradients=g.grad.copy(), forces=s.forces, ir=s.ir,
        events=list(trial.faults.events) + list(g.events),
        metrics={
            "links": info.links, "structure_size": info.structure_size,
            "kinetic_energy": trial.world.kinetic_energy(),
            "messages_sent": g.messages_sent, "messages_dropped": g.messages_dropped,
            "robots_done": int(trial.local_done.sum()),
            "link_crossings": shape["link_crossings"],
            "body_extension": (float("nan") if shape["body_extension"] is None
                               else shape["body_extension"]),
        },
        roles=trial.roles.copy() if trial.genome.roles else None,
        objects=trial.object_poses(),
    )
