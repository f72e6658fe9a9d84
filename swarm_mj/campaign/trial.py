"""The unit of work of a campaign: one trial, a pure function of (config, seed).

:func:`run_task` is what every executor maps over the sweep's tasks; it runs in a
worker process (local pool or Dask worker) and returns a plain dict, so nothing about
where it ran reaches the result. A trial that raises is returned as a record with
``status = "error"``; the campaign goes on.
"""

from __future__ import annotations

import traceback
from dataclasses import dataclass, field
from typing import Any

from swarm_mj.campaign.identity import source_fingerprint, trial_id

OK, ERROR = "ok", "error"


@dataclass(frozen=True)
class TrialTask:
    """One trial to run: the point's experiment file, the keys it sets (``sweep.set`` and
    the grid values, dotted key -> value), the sweep's ``--set`` overrides, the seed, and
    the ``trial_id`` the client computed for them."""

    trial_id: str
    point: int
    seed: int
    experiment: str
    values: dict[str, Any] = field(default_factory=dict)
    overrides: tuple[str, ...] = ()


def error_record(task: TrialTask, message: str, metrics: dict | None = None) -> dict:
    """The record of a trial that did not produce a result."""
    return {"trial_id": task.trial_id, "point": task.point, "seed": task.seed,
            "status": ERROR, "error": message, "metrics": metrics or {}}


def run_task(task: TrialTask) -> dict:
    """Run one trial; return ``{trial_id, point, seed, status, error, metrics, source}``
    (``source``: the worker's :func:`~swarm_mj.campaign.identity.source_fingerprint`).

    The worker loads the experiment itself and checks that the config it sees hashes to the
    task's ``trial_id`` (a worker with other files or another genome gives an error record,
    never a result under the wrong identity)."""
    from swarm_mj.config import load_experiment
    from swarm_mj.errors import UserError
    from swarm_mj.sim import run_trial

    try:
        cfg = load_experiment(task.experiment, list(task.overrides), values=task.values)
        if trial_id(cfg, task.seed) != task.trial_id:
            return error_record(task, "the worker's files give another configuration "
                                      f"(trial_id {trial_id(cfg, task.seed)})")
        metrics = run_trial(cfg, task.seed)
    except UserError as err:
        return error_record(task, str(err))
    except Exception as err:  # noqa: BLE001 - any failure of one trial is its result
        where = traceback.extract_tb(err.__traceback__)[-1]
        return error_record(task, f"{type(err).__name__}: {err} "
                                  f"({where.filename.rsplit('/', 1)[-1]}:{where.lineno})")
    if "error" in metrics:  # a physics blow-up or an interruption, reported by the trial
        return {**error_record(task, metrics["error"], metrics),
                "interrupted": bool(metrics.get("interrupted"))}
    return {"trial_id": task.trial_id, "point": task.point, "seed": task.seed,
            "status": OK, "error": None, "metrics": metrics, "source": source_fingerprint()}
