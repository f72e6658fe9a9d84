"""The Python API: experiments, trials tick by tick, their state as numpy arrays, sweeps as
pandas DataFrames. Everything the CLI does, from a notebook.

    import swarm_mj as sm
    cfg = sm.load("experiments/fig4_creature.toml", {"world.n_robots": 13})
    sim = sm.Simulation(cfg, seed=0)
    sim.step(10)                    # ten control periods
    sim.poses                       # (N, 3) x, y (m), yaw (rad)
    metrics = sim.run()             # on to the stop rule (or stop.max_time)
    table = sm.sweep(cfg, seeds=range(4), workers=2)   # one row per trial

Units: lengths m, times s, angles rad, wheel speeds rad/s. An experiment is a TOML file's
path, a dict with the file's tables (``{"world": {"n_robots": 20}, ...}``) or an
:class:`~swarm_mj.config.ExperimentConfig`; overrides are a dict of dotted keys
(``{"motion.k_att": 0.5}``) or a list of ``"key=value"`` strings, validated like the file.
Nothing here imports MuJoCo until a trial is built.
"""

from __future__ import annotations

import copy
import json
import tempfile
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["Simulation", "load", "run", "sweep", "to_toml"]


def _overrides(overrides) -> tuple[dict, list[str]]:
    if overrides is None:
        return {}, []
    if isinstance(overrides, Mapping):
        return dict(overrides), []
    return {}, [str(o) for o in overrides]


def load(experiment, overrides=None):
    """A validated :class:`~swarm_mj.config.ExperimentConfig`.

    Args:
        experiment: a TOML file's path, a dict of its tables, or an ExperimentConfig
            (its ``raw`` dict is taken, with its file as the source).
        overrides: dotted key -> value (``{"world.n_robots": 20}``) or ``"key=value"``
            strings; validated like the file.

    Raises:
        UserError: one line naming the file (``<dict>`` for a dict), the key, what was found
            and what was expected.
    """
    from swarm_mj.config import (
        ExperimentConfig,
        apply_overrides,
        load_experiment,
        set_dotted,
        validate,
    )
    from swarm_mj.config.feasibility import check_feasible

    values, strings = _overrides(overrides)
    if isinstance(experiment, str | Path):
        return load_experiment(experiment, strings, values=values, values_source="overrides")
    if isinstance(experiment, ExperimentConfig):
        source, data = experiment.source, copy.deepcopy(experiment.raw)
    elif isinstance(experiment, Mapping):
        source, data = "<dict>", copy.deepcopy(dict(experiment))
    else:
        from swarm_mj.errors import UserError

        raise UserError("experiment", "", f"{type(experiment).__name__}",
                        "a TOML file's path, a dict or an ExperimentConfig")
    for key, value in values.items():
        set_dotted(data, key.split("."), copy.deepcopy(value), "overrides")
    cfg = validate(apply_overrides(data, strings), source)
    check_feasible(cfg)
    return cfg


