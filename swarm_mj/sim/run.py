"""Running a trial to its end: the loop over ticks, the observers, the progress line, the
errors, and the trial's :class:`~swarm_mj.sim.metrics.TrialMetrics`."""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Sequence

from swarm_mj.config import ExperimentConfig
from swarm_mj.errors import RunError
from swarm_mj.observe.base import Observer
from swarm_mj.sim.metrics import TrialMetrics, versions
from swarm_mj.sim.stop_rule import round_time
from swarm_mj.sim.trial import Trial


def run_trial(
    cfg: ExperimentConfig,
    seed: int,
    observers: Sequence[Observer] = (),
    progress: Callable[[str], None] | None = None,
    after_tick: Callable[[Trial], None] | None = None,
) -> dict:
    """Run one trial until a loop function finishes it (the stop rule,
    :class:`~swarm_mj.sim.stop_rule.StopRule`; a travel's end) or ``stop.max_time``; return
    the ``metrics.json`` dict (:meth:`TrialMetrics.as_dict`).

    ``after_tick(trial)``, when given, is called after every tick (``swarm-mj fingerprint``
    hashes the whole state there); it must not change the trial.

    A run that fails at run time (:class:`~swarm_mj.errors.RunError`, e.g. a physics
    blow-up) or is interrupted (Ctrl-C) ends there: its metrics say so under ``"error"``
    and the observers are still closed, so that what they recorded is kept; an
    interruption also sets ``"interrupted": true``.
    """
    wall0 = time.perf_counter()
    trial = Trial(cfg, seed)
    scene = trial.scene_info()
    for ob in observers:
        ob.start(scene)
    # sinks that only want the last frame get it once, after the loop: they cost no tick
    at_end = [ob for ob in observers if getattr(ob, "last_frame_only", False)]
    per_tick = [ob for ob in observers if ob not in at_end]
    trial.start()
    frame = info = None
    record = TrialMetrics(experiment=cfg.name, seed=seed, fidelity=cfg.world.fidelity,
                          n_robots=trial.n, genome=trial.genome.name,
                          target_size=len(trial.target))
    next_report = 0.0
    try:
        while trial.sim_time < cfg.stop.max_time - 1e-9:
            info = trial.tick()
            if after_tick is not None:
                after_tick(trial)
            done = trial.finished()
            if per_tick or (done and at_end):
                frame = trial.frame(info)
                for lf in trial.loop_functions:
                    frame.events.extend(lf.events())
                for ob in per_tick:
                    ob.record(frame)
            if progress is not None:
                wall = time.perf_counter() - wall0
                if wall >= next_report or done:
                    next_report = wall + 0.5
                    t = trial.sim_time
                    progress(
                        f"t={t:6.1f}s links={info.links:3d} structure={info.structure_size:3d} "
                        f"{info.phenotype:8s} x{t / max(wall, 1e-9):6.1f} real time"
                    )
            if done:
                record.completed = True
                break
    except RunError as err:  # a physics blow-up: say so, keep what was made
        record.error = str(err)
    except KeyboardInterrupt:
        record.error = f"interrupted at t={trial.sim_time:.1f}s"
        record.interrupted = True
    if at_end and info is not None:
        if frame is None or frame.step != trial.step_index:
            frame = trial.frame(info)
        for ob in at_end:
            ob.record(frame)
    names = trial.genome.port_names
    record.phenotype = info.phenotype if info else "partial"
    record.sim_time_s = round_time(trial.sim_time)
    record.wall_time_s = time.perf_counter() - wall0
    record.links = [{"parent": int(p), "child": int(c), "port": names[int(k)]}
                    for p, c, k in trial.growth.links()]
    record.shape = trial.shape()
    for lf in trial.loop_functions:
        lf.report(record)
    record.state_hash = trial.state_hash()
    record.versions = versions()
    metrics = record.as_dict()
    for ob in observers:
        ob.close(metrics)
    return metrics


def print_progress(line: str) -> None:
    """A live progress line on stderr (overwritten in place on a terminal)."""
    if sys.stderr.isatty():
        sys.stderr.write("\r" + line)
    else:
        sys.stderr.write(line + "\n")
    sys.stderr.flush()
