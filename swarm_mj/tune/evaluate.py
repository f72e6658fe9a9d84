"""Run candidates' trials as ordinary campaign trials: each stored under its ``trial_id``
in ``DIR/trials/`` (:class:`~swarm_mj.campaign.store.ResultStore`), run on a campaign
executor (local pool or Dask), a stored one reused, so a candidate evaluated twice (or a
study resumed) costs nothing the second time.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from swarm_mj.campaign.identity import trial_id
from swarm_mj.campaign.store import ResultStore, result_row
from swarm_mj.campaign.trial import OK, TrialTask


@dataclass
class Evaluation:
    """The rows of some candidates: ``rows[c][p]`` the result rows of candidate ``c`` at
    base point ``p``, in seed order; ``ran`` and ``reused`` count trials."""

    rows: dict[int, list[list[dict]]]
    ran: int
    reused: int


def evaluate(study, candidates: Sequence[tuple[int, dict[str, Any]]], seeds: Sequence[int],
             out: Path, executor, phase: str = "tune") -> Evaluation:
    """Run (or reuse) every trial of ``candidates`` (``(number, values)``) on ``seeds``.

    A failed trial is run again next time (as a resumed sweep does); its error record is a
    row with ``status = error``."""
    store = ResultStore(out)
    n_points = len(study.base.points)
    tasks: list[TrialTask] = []
    meta: dict[int, tuple[int, int, dict]] = {}
    for number, values in candidates:
        for p in range(n_points):
            cfg = study.config(p, values)
            settings = study.settings(p, values)
            for seed in seeds:
                slot = (number * n_points + p) * 100000 + seed  # unique, orders the pool
                tasks.append(TrialTask(trial_id=trial_id(cfg, seed), point=slot, seed=seed,
                                       experiment=str(study.base.points[p].experiment),
                                       values=settings,
                                       overrides=tuple(study.base.overrides)))
                meta[slot] = (number, p, values)
    records: dict[str, dict] = {}
    for t in tasks:
        got = store.get(t.trial_id)
        if got is not None and got["status"] == OK:
            records[t.trial_id] = got
    reused = len(records)
    todo, queued = [], set()
    for t in tasks:
        if t.trial_id not in records and t.trial_id not in queued:
            queued.add(t.trial_id)
            todo.append(t)
    ran = 0
    for record in executor.run(todo) if todo else ():
        ran += 1
        store.put(record)
        records[record["trial_id"]] = record
    rows: dict[int, list[list[dict]]] = {n: [[] for _ in range(n_points)] for n, _ in candidates}
    for t in tasks:
        number, p, _ = meta[t.point]
        record = records.get(t.trial_id)
        if record is None:
            continue
        row = result_row(record, {}) | {"candidate": number, "scenario": p, "phase": phase,
                                        "point": t.point}
        rows[number][p].append(row)
    return Evaluation(rows=rows, ran=ran, reused=reused)