class Simulation:
    """One trial, to step tick by tick or run to its end, with its state as arrays.

    Args:
        experiment, overrides: as for :func:`load`.
        seed: the trial's seed (a non-negative int); a trial is a pure function of its
            config and seed.
        observers: sinks (:mod:`swarm_mj.observe`) fed a frame every tick; see
            :meth:`attach`, :meth:`record`, :meth:`video`, :meth:`picture`.

    N robots, E connections (the pruned Delaunay graph), L links, P port types.
    """

    def __init__(self, experiment, seed: int = 0, overrides=None, observers=()):
        from swarm_mj.sim.trial import Trial

        self.cfg = load(experiment, overrides)
        self.seed = int(seed)
        self.trial = Trial(self.cfg, self.seed)
        self.observers: list = []
        self.info = None  # the last tick's TickInfo
        self._started = False
        for ob in observers:
            self.attach(ob)

    # -- observers --------------------------------------------------------------------
    def attach(self, observer):
        """Feed ``observer`` (an :class:`~swarm_mj.observe.base.Observer`) every tick from
        now on; it is closed by :meth:`close` (or at the end of :meth:`run`)."""
        observer.start(self.trial.scene_info())
        self.observers.append(observer)
        return observer

    def record(self, path: str | Path):
        """Attach a rerun recording saved to ``path`` (.rrd)."""
        from swarm_mj.observe.rerun_sink import RerunObserver

        return self.attach(RerunObserver("save", Path(path)))

    def video(self, path: str | Path, fps: float = 10.0, framing: str = "flock"):
        """Attach a top-down 2D video written to ``path`` (.mp4) at ``fps`` frames per
        simulated second."""
        from swarm_mj.observe.video2d import Video2DObserver

        return self.attach(Video2DObserver(path, fps=fps, framing=framing))

    def picture(self, path: str | Path | None = None, size=(1200, 800), framing="flock"):
        """The top-down picture of the flock now: (H, W, 3) uint8, also written to ``path``
        (.png) when given."""
        from swarm_mj.observe.final_picture import render_final_picture

        info = self.info
        frame = self.trial.frame(info) if info is not None else None
        img = render_final_picture(self.trial.scene_info(), frame, size, framing)
        if path is not None:
            import imageio.v2 as imageio

            Path(path).parent.mkdir(parents=True, exist_ok=True)
            imageio.imwrite(path, img)
        return img

    def close(self, metrics: dict | None = None) -> None:
        """Close the attached observers (videos and recordings are written)."""
        for ob in self.observers:
            ob.close(metrics or {})
        self.observers = []

    # -- time -------------------------------------------------------------------------
    def step(self, ticks: int = 1):
        """Advance ``ticks`` control periods (``world.control_period`` s each); returns the
        last tick's :class:`~swarm_mj.sim.loop.TickInfo` (links, structure_size,
        phenotype, settled).

        Raises:
            PluginError: a ``[controller]`` plugin failed (naming it, the robot, the tick).
            RunError: the physics blew up."""
        if not self._started:
            self.trial.start()
            self._started = True
        for _ in range(int(ticks)):
            self.info = self.trial.tick()
            if self.observers:
                frame = self.trial.frame(self.info)
                for lf in self.trial.loop_functions:
                    frame.events.extend(lf.events())
                for ob in self.observers:
                    ob.record(frame)
        return self.info

    @property
    def finished(self) -> bool:
        """The stop rule (or a travel's end) ended the run, or ``stop.max_time`` passed."""
        return self.trial.finished() or self.t >= self.cfg.stop.max_time - 1e-9

    def run(self, max_ticks: int | None = None) -> dict:
        """Step until :attr:`finished` (or ``max_ticks`` more ticks); returns a summary:
        ``{t, ticks, completed, phenotype, links, state_hash}``; closes the observers."""
        n = 0
        while not self.finished and (max_ticks is None or n < max_ticks):
            self.step()
            n += 1
        out = {"t": self.t, "ticks": self.tick, "completed": self.trial.finished(),
               "phenotype": self.info.phenotype if self.info else "partial",
               "links": len(self.links), "state_hash": self.trial.state_hash()}
        self.close(out)
        return out

    # -- state ------------------------------------------------------------------------
    @property
    def n(self) -> int:
        """N, the flock size."""
        return self.trial.n

    @property
    def t(self) -> float:
        """Simulated time, s."""
        return float(self.trial.sim_time)

    @property
    def tick(self) -> int:
        """Ticks made so far."""
        return int(self.trial.step_index)

    @property
    def poses(self) -> np.ndarray:
        """(N, 3) true x, y (m, arena centre = 0) and yaw (rad)."""
        return np.array(self.trial.world.poses, dtype=float)

    @property
    def velocities(self) -> np.ndarray:
        """(N, 3) vx, vy (world frame, m/s) and yaw rate (rad/s)."""
        return np.array(self.trial.world.velocities, dtype=float)

    def _last(self, name: str, empty):
        s = self.trial.last_state
        value = None if s is None else getattr(s, name)
        return np.array(empty if value is None else value)

    @property
    def ir(self) -> np.ndarray:
        """(N, 8) the last tick's IR ranges, m (``world.ir_range`` = nothing seen)."""
        return self._last("ir", np.full((self.n, 8), self.trial.world.ir_range))

    @property
    def connections(self) -> np.ndarray:
        """(E, 2) int64 the last tick's connections (pruned Delaunay edges), rows i < j."""
        return self._last("edges", np.zeros((0, 2), np.int64))

    @property
    def wheels(self) -> np.ndarray:
        """(N, 2) the wheel speeds of the last tick, rad/s (left, right)."""
        return self._last("wheels", np.zeros((self.n, 2)))

    @property
    def links(self) -> np.ndarray:
        """(L, 3) int64 links (parent, child, port type index)."""
        return np.array(self.trial.growth.links(), dtype=np.int64).reshape(-1, 3)

    @property
    def ports(self) -> np.ndarray:
        """(N, P, 2) int8 port states (input, output): 0 closed, 1 open, 2 linked."""
        g = self.trial.growth
        return np.stack([g.in_state, g.out_state], axis=-1).copy()

    @property
    def gradients(self) -> np.ndarray:
        """(N, P) int32 each robot's gradient on each port type (-1 = none)."""
        return self.trial.growth.grad.copy()

    @property
    def in_structure(self) -> np.ndarray:
        """(N,) bool robots in the structure."""
        return np.asarray(self.trial.growth.in_structure(), dtype=bool).copy()

    @property
    def messages(self) -> dict:
        """The growth protocol's radio counts: ``{sent, dropped, in_flight}`` (and the
        plugin's own radio's under ``plugin_*`` with a ``[controller]`` plugin)."""
        g = self.trial.growth
        out = {"sent": int(g.messages_sent), "dropped": int(g.messages_dropped),
               "in_flight": int(self.trial.medium.in_flight())}
        stage = self.trial._stage("motion")
        medium = getattr(stage, "medium", None)
        if medium is not None:
            out |= {"plugin_sent": medium.messages_sent,
                    "plugin_delivered": medium.messages_delivered,
                    "plugin_dropped": medium.messages_dropped,
                    "plugin_in_flight": medium.in_flight()}
        return out

    @property
    def phenotype(self) -> str:
        """The living links' phenotype: match, partial or invalid."""
        return self.trial.phenotype

    def state_hash(self) -> str:
        """The sha256 of the whole state (what ``swarm-mj fingerprint`` compares)."""
        return self.trial.state_hash()


def run(experiment, seed: int = 0, overrides=None, observers: Sequence = ()) -> dict:
    """One trial to its end, as ``swarm-mj run`` does: the ``metrics.json`` dict
    (:func:`swarm_mj.sim.run.run_trial`); a failed trial has an ``"error"`` line."""
    from swarm_mj.sim.run import run_trial

    return run_trial(load(experiment, overrides), int(seed), observers)


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int | float):
        return repr(v) if np.isfinite(v) else ("inf" if v > 0 else "-inf")
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, Mapping):
        return "{" + ", ".join(f"{json.dumps(str(k))} = {_toml_value(x)}"
                               for k, x in v.items()) + "}"
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"{type(v).__name__} cannot be written to TOML")


def to_toml(data: Mapping) -> str:
    """An experiment dict (tables of keys) as TOML text."""
    lines = []
    for section, table in data.items():
        lines.append(f"[{section}]")
        lines += [f"{json.dumps(str(k))} = {_toml_value(v)}" for k, v in table.items()]
        lines.append("")
    return "\n".join(lines)


def sweep(experiment, seeds: Iterable[int], grid: Mapping[str, Sequence] | None = None,
          overrides=None, workers: int = 1, scheduler: str | None = None,
          folder: str | Path | None = None):
    """Trials of ``experiment`` over ``seeds`` (and every combination of ``grid``'s values,
    dotted key -> list), run here (``workers=1``), on a local pool (``workers > 1``) or on
    a Dask scheduler (``scheduler="tcp://..."``): a pandas DataFrame, one row per trial
    (the columns of ``results.parquet``: seed, status, error, the grid keys, phenotype,
    times in s, ...; a failed trial has ``status = "error"`` and its ``error`` line).

    A dict or config experiment is written as TOML into ``folder`` (default: a temporary
    folder) so that worker processes can load it."""
    import itertools

    import pandas as pd

    from swarm_mj.campaign.executors import make_executor
    from swarm_mj.campaign.identity import trial_id
    from swarm_mj.campaign.store import result_row
    from swarm_mj.campaign.trial import TrialTask
    from swarm_mj.config import load_experiment

    values, strings = _overrides(overrides)
    tmp = None
    if isinstance(experiment, str | Path):
        path = Path(experiment)
    else:
        cfg = load(experiment)
        if folder is None:
            tmp = tempfile.TemporaryDirectory(prefix="swarm_mj_sweep_")
            folder = tmp.name
        path = Path(folder) / "experiment.toml"
        path.parent.mkdir(parents=True, exist_ok=True)
        given = experiment if isinstance(experiment, Mapping) else cfg.raw  # as written
        raw = json.loads(json.dumps(given))
        if raw.get("genome", {}).get("path"):  # relative to the experiment: made absolute
            raw["genome"]["path"] = cfg.genome_ref()
        path.write_text(to_toml(raw), encoding="utf-8")
    grid = dict(grid or {})
    keys = list(grid)
    tasks, point_values = [], {}
    for point, combo in enumerate(itertools.product(*(grid[k] for k in keys))):
        point_values[point] = dict(zip(keys, combo, strict=True))
        settings = values | point_values[point]
        cfg = load_experiment(path, strings, values=settings, values_source="overrides")
        for seed in seeds:
            tasks.append(TrialTask(trial_id=trial_id(cfg, int(seed)), point=point,
                                   seed=int(seed), experiment=str(path), values=settings,
                                   overrides=tuple(strings)))
    executor = make_executor(workers, scheduler)
    try:
        rows = [result_row(r, point_values[r["point"]]) | {"point": r["point"]}
                for r in executor.run(tasks)]
    finally:
        executor.close()
        if tmp is not None:
            tmp.cleanup()
    table = pd.DataFrame(rows)
    return table.sort_values(["point", "seed"]).reset_index(drop=True) if len(table) else table
